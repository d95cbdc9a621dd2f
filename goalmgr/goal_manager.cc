#include "goalmgr/goal_manager.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <utility>

#include <fmt/format.h>

#include "goalmgr/control/choose_runner.h"
#include "model/enum_names.h"

namespace selfassess {

namespace {

// `options` with the assessment's success options replaced by the estimator's, and
// validated (an invalid option is a programmer's error: it aborts, naming it).
GoalManagerOptions Checked(GoalManagerOptions options) {
  options.assessment.success = options.estimator;
  if (auto valid = options.Validate(); !valid) {
    std::fprintf(stderr, "GoalManagerOptions: %s\n", valid.error().message.c_str());
    SELFASSESS_CHECK(false && "GoalManagerOptions::Validate() failed");
  }
  return options;
}

AssessorOptions DecisionOptions(const AssessorOptions& options) {
  AssessorOptions decisions = options;
  decisions.durations = false;
  return decisions;
}

}  // namespace

Result<void> GoalManagerOptions::Validate() const {
  if (auto valid = estimator.Validate(); !valid) return valid;
  return assessment.Validate();
}

std::string_view ToString(StepLocation location) {
  static constexpr EnumNames<StepLocation, 3> kNames{"step location", "current|previous|next"};
  return kNames.Name(location);
}

GoalManager::GoalManager(const ActionLibrary& library, BeliefStore beliefs,
                         PerformanceModel& model, Robot& robot, Clock& clock,
                         GoalManagerOptions options)
    : library_(library),
      model_(model),
      clock_(clock),
      options_(Checked(std::move(options))),
      beliefs_(std::move(beliefs)),
      decisions_(library_, model_, &beliefs_, DecisionOptions(options_.assessment)) {
  environment_.library = &library_;
  environment_.beliefs = &beliefs_;
  environment_.model = &model_;
  environment_.robot = &robot;
  environment_.clock = &clock_;
  // Predictions (made under the lock, before every step) and choices of `choose` steps
  // come from the plan assessment, over the manager's own beliefs.
  environment_.predict = [this](const Term& action, const Context& context)
      -> Result<SuccessEstimate> {
    auto assessment = decisions_.Assess(action, context);
    if (!assessment) return std::unexpected(assessment.error());
    return assessment->success;
  };
  // Choose steps by the options' callback, else by the plan assessment.
  if (options_.choose_alternative) {
    environment_.choose = [callback = options_.choose_alternative](
                              const selfassess::Step& step, const Bindings& bindings,
                              const Context& context) -> Result<AlternativeChoice> {
      return AlternativeChoice{callback(step, bindings, context),
                               "chosen by the choose_alternative callback"};
    };
  } else {
    // (selfassess::Step: inside GoalManager, Step names its member function.)
    environment_.choose = [this](const selfassess::Step& step, const Bindings& bindings,
                                 const Context& context) {
      return ChooseByAssessment(step, bindings, context, decisions_);
    };
  }
}

GoalManager::~GoalManager() {
  {
    std::lock_guard lock(mutex_);
    for (Entry& entry : active_) entry.executor->RequestCancel();
  }
  StopWorker();
}

void GoalManager::AddObserver(ExecutionObserver* observer) {
  std::lock_guard lock(mutex_);
  environment_.observers.push_back(observer);
}

void GoalManager::NotifyGoal(const Goal& goal) {
  for (ExecutionObserver* observer : environment_.observers) observer->OnGoal(goal);
}

Result<GoalId> GoalManager::Submit(const Term& target, int priority,
                                   std::optional<double> deadline_s) {
  std::lock_guard lock(mutex_);
  auto selection = ActionSelector(library_).Select(target, environment_.predict,
                                                   environment_.robot->CurrentContext());
  if (!selection) return std::unexpected(selection.error());
  auto goal = std::make_unique<Goal>();
  goal->id = next_id_++;
  goal->kind = selection->kind;
  goal->target = target;
  goal->action = selection->action;
  goal->priority = priority;
  goal->deadline_s = deadline_s;
  goal->submitted_s = clock_.NowS();
  goal->status = GoalStatus::kPending;
  GoalId id = goal->id;
  NotifyGoal(*goal);
  Entry entry;
  entry.executor = std::make_unique<GoalExecutor>(*goal, *selection, environment_);
  entry.goal = std::move(goal);
  if (selection->kind == Goal::Kind::kState) {
    auto holds = beliefs_.Holds(target);
    if (holds && *holds) {
      entry.goal->status = GoalStatus::kSatisfied;
      entry.goal->justification = fmt::format("{} already held", target.ToString());
      entry.goal->ended_s = clock_.NowS();
      NotifyGoal(*entry.goal);
      past_.push_back(std::move(entry));
      return id;
    }
  }
  active_.push_back(std::move(entry));
  changed_.notify_all();
  return id;
}

template <typename Self>
auto* GoalManager::FindEntryIn(Self& self, GoalId id) {
  for (auto* entries : {&self.active_, &self.past_}) {
    for (auto& entry : *entries) {
      if (entry.goal->id == id) return &entry;
    }
  }
  return static_cast<decltype(&self.active_.front())>(nullptr);
}

template <typename Self>
auto* GoalManager::RunningEntryIn(Self& self) {
  for (auto& entry : self.active_) {
    if (entry.goal->status == GoalStatus::kActive) return &entry;
  }
  return static_cast<decltype(&self.active_.front())>(nullptr);
}

GoalManager::Entry* GoalManager::FindEntry(GoalId id) { return FindEntryIn(*this, id); }
const GoalManager::Entry* GoalManager::FindEntry(GoalId id) const {
  return FindEntryIn(*this, id);
}
GoalManager::Entry* GoalManager::RunningEntry() { return RunningEntryIn(*this); }
const GoalManager::Entry* GoalManager::RunningEntry() const { return RunningEntryIn(*this); }

Result<GoalManager::Entry*> GoalManager::UnendedEntry(GoalId id) {
  Entry* entry = FindEntry(id);
  if (entry == nullptr) return MakeError(ErrorCode::kNotFound, fmt::format("no goal {}", id));
  const Goal& goal = *entry->goal;
  if (IsTerminal(goal.status)) {
    return MakeError(ErrorCode::kFailedPrecondition,
                     fmt::format("goal {} ({}) has already ended: {}", id,
                                 goal.target.ToString(), ToString(goal.status)));
  }
  return entry;
}

Result<void> GoalManager::Suspend(GoalId id) {
  std::lock_guard lock(mutex_);
  auto entry = UnendedEntry(id);
  if (!entry) return std::unexpected(entry.error());
  Goal& goal = *(*entry)->goal;
  goal.status = GoalStatus::kSuspended;
  goal.suspended_by_request = true;
  goal.justification = "suspended by request";
  if (!(*entry)->executor->in_primitive()) (*entry)->executor->MarkPaused();
  NotifyGoal(goal);
  changed_.notify_all();
  return Ok();
}

Result<void> GoalManager::Resume(GoalId id) {
  std::lock_guard lock(mutex_);
  Entry* entry = FindEntry(id);
  if (entry == nullptr) return MakeError(ErrorCode::kNotFound, fmt::format("no goal {}", id));
  Goal& goal = *entry->goal;
  if (goal.status != GoalStatus::kSuspended) {
    return MakeError(ErrorCode::kFailedPrecondition,
                     fmt::format("goal {} ({}) is not suspended: {}", id, goal.target.ToString(),
                                 ToString(goal.status)));
  }
  goal.suspended_by_request = false;
  goal.justification.clear();
  Entry* running = RunningEntry();
  if (!goal.started_s) {
    // It never had the robot: it waits for its turn like any pending goal.
    goal.status = GoalStatus::kPending;
    entry->executor->ClearPaused();
  } else if (running == nullptr) {
    goal.status = GoalStatus::kActive;
    entry->executor->ClearPaused();
  } else if (options_.preempt && goal.priority >= running->goal->priority) {
    // It takes the robot back from the goal that ran during the pause; that one is
    // preempted (its running primitive completes first) and resumes by itself later.
    Preempt(*running, goal, ", resumed");
    goal.status = GoalStatus::kActive;
    entry->executor->ClearPaused();
  } else {
    // Suspended, not by request: Schedule() resumes it in its turn. Its next step stays
    // marked paused meanwhile, as a preempted goal's does.
    goal.status = GoalStatus::kSuspended;
    goal.justification = fmt::format("waiting for goal {} ({})", running->goal->id,
                                     running->goal->target.ToString());
  }
  NotifyGoal(goal);
  changed_.notify_all();
  return Ok();
}


Result<void> GoalManager::Cancel(GoalId id) {
  std::unique_lock lock(mutex_);
  auto entry = UnendedEntry(id);
  if (!entry) return std::unexpected(entry.error());
  GoalExecutor& executor = *(*entry)->executor;
  executor.RequestCancel();
  if (!executor.in_primitive()) {
    // Canceling takes no robot time, so it completes here under the lock.
    while (!executor.finished()) executor.Advance(lock);
    MoveToPast(**entry);
  }
  changed_.notify_all();
  return Ok();
}

void GoalManager::MoveToPast(Entry& entry) {
  auto it = std::find_if(active_.begin(), active_.end(),
                         [&](const Entry& e) { return &e == &entry; });
  if (it == active_.end()) return;
  past_.push_back(std::move(*it));
  active_.erase(it);
}

GoalManager::Entry* GoalManager::Schedule() {
  Entry* running = RunningEntry();
  // The best goal that could start or resume: highest priority, then earliest
  // deadline, then highest assessed success, then arrival.
  auto better = [&](const Entry& a, const Entry& b, double success_a, double success_b) {
    if (a.goal->priority != b.goal->priority) return a.goal->priority > b.goal->priority;
    double deadline_a = a.goal->deadline_s.value_or(std::numeric_limits<double>::infinity());
    double deadline_b = b.goal->deadline_s.value_or(std::numeric_limits<double>::infinity());
    if (deadline_a != deadline_b) return deadline_a < deadline_b;
    if (success_a != success_b) return success_a > success_b;
    return a.goal->id < b.goal->id;
  };
  Context context = environment_.robot->CurrentContext();
  auto success_of = [&](const Entry& entry) {
    auto assessment = decisions_.Assess(entry.goal->action, context);
    return assessment ? assessment->success.mean : 0.0;
  };
  Entry* best = nullptr;
  double best_success = 0.0;
  for (Entry& entry : active_) {
    const Goal& goal = *entry.goal;
    bool waiting = goal.status == GoalStatus::kPending ||
                   (goal.status == GoalStatus::kSuspended && !goal.suspended_by_request);
    if (!waiting) continue;
    double success = success_of(entry);
    if (best == nullptr || better(entry, *best, success, best_success)) {
      best = &entry;
      best_success = success;
    }
  }
  if (running != nullptr) {
    bool preempt = options_.preempt && best != nullptr &&
                   best->goal->priority > running->goal->priority;
    if (!preempt) return running;
    Preempt(*running, *best->goal, "");
  }
  if (best == nullptr) return nullptr;
  best->goal->status = GoalStatus::kActive;
  best->goal->justification.clear();
  best->executor->ClearPaused();
  NotifyGoal(*best->goal);
  return best;
}

bool GoalManager::CanRunLocked() const {
  for (const Entry& entry : active_) {
    const Goal& goal = *entry.goal;
    if (goal.status == GoalStatus::kActive || goal.status == GoalStatus::kPending) return true;
    if (goal.status == GoalStatus::kSuspended && !goal.suspended_by_request) return true;
  }
  return false;
}

bool GoalManager::StepLocked(std::unique_lock<std::mutex>& lock) {
  if (stepping_) return false;
  Entry* entry = Schedule();
  if (entry == nullptr) return false;
  GoalExecutor* executor = entry->executor.get();
  Goal* goal = entry->goal.get();
  if (!goal->started_s && !entry->baseline) {
    // Frozen now, so that in situ answers stay coherent while the model learns.
    auto baseline = decisions_.Baseline(goal->action, environment_.robot->CurrentContext());
    if (baseline) entry->baseline = *baseline;
  }
  stepping_ = true;
  executor->Advance(lock);  // may release the lock while a primitive runs
  stepping_ = false;
  // A cancel requested while a primitive ran is carried out now: the primitive may have
  // completed all the same (a stop in its last moment), and a goal also paused by
  // request would never be advanced again. Canceling takes no robot time.
  if (executor->cancel_requested()) {
    while (!executor->finished()) executor->Advance(lock);
  }
  if (executor->finished()) {
    if (Entry* done = FindEntry(goal->id)) MoveToPast(*done);
  } else if (goal->status == GoalStatus::kSuspended) {
    executor->MarkPaused();
  }
  changed_.notify_all();
  return true;
}

bool GoalManager::Step() {
  std::unique_lock lock(mutex_);
  return StepLocked(lock);
}

Result<void> GoalManager::RunUntilFinished(const Term& step, std::optional<GoalId> id) {
  std::unique_lock lock(mutex_);
  // Nodes matching `step` that have already finished, per goal.
  auto finished_matches = [&]() {
    std::vector<std::pair<GoalId, NodeId>> matches;
    auto scan = [&](const std::vector<Entry>& entries) {
      for (const Entry& entry : entries) {
        if (id && entry.goal->id != *id) continue;
        for (const ExecutionNode& node : entry.executor->tree().nodes()) {
          Bindings bindings;
          if (node.kind == ExecutionNode::Kind::kAction && IsTerminal(node.status) && node.ran &&
              Unify(node.action, step, bindings)) {
            matches.emplace_back(entry.goal->id, node.id);
          }
        }
      }
    };
    scan(active_);
    scan(past_);
    return matches;
  };
  const std::size_t before = finished_matches().size();
  bool stepped = false;
  while (StepLocked(lock)) {
    stepped = true;
    if (finished_matches().size() > before) return Ok();
  }
  if (!stepped) {
    return MakeError(ErrorCode::kFailedPrecondition,
                     fmt::format("no goal is running, so {} cannot finish", step.ToString()));
  }
  return MakeError(ErrorCode::kNotFound,
                   fmt::format("the goals ended without {} finishing", step.ToString()));
}

void GoalManager::RunUntilIdle() {
  std::unique_lock lock(mutex_);
  while (StepLocked(lock)) {
  }
}

void GoalManager::RunFor(double seconds, VirtualClock* virtual_clock) {
  std::unique_lock lock(mutex_);
  const double target = clock_.NowS() + std::max(seconds, 0.0);
  while (clock_.NowS() < target && StepLocked(lock)) {
  }
  if (virtual_clock != nullptr && virtual_clock->NowS() < target) {
    virtual_clock->Advance(target - virtual_clock->NowS());
  }
}

void GoalManager::WorkerLoop(std::stop_token stop) {
  std::unique_lock lock(mutex_);
  while (!stop.stop_requested()) {
    if (!StepLocked(lock)) {
      changed_.wait(lock, stop, [&] { return CanRunLocked() && !stepping_; });
    }
  }
}

void GoalManager::StartWorker() {
  std::lock_guard lock(mutex_);
  if (worker_.joinable()) return;
  worker_ = std::jthread([this](std::stop_token stop) { WorkerLoop(stop); });
}

void GoalManager::StopWorker() {
  if (!worker_.joinable()) return;
  worker_.request_stop();
  changed_.notify_all();
  worker_.join();
}

bool GoalManager::WaitIdle(double timeout_s) {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                           [&] { return !CanRunLocked() && !stepping_; });
}

void GoalManager::Preempt(Entry& running, const Goal& by, std::string_view suffix) {
  Goal& preempted = *running.goal;
  preempted.status = GoalStatus::kSuspended;
  preempted.suspended_by_request = false;
  preempted.justification =
      fmt::format("preempted by goal {} ({}){}", by.id, by.target.ToString(), suffix);
  // A primitive in flight completes first; its step is marked paused when it ends.
  if (!running.executor->in_primitive()) running.executor->MarkPaused();
  NotifyGoal(preempted);
}

}  // namespace selfassess
