// The executor of one goal: walks its action script through the execution tree, one
// event at a time. Pre-conditions are checked against the BeliefStore before a step,
// operating conditions are watched between steps, post-conditions are applied and
// checked after; primitives run through the Robot. After every step it records the
// outcome in the PerformanceModel and tells every ExecutionObserver. The GoalManager
// owns executors and serializes access to them with its lock.
#ifndef SELFASSESS_GOALMGR_EXECUTOR_H_
#define SELFASSESS_GOALMGR_EXECUTOR_H_

#include <mutex>
#include <optional>
#include <stop_token>
#include <vector>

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

// What the executor works with; nothing here is owned.
struct ExecutorEnvironment {
  const ActionLibrary* library = nullptr;
  BeliefStore* beliefs = nullptr;
  PerformanceModel* model = nullptr;
  Robot* robot = nullptr;
  Clock* clock = nullptr;
  EstimatorOptions estimator_options;
  std::vector<ExecutionObserver*> observers;
};

class GoalExecutor {
 public:
  // Builds the tree's root node (and, for a script, its pending step nodes) for the
  // selected action. Takes no time and runs nothing.
  GoalExecutor(Goal& goal, const Selection& selection, ExecutorEnvironment& environment);

  // Performs the next event: starting a step (pre-condition check, prediction, and for
  // a primitive, running it to its end) or finishing a script. `lock` is held on entry
  // and on return; it is released while a primitive runs on the robot, so that other
  // threads can query and suspend meanwhile. Sets the goal's status when it ends.
  // REQUIRES: !finished().
  void Advance(std::unique_lock<std::mutex>& lock);

  bool finished() const { return finished_; }
  // True while a primitive runs on the robot (the lock is then released).
  bool in_primitive() const { return in_primitive_; }

  // Marks the step that would start next as paused (the goal was suspended at a step
  // boundary), or clears that mark on resume.
  void MarkPaused();
  void ClearPaused();
  // Cancels: a running primitive is asked to stop; the next Advance() ends the goal.
  void RequestCancel();

  const ExecutionTree& tree() const { return tree_; }
  Goal& goal() { return goal_; }

 private:
  // One script being executed: its node and the step nodes still to start.
  struct Frame {
    NodeId node = kNoNode;
    std::vector<NodeId> steps;
    std::size_t next = 0;
  };

  void AddStepNodes(NodeId script_node);
  // Starts `id`: checks pre-conditions, predicts, runs a primitive or pushes a frame.
  void Start(NodeId id, std::unique_lock<std::mutex>& lock);
  void RunPrimitive(NodeId id, std::unique_lock<std::mutex>& lock);
  void CompleteScript();
  // Ends node `id` with `status`; records the observation when it ran; applies
  // failure post-conditions on failure; then propagates to the enclosing frame.
  void Finish(NodeId id, ActionStatus status, Justification justification);
  // A step of the innermost frame ended unsuccessfully: that frame's script fails.
  void PropagateFailure(NodeId failed_child);
  void EndGoal();
  // Adds a condition-check node under `parent`, evaluates `conditions`, and returns the
  // first failing condition (nullopt when all hold). A belief-store error counts as a
  // failure and is named in the node's justification.
  std::optional<Term> CheckConditions(NodeId parent, const std::string& label,
                                      const std::vector<Term>& conditions);
  // Checks the operating conditions of every running script, outermost first; fails
  // the innermost frames up to and including the violated one. Returns false then.
  bool WatchOperatingConditions();
  void Predict(NodeId id);
  void Record(NodeId id, Outcome outcome);
  void NotifyNode(NodeId id);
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

#endif  // SELFASSESS_GOALMGR_EXECUTOR_H_
