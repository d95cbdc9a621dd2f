// The goal manager (paper section 3.3): validates goals, keeps the active and past goal
// queues, decides which goal runs (priority, then deadline, then assessed success, then
// arrival), suspends, resumes and cancels, and answers introspection queries: the
// current, previous and next top-level step of a goal, the goal's execution tree.
// Questions of self-assessment ("how likely", "how long", "which is better") are the
// SelfAssessment's (goalmgr/self_assessment.h), which reads the snapshots this class
// copies under its lock (Snapshot) and computes outside it.
//
// Two ways to drive execution:
//  - synchronously (virtual clock; tests and scripted chats): Step(), RunUntilFinished(),
//    RunUntilIdle(), RunFor();
//  - on a worker thread (real time; interactive chat): StartWorker(). Pause then works
//    while the robot moves: the running primitive completes and the next step waits.
// Every public method is thread-safe.
#ifndef SELFASSESS_GOALMGR_GOAL_MANAGER_H_
#define SELFASSESS_GOALMGR_GOAL_MANAGER_H_

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "goalmgr/action_selector.h"
#include "goalmgr/clock.h"
#include "goalmgr/execution_tree.h"
#include "goalmgr/goal_executor.h"
#include "goalmgr/goal.h"
#include "goalmgr/observer.h"
#include "goalmgr/robot.h"
#include "model/action_library.h"
#include "model/belief_store.h"
#include "model/performance_model.h"
#include "plans/in_situ.h"
#include "plans/plan_assessor.h"

namespace selfassess {

struct GoalManagerOptions {
  // Default true. A pending goal of higher priority suspends the running one at its
  // next step boundary; the preempted goal resumes when no higher one is left.
  bool preempt = true;
  // Estimator settings for the predictions made before goals and steps, and for every
  // answer of the SelfAssessment over this manager.
  EstimatorOptions estimator;
  // Plan assessment for decisions (predictions, the order of goals, choose steps,
  // in situ baselines) and answers (a priori, in situ, explanations, comparisons); its
  // `success` options are replaced by `estimator`.
  AssessorOptions assessment;
  // Default unset: ChooseByAssessment (goalmgr/control/choose_runner.h), the plan
  // assessment's ranking under the manager's beliefs. How a `choose` step picks its
  // alternative when execution reaches it; called with the manager's lock held, so it
  // must not call back into the manager.
  ChooseAlternativeFunction choose_alternative;

  // The first error of estimator.Validate() and assessment.Validate() (preempt and
  // choose_alternative take any value).
  [[nodiscard]] Result<void> Validate() const;
};

// Which top-level step of a goal (paper section 3.4.2: top-level steps by default).
enum class StepLocation { kCurrent, kPrevious, kNext };
std::string_view ToString(StepLocation location);

// One step of a goal as introspection reports it.
struct StepInfo {
  NodeId node = kNoNode;
  Term action;                          // look(right)
  const ActionScript* script = nullptr;
  Bindings arguments;
  ActionStatus status = ActionStatus::kPending;
  Justification justification;
};

// A goal that has started and not ended, as the SelfAssessment answers it in situ:
// copied under the manager's lock, so its parts agree with one another.
struct RunningGoalSnapshot {
  GoalId id = 0;
  Term target;
  Term action;             // the action the goal runs
  Context context;         // the context it started in (its root node's)
  InSituBaseline baseline;  // frozen when it started
  Progress progress;       // the top-level steps done, the time the current one has run
};

// What a question of self-assessment reads of the goal manager, copied under its lock
// in one go (GoalManager::Snapshot).
struct SnapshotRequest {
  // The goal of this action (target or action unifying with it) that has started and
  // not ended, newest first, when there is one.
  std::optional<Term> running_for;
  // Or this goal, which must have started and not ended.
  std::optional<GoalId> goal;
  // The version of the model the caller already holds a copy of; unset (or another
  // version), the model is copied.
  std::optional<std::uint64_t> model_version;
};
struct ManagerSnapshot {
  Context context;   // the robot's current context
  BeliefStore beliefs;
  std::uint64_t model_version = 0;
  std::optional<PerformanceModel> model;  // see SnapshotRequest::model_version
  std::optional<RunningGoalSnapshot> running;
};

class GoalManager {
 public:
  // The library, model, robot and clock must outlive the manager. The manager owns
  // its beliefs. `model` is updated after every step; read it through Snapshot while a
  // worker runs. REQUIRES: options.Validate() is Ok (checked: an invalid option aborts,
  // naming it).
  GoalManager(const ActionLibrary& library, BeliefStore beliefs, PerformanceModel& model,
              Robot& robot, Clock& clock, GoalManagerOptions options = {});
  // Stops the worker; goals still running are canceled.
  ~GoalManager();
  GoalManager(const GoalManager&) = delete;
  GoalManager& operator=(const GoalManager&) = delete;

  // Adds an observer (not owned; must outlive the manager). Call before any goal.
  void AddObserver(ExecutionObserver* observer);

  // Validates `target` (an action such as dance, or a state such as danced(self)),
  // selects the script for it and queues it as pending. Errors: kNotFound when no
  // script performs or achieves it, kInvalidArgument for a malformed target. A state
  // goal that already holds is satisfied at once.
  [[nodiscard]] Result<GoalId> Submit(const Term& target, int priority = 0,
                                      std::optional<double> deadline_s = std::nullopt);
  // Suspends an active or pending goal: a running primitive completes, then the next
  // step is marked paused. Errors: kNotFound, kFailedPrecondition when it has ended.
  [[nodiscard]] Result<void> Suspend(GoalId id);
  // Resumes a suspended goal. Errors: kNotFound, kFailedPrecondition when not suspended.
  // What happens next depends on what runs meanwhile:
  //  - nothing runs: the goal is active again and goes on at its next step;
  //  - it had not started: it is pending again and starts in its turn (a pending goal
  //    preempts only a running goal of strictly lower priority);
  //  - another goal runs (it started while this one was paused) and preemption is on,
  //    and this goal's priority is equal or higher: this goal takes the robot back at
  //    the next step boundary (a running primitive completes first). The pause lent the
  //    robot to the other goal, so an equal priority is settled in favour of the goal
  //    that had it first; the other is suspended as preempted and resumes by itself;
  //  - otherwise (lower priority, or preemption off): it waits, suspended but not by
  //    request ("waiting for goal 2 (wave)"), and resumes by itself when the scheduler
  //    picks it (priority, deadline, success, arrival).
  [[nodiscard]] Result<void> Resume(GoalId id);
  // Cancels a goal that has not ended; a running primitive is asked to stop. Without a
  // running primitive the goal ends (canceled) before this returns; with one, as soon as
  // the primitive returns, even when it completed despite the stop (a stop in its last
  // moment) and even when the goal is suspended. Errors: kNotFound, kFailedPrecondition
  // when it has ended.
  [[nodiscard]] Result<void> Cancel(GoalId id);

  // Synchronous driving. Step() performs one event of the goal that should run now and
  // returns false when no goal can run (none pending or active, or all suspended).
  bool Step();
  // Runs until a step unifying with `step` that had not finished when called has
  // finished, in the goal `id` (or any goal). Errors: kFailedPrecondition when no goal
  // can run; kNotFound when the goals end without such a step finishing.
  [[nodiscard]] Result<void> RunUntilFinished(const Term& step,
                                              std::optional<GoalId> id = std::nullopt);
  // Runs until no goal can run.
  void RunUntilIdle();
  // Runs events while the clock is less than `seconds` ahead of now; with a virtual
  // clock, then advances it to exactly that time. (A primitive that starts before the
  // time is up completes.)
  void RunFor(double seconds, VirtualClock* virtual_clock);

  // Starts the worker thread that drives execution in real time; idempotent.
  void StartWorker();
  // Stops the worker after its current event (a running primitive is asked to stop).
  void StopWorker();
  // Blocks until no goal can run or `timeout_s` passes; returns true when idle.
  bool WaitIdle(double timeout_s);

  // Snapshots for introspection.
  std::optional<Goal> GetGoal(GoalId id) const;
  std::vector<Goal> ActiveGoals() const;   // pending, active, suspended; arrival order
  std::vector<Goal> PastGoals() const;     // ended; in the order they ended
  // The goal that is running (active); else the suspended goal most recently started
  // (or submitted, when none started); else nullopt.
  std::optional<GoalId> CurrentGoal() const;
  // The goal a term refers to (dance), among the goals whose target or action unifies
  // with it: the newest that has started and not ended (running or suspended), else the
  // newest that has not started yet (pending, or suspended before it started), else the
  // one that ended last; nullopt when there is none.
  std::optional<GoalId> FindGoal(const Term& target) const;
  // A copy of the goal's execution tree. Errors: kNotFound.
  [[nodiscard]] Result<ExecutionTree> TreeOf(GoalId id) const;
  // The current, previous or next top-level step of a goal. nullopt when there is none
  // (no current step once the goal has ended; no previous before the first).
  [[nodiscard]] Result<std::optional<StepInfo>> StepOf(StepLocation location, GoalId id) const;

  // The copies a question of self-assessment reads (SnapshotRequest, ManagerSnapshot),
  // taken under the lock in one go. Errors only for a request.goal: kNotFound;
  // kFailedPrecondition when it has not started or has ended.
  [[nodiscard]] Result<ManagerSnapshot> Snapshot(const SnapshotRequest& request) const;
  // The assessment options every answer uses (`assessment` with `estimator`).
  const AssessorOptions& assessor_options() const { return options_.assessment; }
  // The robot's current context.
  Context CurrentContext() const;
  // A copy of the beliefs.
  BeliefStore Beliefs() const;
  const ActionLibrary& library() const { return library_; }

 private:
  struct Entry {
    std::unique_ptr<Goal> goal;
    std::unique_ptr<GoalExecutor> executor;
    std::optional<InSituBaseline> baseline;  // frozen when the goal starts
  };

  // Suspends the goal of `running` for `by` (its justification names `by`, then
  // `suffix`) and notifies. REQUIRES: the lock.
  void Preempt(Entry& running, const Goal& by, std::string_view suffix);
  // The entry of goal `id` when it has not ended. Errors: kNotFound;
  // kFailedPrecondition naming its end. REQUIRES: the lock.
  Result<Entry*> UnendedEntry(GoalId id);
  // The goal of `action` that has started and not ended, newest first; or nullptr.
  const Entry* RunningEntryFor(const Term& action) const;
  // The snapshot of a started entry. REQUIRES: the lock, entry.baseline.
  RunningGoalSnapshot SnapshotOf(const Entry& entry) const;

  // The entry of goal `id` among `active_` and `past_`, or nullptr (one template for
  // both constnesses).
  template <typename Self>
  static auto* FindEntryIn(Self& self, GoalId id);
  Entry* FindEntry(GoalId id);
  const Entry* FindEntry(GoalId id) const;
  // The active goal (at most one is active at a time), or nullptr. REQUIRES: the lock.
  template <typename Self>
  static auto* RunningEntryIn(Self& self);
  Entry* RunningEntry();
  const Entry* RunningEntry() const;
  // The goal that should run now (and activates it), or nullptr.
  Entry* Schedule();
  bool StepLocked(std::unique_lock<std::mutex>& lock);
  bool CanRunLocked() const;
  void MoveToPast(Entry& entry);
  void NotifyGoal(const Goal& goal);
  void WorkerLoop(std::stop_token stop);

  const ActionLibrary& library_;
  PerformanceModel& model_;
  Clock& clock_;
  GoalManagerOptions options_;
  ExecutorEnvironment environment_;
  BeliefStore beliefs_;
  // The manager's own decisions, under its lock: predictions, the order of goals,
  // choose steps, in situ baselines (success only). Long-lived: its fit caches survive
  // until the model changes.
  PlanAssessor decisions_;

  mutable std::mutex mutex_;
  std::condition_variable_any changed_;
  std::vector<Entry> active_;   // arrival order
  std::vector<Entry> past_;     // end order
  GoalId next_id_ = 1;
  bool stepping_ = false;       // an event is in progress (possibly unlocked)
  std::jthread worker_;
};

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_GOAL_MANAGER_H_
