// The control steps of an action script (DESIGN.md section 4) as the executor runs
// them: one runner class per kind of step, in the way a behaviour tree gives each
// control node a class of its own. A runner decides what its step does next; the
// executor (goalmgr/goal_executor.h) does it, through the ControlHost below.
//
// The contract, for the kControl node `node` of one control step:
//  - Start(node): the node is running. The runner decides (an if's condition, a
//    choose's alternative), then either ends the node at once (End) or has the host run
//    a group of steps (RunBranch, StartGroup).
//  - GroupEnded(node, group): a group it started ended, succeeded, failed or canceled.
//    The runner starts the next group or ends the node. A group that was canceled ends
//    its loop canceled (LoopRunner).
//  - halting: a runner holds nothing outside its frame. When its step is stopped from
//    outside (an operating condition of an enclosing script stopped holding), the
//    executor ends the groups inside and the node itself, failed, and the runner goes
//    with its frame; a cancel ends the running group canceled, which GroupEnded hears.
// The tree each kind grows is written at its runner (and in goalmgr/goal_executor.h).
#ifndef SELFASSESS_GOALMGR_CONTROL_CONTROL_RUNNER_H_
#define SELFASSESS_GOALMGR_CONTROL_CONTROL_RUNNER_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "goalmgr/condition_check.h"
#include "goalmgr/execution_tree.h"
#include "goalmgr/robot.h"
#include "model/action_script.h"
#include "model/belief_store.h"
#include "model/context.h"
#include "model/error.h"
#include "model/term.h"

namespace selfassess {

// The alternative a `choose` step takes and why.
struct AlternativeChoice {
  int index = 0;       // 0-based
  std::string reason;  // "by success: 0.81 vs 0.64", "by duration: 2.0 s vs 3.5 s"
};

// What a runner may do in the goal it runs in: the executor's side of the seam. Every
// method works on the execution tree of that goal, under the goal manager's lock.
class ControlHost {
 public:
  virtual ~ControlHost() = default;

  virtual ExecutionTree& execution_tree() = 0;
  virtual BeliefStore& beliefs() = 0;
  virtual Robot& robot() = 0;
  // Tells the observers that node `id` changed.
  virtual void NotifyNode(NodeId id) = 0;

  // Adds a check node of `kind` for `conditions` (substituted by the parent's
  // arguments) under `parent`, not yet settled, and returns its id. Adds a node:
  // references into the tree taken before may dangle after.
  virtual NodeId AddCheck(NodeId parent, ConditionCheck kind,
                          const std::vector<Term>& conditions) = 0;
  // Settles check node `check` of `kind` (the kind it was added as) from `failing` (the
  // first condition that did not hold, nullopt when all held, or the belief store's
  // error, a kConditionError) and returns the failing condition.
  virtual std::optional<Term> SettleCheck(NodeId check, ConditionCheck kind,
                                          const Result<std::optional<Term>>& failing) = 0;
  // Records an observed condition like an action's execution, under its check node.
  virtual void RecordCondition(NodeId check, const Term& signature, bool held) = 0;

  // Runs `steps` as the group of `node` itself (an if's branch: the steps become its
  // children). The node then ends with its last step: succeeded when every step did,
  // its justification "WHY and every step succeeded"; failed or canceled with the
  // first step that did not succeed.
  virtual void RunBranch(NodeId node, const std::vector<Step>& steps,
                         std::string why) = 0;
  // Adds a running group node labelled `label` under `node` and runs `steps` in it;
  // GroupEnded(node, group) follows when it ends. Returns the group's id.
  virtual NodeId StartGroup(NodeId node, std::string label,
                            const std::vector<Step>& steps) = 0;
  // Ends `node` with `status`: failure post-conditions, observers, and the enclosing
  // script or group goes on. The runner must not touch the node afterwards.
  virtual void End(NodeId node, ActionStatus status, Justification justification) = 0;
  // The alternative of a `choose` step to run, by the goal manager's choice (its
  // callback, else the plan assessment), in `context`. Errors: why the alternatives
  // cannot be assessed.
  virtual Result<AlternativeChoice> ChooseAlternative(const Step& choose,
                                                      const Bindings& bindings,
                                                      const Context& context) = 0;
};

class ControlRunner {
 public:
  virtual ~ControlRunner() = default;

  // See the file comment. `node` is a kControl node whose step() is this runner's.
  virtual void Start(ControlHost& host, NodeId node) = 0;
  // See the file comment. Only a runner that starts groups (StartGroup) hears of them:
  // the default is never called (it aborts).
  virtual void GroupEnded(ControlHost& host, NodeId node, NodeId group);
};

// The runner of a control step (if, retry, repeat or choose). REQUIRES:
// step.kind != Step::Kind::kAction.
std::unique_ptr<ControlRunner> MakeControlRunner(const Step& step);

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_CONTROL_CONTROL_RUNNER_H_
