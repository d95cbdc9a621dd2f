#include "cli/snapshots.h"

#include <algorithm>
#include <set>

namespace selfassess::cli {

std::vector<Signature> KnownSignatures(const ActionLibrary& library,
                                       const PerformanceModel& model, std::size_t limit) {
  std::set<Signature> signatures;
  for (const ActionScript& script : library.scripts()) {
    // The cartesian product of the declared members of each argument's type.
    std::vector<std::vector<Term>> choices;
    bool enumerable = true;
    for (const ArgumentSpec& arg : script.args) {
      auto type = library.types().find(arg.type);
      if (type == library.types().end() || type->second.empty()) {
        enumerable = false;
        break;
      }
      choices.push_back(type->second);
    }
    if (!enumerable) continue;
    std::vector<std::size_t> index(choices.size(), 0);
    while (signatures.size() < limit) {
      std::vector<Term> args;
      for (std::size_t i = 0; i < choices.size(); ++i) args.push_back(choices[i][index[i]]);
      if (auto signature = Signature::FromTerm(Term::Compound(script.name, std::move(args)))) {
        signatures.insert(*signature);
      }
      std::size_t position = 0;
      while (position < index.size() && ++index[position] == choices[position].size()) {
        index[position++] = 0;
      }
      if (position == index.size()) break;
    }
  }
  for (const Signature& signature : model.Signatures()) signatures.insert(signature);
  return {signatures.begin(), signatures.end()};
}

std::vector<ModelSnapshotRow> SnapshotRows(const SnapshotEstimate& estimate_of,
                                           const std::vector<Signature>& signatures,
                                           int64_t mission_id, const std::string& phase) {
  std::vector<ModelSnapshotRow> rows;
  for (const Signature& signature : signatures) {
    auto estimate = estimate_of(signature.term());
    if (!estimate) continue;  // e.g. an action the library no longer knows
    ModelSnapshotRow row;
    row.mission_id = mission_id;
    row.phase = phase;
    row.signature = signature.key();
    row.mean = estimate->mean;
    row.sd = estimate->sd;
    row.lower = estimate->interval.lower;
    row.upper = estimate->interval.upper;
    row.level = estimate->level;
    row.alpha = estimate->alpha;
    row.beta = estimate->beta;
    row.n = estimate->n;
    row.source = std::string(ToString(estimate->source));
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace selfassess::cli
