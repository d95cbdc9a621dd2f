// The executor of one goal: walks its action script through the execution tree, one
// event at a time. Pre-conditions are checked against the BeliefStore before a step,
// operating conditions are watched between steps, post-conditions are applied and
// checked after, in order (each checked right after it is applied, so that
// [not(looking(?any)), looking(left)] holds as meant); primitives run through the Robot.
// A script that fails, or is interrupted by an outer script's operating condition, gets
// its failure post-conditions. The control steps run for real, each by its runner
// (goalmgr/control/): `if` decided by the beliefs (or by an observation, for a
// condition marked `p:`), `retry`, `repeat` and `choose`. After every action it
// records the outcome in the PerformanceModel and tells every ExecutionObserver. The
// GoalManager owns executors and serializes access to them with its lock.
#ifndef SELFASSESS_GOALMGR_GOAL_EXECUTOR_H_
#define SELFASSESS_GOALMGR_GOAL_EXECUTOR_H_

#include <functional>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "goalmgr/action_selector.h"
#include "goalmgr/clock.h"
#include "goalmgr/condition_check.h"
#include "goalmgr/control/control_runner.h"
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

// How the executor has a `choose` step's alternative picked: the index and why, or why
// the alternatives cannot be ranked (the step then fails). The GoalManager builds it
// from its options: their ChooseAlternativeFunction, else ChooseByAssessment
// (goalmgr/control/choose_runner.h) with its own plan assessment.
using AlternativeChooser = std::function<Result<AlternativeChoice>(
    const Step& choose_step, const Bindings& bindings, const Context& context)>;

// What the executor works with; nothing here is owned.
struct ExecutorEnvironment {
  const ActionLibrary* library = nullptr;
  BeliefStore* beliefs = nullptr;
  PerformanceModel* model = nullptr;
  Robot* robot = nullptr;
  Clock* clock = nullptr;
  std::vector<ExecutionObserver*> observers;
  // The prediction made before a node runs; unset, none is made.
  SuccessFunction predict;
  // How a `choose` step picks its alternative; unset, every choose step fails.
  AlternativeChooser choose;
};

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
class GoalExecutor : private ControlHost {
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
  //  kScript   a script's steps; when they are done its post-conditions are applied and
  //            checked (an event of its own).
  //  kGroup    a list of steps run for a control step: the chosen branch of an `if`
  //            (node: the if node) or one attempt / run / alternative (node: a group
  //            node under the retry / repeat / choose node). It ends as soon as its last
  //            step ends.
  //  kControl  a retry, repeat or choose node, its runner deciding what a group's end
  //            means (another attempt, the next run, the end); a kGroup frame for its
  //            current group is always above it.
  // The first failed step ends its kScript or kGroup frame (the rest are kNotRun).
  struct Frame {
    enum class Kind { kScript, kGroup, kControl };
    Kind kind = Kind::kScript;
    NodeId node = kNoNode;
    // kScript, kGroup: one node per step, created when the frame starts.
    std::vector<NodeId> steps;
    std::size_t next = 0;
    // kControl: the step's runner (shared: it stays alive while it ends its own frame).
    std::shared_ptr<ControlRunner> runner;
    // kGroup of an if: how the branch was decided, for the node's justification ("far(person)
    // held (observed)").
    std::string why;
  };

  // ControlHost: what the control-step runners do through the executor.
  ExecutionTree& execution_tree() override { return tree_; }
  BeliefStore& beliefs() override { return *env_.beliefs; }
  Robot& robot() override { return *env_.robot; }
  void NotifyNode(NodeId id) override;
  NodeId AddCheck(NodeId parent, ConditionCheck kind,
                  const std::vector<Term>& conditions) override;
  std::optional<Term> SettleCheck(NodeId check_id, ConditionCheck kind,
                                  const Result<std::optional<Term>>& failing) override;
  void RecordCondition(NodeId check_node, const Term& signature, bool held) override;
  void RunBranch(NodeId node, const std::vector<Step>& steps, std::string why) override;
  NodeId StartGroup(NodeId node, std::string label, const std::vector<Step>& steps) override;
  void End(NodeId node, ActionStatus status, Justification justification) override;
  Result<AlternativeChoice> ChooseAlternative(const Step& choose, const Bindings& bindings,
                                              const Context& context) override;

  // Pushes a kScript or kGroup frame over node `node`'s step children.
  void PushStepsFrame(Frame::Kind kind, NodeId node, std::string why = {});
  // Adds a pending node under `parent` for each of `steps`, under the parent's
  // arguments (a script's own bindings; a control or group node carries its script's).
  void AddStepNodes(NodeId parent, const std::vector<Step>& steps);
  // Ends the goal when a cancel was requested: the next step, or the innermost node.
  void AdvanceCanceled();
  // Starts `id`: checks pre-conditions, predicts, runs a primitive or pushes a frame.
  void Start(NodeId id, std::unique_lock<std::mutex>& lock);
  // Starts the kControl node `id` through the runner of its step.
  void StartControl(NodeId id);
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
  // Adds a check node of `kind` under `parent`, evaluates `conditions`, and returns the
  // first failing condition (nullopt when all hold). A belief-store error counts as a
  // failure (kConditionError) and is named in the node's justification. Adds a node:
  // references into the tree taken before the call may dangle after it.
  std::optional<Term> CheckConditions(NodeId parent, ConditionCheck kind,
                                      const std::vector<Term>& conditions);
  // Applies the failure post-conditions of the script node `id` (none for a node without
  // a script); a failure to apply them is appended to its justification.
  void ApplyFailurePostConditions(NodeId id);
  // Checks the operating conditions of every running script, outermost first; fails
  // the innermost frames up to and including the violated one. Returns false then.
  bool WatchOperatingConditions();
  // Ends every frame inside frames_[outer] (innermost first) and that one, failed by
  // the operating condition `failing` of `violated_action` (`what` in words).
  void StopByOperatingCondition(std::size_t outer, const std::optional<Term>& failing,
                                const std::string& what, const std::string& violated_action);
  void Predict(NodeId id);
  void Record(NodeId id, Outcome outcome);
  void NotifyGoal();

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

#endif  // SELFASSESS_GOALMGR_GOAL_EXECUTOR_H_
