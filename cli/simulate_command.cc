// simulate: missions of the simulated Nao, each with its own seed and (optionally)
// its own randomly drawn context, every event recorded in the experience store. The
// true success probabilities are the simulator's ground truth, so the recorded data
// has known truth for calibration.
#include <cmath>
#include <random>
#include <set>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/estimate_output.h"
#include "cli/paths.h"
#include "cli/store_observer.h"
#include "data/sqlite_experience_store.h"
#include "goalmgr/goal_manager.h"
#include "nao/ground_truth.h"
#include "nao/sim_nao.h"

namespace selfassess::cli {
namespace {

// The values the simulator knows for each varied feature.
Result<FeatureValue> DrawFeature(const std::string& name, std::mt19937_64& rng) {
  auto pick = [&](std::initializer_list<const char*> values) {
    std::vector<const char*> all(values);
    std::uniform_int_distribution<std::size_t> index(0, all.size() - 1);
    return FeatureValue::Categorical(all[index(rng)]);
  };
  if (name == "floor") return pick({"carpet", "tile", "grass"});
  if (name == "clutter") return pick({"low", "medium", "high"});
  if (name == "light") return pick({"bright", "dim", "dark"});
  if (name == "battery") {
    std::uniform_real_distribution<double> level(0.1, 1.0);
    return FeatureValue::Numeric(std::round(level(rng) * 100.0) / 100.0);
  }
  return MakeError(ErrorCode::kInvalidArgument,
                   fmt::format("--vary {}: the simulator varies floor, clutter, light or battery",
                               name));
}

// What the flags of `simulate` ask for, checked before any mission is written.
struct SimulationRequest {
  Context fixed;                  // --context
  std::set<std::string> varied;   // --vary
  Term goal;
};

Result<SimulationRequest> CheckFlags(const SimulateFlags& flags) {
  if (flags.missions < 1 || flags.missions > 1000000) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("--missions {}: must be between 1 and 1000000", flags.missions));
  }
  auto fixed = Context::Parse(flags.context);
  if (!fixed) return std::unexpected(fixed.error().WithContext("--context"));
  SimulationRequest request{*fixed, {flags.vary.begin(), flags.vary.end()}, Term()};
  for (const std::string& name : request.varied) {
    std::mt19937_64 probe(0);
    if (auto value = DrawFeature(name, probe); !value) return std::unexpected(value.error());
    if (fixed->Get(name)) {
      return MakeError(ErrorCode::kInvalidArgument,
                       fmt::format("--vary {} and --context {}=...: give one or the other", name,
                                   name));
    }
  }
  if (auto valid = GroundTruth::ValidateContext(*fixed); !valid) {
    return std::unexpected(valid.error().WithContext("--context"));
  }
  auto goal = Term::Parse(flags.goal);
  if (!goal) return std::unexpected(goal.error().WithContext("--goal"));
  request.goal = std::move(*goal);
  return request;
}

// One simulated mission of `goal` in `context`, recorded in `store` (and `model`):
// whether the goal was satisfied. Errors: the store's, and events it could not record.
Result<bool> RunMission(SqliteExperienceStore& store, const ActionLibrary& library,
                        const std::string& library_path, PerformanceModel& model,
                        const Term& goal, const Context& context, uint64_t seed) {
  MissionRecord mission;
  mission.kind = "simulate";
  mission.robot = fmt::format("{} (simulated Nao)", library.robot_name());
  mission.library_path = library_path;
  mission.context = context;
  mission.seed = seed;
  auto mission_id = store.BeginMission(mission);
  if (!mission_id) return std::unexpected(mission_id.error());
  auto beliefs = library.MakeInitialBeliefs();
  if (!beliefs) return std::unexpected(beliefs.error());
  VirtualClock clock;
  SimulatedNao::Options robot_options;
  robot_options.seed = seed;
  SimulatedNao robot(clock, robot_options, context);
  // The mission's events in batches (nothing of it is printed before the end), the
  // last one committed before the mission ends.
  StoreObserver observer(store, *mission_id);
  observer.GroupCommits(kGroupCommitInterval);
  bool satisfied = false;
  {
    GoalManager manager(library, std::move(*beliefs), model, robot, clock);
    manager.AddObserver(&observer);
    auto id = manager.Submit(goal);
    if (!id) return std::unexpected(id.error());
    manager.RunUntilIdle();
    auto outcome = manager.GetGoal(*id);
    satisfied = outcome && outcome->status == GoalStatus::kSatisfied;
  }
  observer.Flush();
  if (auto ended = EndObservedMission(store, observer, *mission_id); !ended) {
    return std::unexpected(ended.error());
  }
  return satisfied;
}

}  // namespace

Result<void> RunSimulate(const GlobalFlags& global, const SimulateFlags& flags) {
  auto request = CheckFlags(flags);
  if (!request) return std::unexpected(request.error());
  const std::string library_path = ResolveLibraryPath(global.library);
  auto library = LoadLibraryOf(global.library, global.library_limits);
  if (!library) return std::unexpected(library.error());
  // Everything the goal manager would refuse (no action performs or achieves the goal,
  // an argument left unbound) is refused before any mission is written. The ranking
  // does not matter here.
  auto selectable = ActionSelector(*library).Select(
      request->goal,
      [](const Term&, const Context&) -> Result<SuccessEstimate> { return SuccessEstimate{}; },
      request->fixed);
  if (!selectable) return std::unexpected(selectable.error().WithContext("--goal"));
  auto database = ResolveDatabasePath(global.database, DatabaseUse::kWrite);
  if (!database) return std::unexpected(database.error());
  auto store = SqliteExperienceStore::Open(*database);
  if (!store) return std::unexpected(store.error());
  auto model = (*store)->RebuildModel();
  if (!model) return std::unexpected(model.error());

  std::mt19937_64 context_rng(flags.seed);
  int satisfied = 0;
  const std::size_t executions_before = model->size();
  for (int i = 0; i < flags.missions; ++i) {
    Context context = request->fixed;
    for (const std::string& name : request->varied) {
      context.Set(name, *DrawFeature(name, context_rng));
    }
    auto done = RunMission(**store, *library, library_path, *model, request->goal, context,
                           flags.seed + static_cast<uint64_t>(i));
    if (!done) return std::unexpected(done.error());
    satisfied += *done ? 1 : 0;
  }
  fmt::print("simulated {} mission{} of {} (seeds {}..{}): {} satisfied, {} failed; recorded "
             "{} executions\n",
             flags.missions, flags.missions == 1 ? "" : "s", request->goal.ToString(),
             flags.seed, flags.seed + static_cast<uint64_t>(flags.missions) - 1, satisfied,
             flags.missions - satisfied, model->size() - executions_before);
  return Ok();
}

}  // namespace selfassess::cli
