// The bridge from the goal manager to the experience store: an ExecutionObserver that
// writes every goal, node, prediction and execution of a mission to the store as it
// happens (one transaction per event), so a crash loses nothing already reported.
#ifndef SELFASSESS_CLI_STORE_OBSERVER_H_
#define SELFASSESS_CLI_STORE_OBSERVER_H_

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "data/experience_store.h"
#include "goalmgr/observer.h"

namespace selfassess::cli {

class StoreObserver final : public ExecutionObserver {
 public:
  // `store` must outlive the observer; events are filed under `mission_id`.
  StoreObserver(ExperienceStore& store, int64_t mission_id)
      : store_(store), mission_id_(mission_id) {}

  void OnGoal(const Goal& goal) override;
  void OnNode(const Goal& goal, const ExecutionNode& node) override;
  void OnPrediction(const Goal& goal, const ExecutionNode& node,
                    const SuccessEstimate& prediction, double clock_s) override;
  void OnExecution(const Goal& goal, const ExecutionNode& node,
                   const Observation& observation) override;

  // The store errors met so far, one line each (empty when every write succeeded).
  std::vector<std::string> errors() const;

 private:
  void Note(const Error& error, std::string_view what);
  int64_t GoalRecordId(const Goal& goal);

  ExperienceStore& store_;
  const int64_t mission_id_;
  mutable std::mutex mutex_;
  std::map<GoalId, int64_t> goal_ids_;
  std::map<std::pair<GoalId, NodeId>, int64_t> node_ids_;
  std::vector<std::string> errors_;
};

// JSON object text of the script-argument bindings of a node: {"part":"arms"}.
std::string ArgumentsJson(const ExecutionNode& node);
// JSON text of what stood behind an estimate (source, prior, counts, Beta).
std::string ModelStateJson(const SuccessEstimate& estimate);

}  // namespace selfassess::cli

#endif  // SELFASSESS_CLI_STORE_OBSERVER_H_
