#include "cli/session.h"

#include <set>

#include <fmt/format.h>

#include "cli/snapshots.h"
#include "plans/plan_assessor.h"
#include "nao/ground_truth.h"
#include "notebooks-free-reports/mission_report.h"

namespace selfassess::cli {
namespace {

// The model's estimates of `signatures`, a priori under the library's initial beliefs
// and without deciding the actions' own conditions: before and after a mission are
// then the same question put to two models, whatever posture the robot ended in.
Result<std::vector<ModelSnapshotRow>> Snapshot(const ActionLibrary& library,
                                               const PerformanceModel& model,
                                               const std::vector<Signature>& signatures,
                                               int64_t mission_id, const std::string& phase) {
  auto beliefs = library.MakeInitialBeliefs();
  if (!beliefs) return std::unexpected(beliefs.error());
  AssessorOptions options;
  options.durations = false;
  options.check_conditions = false;
  const PlanAssessor assessor(library, model, &*beliefs, options);
  return SnapshotRows(
      [&](const Term& action) -> Result<SuccessEstimate> {
        auto assessed = assessor.Assess(action, Context());
        if (!assessed) return std::unexpected(assessed.error());
        return assessed->success;
      },
      signatures, mission_id, phase);
}

}  // namespace

Result<std::unique_ptr<Session>> Session::Open(const SessionOptions& options) {
  if (auto valid = GroundTruth::ValidateContext(options.context); !valid) {
    return std::unexpected(valid.error().WithContext("--context"));
  }
  std::unique_ptr<Session> session(new Session());
  session->options_ = options;
  auto library = ActionLibrary::LoadFile(options.library_path, options.library_limits);
  if (!library) return std::unexpected(library.error());
  session->library_ = std::move(*library);
  if (options.script != nullptr) {
    if (auto ok = CheckScriptSteps(*options.script, session->library_); !ok) {
      return std::unexpected(ok.error());
    }
  }
  if (!options.report_dir.empty()) {
    if (auto ok = CreateReportDirectory(options.report_dir); !ok) {
      return std::unexpected(ok.error());
    }
  }
  auto beliefs = session->library_.MakeInitialBeliefs();
  if (!beliefs) return std::unexpected(beliefs.error());

  auto store = SqliteExperienceStore::Open(options.database_path);
  if (!store) return std::unexpected(store.error());
  session->store_ = std::move(*store);
  auto model = session->store_->RebuildModel();
  if (!model) return std::unexpected(model.error());
  session->model_ = std::move(*model);

  MissionRecord mission;
  mission.kind = options.mission_kind;
  mission.robot = fmt::format("{} (simulated Nao)", session->library_.robot_name());
  mission.library_path = options.library_path;
  mission.context = options.context;
  mission.seed = options.seed;
  auto mission_id = session->store_->BeginMission(mission);
  if (!mission_id) return std::unexpected(mission_id.error());
  session->mission_id_ = *mission_id;
  auto before = Snapshot(session->library_, session->model_,
                         KnownSignatures(session->library_, session->model_),
                         session->mission_id_, "before");
  if (!before) return std::unexpected(before.error());
  if (auto saved = session->store_->SaveModelSnapshot(*before); !saved) {
    return std::unexpected(saved.error());
  }

  if (options.real_time) {
    session->clock_ = std::make_unique<RealClock>();
  } else {
    auto virtual_clock = std::make_unique<VirtualClock>();
    session->virtual_clock_ = virtual_clock.get();
    session->clock_ = std::move(virtual_clock);
  }
  SimulatedNao::Options robot_options;
  robot_options.seed = options.seed;
  session->robot_ =
      std::make_unique<SimulatedNao>(*session->clock_, robot_options, options.context);
  session->observer_ = std::make_unique<StoreObserver>(*session->store_, session->mission_id_);
  session->manager_ =
      std::make_unique<GoalManager>(session->library_, std::move(*beliefs), session->model_,
                                    *session->robot_, *session->clock_);
  if (!options.real_time) session->observer_->GroupCommits(kGroupCommitInterval);
  session->manager_->AddObserver(session->observer_.get());
  session->assessment_ = std::make_unique<SelfAssessment>(*session->manager_);
  if (options.real_time) session->manager_->StartWorker();
  return session;
}

Session::~Session() {
  if (manager_) manager_->StopWorker();
}

Result<std::string> Session::Finish(const std::string& report_dir) {
  if (finished_) return MakeError(ErrorCode::kFailedPrecondition, "the mission has ended");
  finished_ = true;
  for (const Goal& goal : manager_->ActiveGoals()) (void)manager_->Cancel(goal.id);
  manager_->WaitIdle(10.0);
  manager_->StopWorker();
  observer_->Flush();  // the mission ends outside any batch

  auto executions = store_->ExecutionsOf(mission_id_);
  if (!executions) return std::unexpected(executions.error());
  std::set<Signature> executed;
  for (const ExecutionRecord& record : *executions) executed.insert(record.observation.signature);
  auto after =
      Snapshot(library_, model_, {executed.begin(), executed.end()}, mission_id_, "after");
  if (!after) return std::unexpected(after.error());
  if (auto saved = store_->SaveModelSnapshot(*after); !saved) {
    observer_->NoteLost(saved.error(), "saving the after-mission model snapshot");
  }
  // Completed, or interrupted when anything of it was lost (the error says what).
  if (auto ended = EndObservedMission(*store_, *observer_, mission_id_); !ended) {
    return std::unexpected(ended.error());
  }
  return WriteMissionReport(*store_, mission_id_, report_dir, "md");
}

}  // namespace selfassess::cli
