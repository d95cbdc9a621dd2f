// Model snapshots for mission reports: every signature's success estimate before a
// mission and, after it, of the signatures it executed.
#ifndef SELFASSESS_CLI_SNAPSHOTS_H_
#define SELFASSESS_CLI_SNAPSHOTS_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "data/records.h"
#include "estimators/success_estimate.h"
#include "model/action_library.h"
#include "model/performance_model.h"
#include "model/signature.h"

namespace selfassess::cli {

// Every ground signature the library can form (typed arguments enumerated from their
// declared members, at most `limit` in all) plus every signature the model has seen.
std::vector<Signature> KnownSignatures(const ActionLibrary& library,
                                       const PerformanceModel& model,
                                       std::size_t limit = 2000);

// A signature's success estimate in the empty context: for a session, the plan
// assessment's (the back-off chain, else its composed plan, control steps included).
using SnapshotEstimate = std::function<Result<SuccessEstimate>(const Term& action)>;

// One snapshot row per signature that can be estimated.
std::vector<ModelSnapshotRow> SnapshotRows(const SnapshotEstimate& estimate_of,
                                           const std::vector<Signature>& signatures,
                                           int64_t mission_id, const std::string& phase);

}  // namespace selfassess::cli

#endif  // SELFASSESS_CLI_SNAPSHOTS_H_
