// The executor of one goal: walks its action script through the execution tree, one
// event at a time. Pre-conditions are checked against the BeliefStore before a step,
// operating conditions are watched between steps, post-conditions are applied and
// checked after, in order (each checked right after it is applied, so that
// [not(looking(?any)), looking(left)] holds as meant); primitives run through the Robot.
// A script that fails, or is interrupted by an outer script's operating condition, gets
// its failure post-conditions. The control steps run for real:
// `if` decided by the beliefs (or by an observation, for a condition marked `p:`),
// `retry`, `repeat` and `choose` (goalmgr/control_steps.cc). After every action it
// records the outcome in the PerformanceModel and tells every ExecutionObserver. The
// GoalManager owns executors and serializes access to them with its lock.
#ifndef SELFASSESS_GOALMGR_EXECUTOR_H_
#define SELFASSESS_GOALMGR_EXECUTOR_H_

#include <functional>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "estimators/plan_assessor.h"
#include "estimators/success_estimator.h"
#include "goalmgr/action_selector.h"
#include "goalmgr/clock.h"
#include "goalmgr/execution_tree.h"
#include "goalmgr/goal.h"
#include "goalmgr/observer.h"
#include "goalmgr/robot.h"
#include "model/action_library.h"
#include "model/belief_store.h"
#include "model/performance_model.h"

namespace selfassess {

// How a `choose` step picks its alternative when the executor reaches it: returns the
// 0-based index of the alternative of `choose_step` to run, given the bindings of the
// enclosing script and the robot's context at that moment. Called with the goal
// manager's lock held: it must be quick and must not call back into the GoalManager.
// An index out of range fails the choose step (naming the index).
using ChooseAlternativeFunction = std::function<int(
    const Step& choose_step, const Bindings& bindings, const Context& context)>;

// What the executor works with; nothing here is owned.
struct ExecutorEnvironment {
  const ActionLibrary* library = nullptr;
  BeliefStore* beliefs = nullptr;
  PerformanceModel* model = nullptr;
  Robot* robot = nullptr;
  Clock* clock = nullptr;
  // How a `choose` step ranks its alternatives when choose_alternative is unset
  // (ChooseByAssessment below); its `success` options also make the predictions when
  // predict is unset.
  AssessorOptions assessment_options;
  std::vector<ExecutionObserver*> observers;
  // Default unset: ChooseByAssessment below.
  ChooseAlternativeFunction choose_alternative;
  // The prediction made before a node runs; when unset, the SuccessEstimator's (with
  // assessment_options.success).
  SuccessFunction predict;
};

// The alternative a `choose` step takes and why.
struct AlternativeChoice {
  int index = 0;       // 0-based
  std::string reason;  // "by success: 0.81 vs 0.64", "by duration: 2.0 s vs 3.5 s"
};

// The executor's default choice for a `choose` step: the alternative the plan
// assessment (estimators/plan_assessor.h) prefers now, under the current beliefs and in
// `context`: by success the highest P(success) of the alternative's plan (exact where
// the plan allows, else sampled; shared signatures counted once), by duration the
// lowest median duration (sampled, seeded); ties go to the first alternative. The
// reason lists the figures: "by success: 0.15 vs 0.45", "by duration: 2.0 s vs 3.5 s".
// Errors: those of the assessment (an alternative naming an unknown action, a plan
// beyond the build limits). Nothing is modified; thread-safe for a model and beliefs
// not being written meanwhile. REQUIRES: choose_step.kind == Step::Kind::kChoose.
[[nodiscard]] Result<AlternativeChoice> ChooseByAssessment(
    const Step& choose_step, const Bindings& bindings, const Context& context,
    const ActionLibrary& library, const PerformanceModel& model, const BeliefStore* beliefs,
    const AssessorOptions& options);

// The tree a script grows. A script node's step children are one node per step of the
// script, in order (a top-level control step is one top-level step). Control steps:
//   if      kControl "if": a kCondition "if" check (succeeded when the conjunction held,
//           failed with kConditionFalse when not), then the chosen branch's step nodes
//           (none for the branch not taken, none for an omitted else).
//   retry   kControl "retry N": one kControl "attempt k" group per attempt started, each
//           holding that attempt's step nodes.
//   repeat  kControl "repeat N": one kControl "run k" group per run started.
//   choose  kControl "choose by success|duration": one kControl "alternative k" group with
//           the chosen alternative's step nodes; the node's justification names the choice.
// Group and control nodes carry the enclosing script's bindings; they are never recorded
// as executions. An observed `if` condition is recorded (PerformanceModel and
// OnExecution) under its check node, with the condition (or and(c1, c2, ...)) as its
// signature, success when it held, duration 0.
class GoalExecutor {
 public:
  // Builds the tree's root node (and, for a script, its pending step nodes) for the
  // selected action. Takes no time and runs nothing.
  GoalExecutor(Goal& goal, const Selection& selection, ExecutorEnvironment& environment);

  // Performs the next event: starting a step (pre-condition check, prediction, and for
  // a primitive, running it to its end; for a control step, deciding it and adding its
  // first inner step nodes) or finishing a script. `lock` is held on entry
  // and on return; it is released while a primitive runs on the robot, so that other
  // threads can query and suspend meanwhile. Sets the goal's status when it ends.
  // REQUIRES: !finished().
  void Advance(std::unique_lock<std::mutex>& lock);

  bool finished() const { return finished_; }
  // True while a primitive runs on the robot (the lock is then released).
  bool in_primitive() const { return in_primitive_; }

  // Marks the step that would start next as paused (the goal was suspended at a step
  // boundary), or clears that mark on resume. The step may be inside a control step
  // (a branch, an attempt, a run): the innermost frame with a step left is searched.
  // Nothing is marked when the next step would be in a group not started yet (a script
  // ending a retry's attempt still has to apply its post-conditions).
  void MarkPaused();
  void ClearPaused();
  // Cancels: a running primitive is asked to stop; the next Advance() ends the goal
  // (each Advance() after a cancel ends nodes, it never starts one).
  void RequestCancel();
  // True once RequestCancel() was called (the goal may not have ended yet).
  bool cancel_requested() const { return cancel_requested_; }

  const ExecutionTree& tree() const { return tree_; }
  Goal& goal() { return goal_; }

 private:
  // One level of the frame machine.
  //  kScript  a script's steps; when they are done its post-conditions are applied and
  //           checked (an event of its own).
  //  kGroup   a list of steps run for a control step: the chosen branch of an `if`
  //           (node: the if node) or one attempt / run / alternative (node: a group
  //           node under the retry / repeat / choose node). It ends as soon as its last
  //           step ends.
  //  kLoop    a retry, repeat or choose node running its groups one after the other;
  //           a kGroup frame for its current group is always above it.
  // The first failed step ends its kScript or kGroup frame (the rest are kNotRun); a
  // kLoop decides what a group's end means (another attempt, the next run, the end).
  struct Frame {
    enum class Kind { kScript, kGroup, kLoop };
    Kind kind = Kind::kScript;
    NodeId node = kNoNode;
    // kScript, kGroup: one node per step, created when the frame starts.
    std::vector<NodeId> steps;
    std::size_t next = 0;
    // kLoop: the control step, the groups started so far, and at most how many.
    const Step* control = nullptr;
    int runs = 0;
    int count = 0;
    int alternative = 0;  // kChoose: the chosen alternative
    // kGroup of an if, kLoop of a choose: how the branch or alternative was decided,
    // for the node's justification ("far(person) held (observed)").
    std::string why;
  };

  // Adds a pending node under `parent` for each of `steps`, under the parent's
  // arguments (a script's own bindings; a control or group node carries its script's).
  void AddStepNodes(NodeId parent, const std::vector<Step>& steps);
  // Starts `id`: checks pre-conditions, predicts, runs a primitive or pushes a frame.
  void Start(NodeId id, std::unique_lock<std::mutex>& lock);
  void RunPrimitive(NodeId id, std::unique_lock<std::mutex>& lock);
  void CompleteScript();
  // The top kGroup frame's steps all succeeded: its node succeeds.
  void CompleteGroup();
  // Ends node `id` with `status`; records the observation when it ran; applies
  // failure post-conditions on failure; then propagates to the enclosing frame.
  void Finish(NodeId id, ActionStatus status, Justification justification);
  // A step of the innermost kScript / kGroup frame ended unsuccessfully: that frame's
  // node fails (or is canceled), its remaining steps are kNotRun.
  void PropagateFailure(NodeId failed_child);
  // Marks the not-started steps of `frame` kCanceled / kNotRun with `text`.
  void SkipRemaining(const Frame& frame, const std::string& text);
  void EndGoal();
  // Adds a condition-check node under `parent`, evaluates `conditions`, and returns the
  // first failing condition (nullopt when all hold). A belief-store error counts as a
  // failure (kConditionError) and is named in the node's justification. Adds a node:
  // references into the tree taken before the call may dangle after it.
  std::optional<Term> CheckConditions(NodeId parent, const std::string& label,
                                      const std::vector<Term>& conditions);
  // The two halves of CheckConditions: adds the (not yet settled) check node for
  // `conditions` under `parent`; then settles it from `failing` (the first condition
  // that did not hold, or the belief-store error) and returns the failing condition;
  // the kind of failure follows the check node's label.
  NodeId AddCheck(NodeId parent, const std::string& label,
                  const std::vector<Term>& conditions);
  std::optional<Term> SettleCheck(NodeId check_id,
                                  const Result<std::optional<Term>>& failing);
  // Applies the failure post-conditions of the script node `id` (none for a node without
  // a script); a failure to apply them is appended to its justification.
  void ApplyFailurePostConditions(NodeId id);
  // Checks the operating conditions of every running script, outermost first; fails
  // the innermost frames up to and including the violated one. Returns false then.
  bool WatchOperatingConditions();
  void Predict(NodeId id);
  void Record(NodeId id, Outcome outcome);
  void NotifyNode(NodeId id);
  void NotifyGoal();

  // Control steps (goalmgr/control_steps.cc). StartControl starts the kControl node
  // `id` (status running): an if decides and pushes its branch, a retry / repeat /
  // choose pushes its kLoop frame and its first group; either may end at once.
  void StartControl(NodeId id);
  void StartIf(NodeId id);
  void StartLoop(NodeId id);
  // Decides an if's conjunction under a kCondition node added to `if_node`: by
  // observation for a `p:` step when every condition is ground under the bindings and
  // the robot observes each one (the observation is recorded and the observed facts
  // asserted or retracted), else by the beliefs. Returns
  // whether it held; nullopt when the beliefs could not be evaluated (the check node
  // then fails with kConditionError, naming why; so does the if node).
  std::optional<bool> DecideIf(NodeId if_node, std::string& why);
  // Adds the next group node of the top kLoop frame and pushes its kGroup frame.
  void StartGroup();
  // The group `group` of the top kLoop frame ended: starts the next one or ends the
  // loop's node.
  void GroupEnded(NodeId group);
  // Records an observed condition like an action's execution, under `check_node`.
  void RecordCondition(NodeId check_node, const Term& signature, bool held);

  Goal& goal_;
  ExecutorEnvironment& env_;
  ExecutionTree tree_;
  std::vector<Frame> frames_;
  std::stop_source stop_;
  bool started_ = false;
  bool finished_ = false;
  bool in_primitive_ = false;
  bool cancel_requested_ = false;
  std::optional<NodeId> paused_node_;
};

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_EXECUTOR_H_
