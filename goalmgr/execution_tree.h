// The action execution tree (paper section 3.3): one node per step that has run or
// will run, with its signature, bound arguments, ActionStatus, Justification, times and
// the prediction made before it ran. Condition checks are nodes too. The tree of a
// finished goal stays intact for a posteriori introspection.
#ifndef SELFASSESS_GOALMGR_EXECUTION_TREE_H_
#define SELFASSESS_GOALMGR_EXECUTION_TREE_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "estimators/success_estimate.h"
#include "model/action_script.h"
#include "model/context.h"
#include "model/error.h"
#include "model/performance_model.h"
#include "model/term.h"

namespace selfassess {

enum class ActionStatus {
  kPending,
  kCheckingPreconditions,
  kRunning,
  kPaused,
  kSucceeded,
  kFailed,
  kCanceled,
};
// "pending", "checking-preconditions", "running", "paused", "succeeded", "failed",
// "canceled".
std::string_view ToString(ActionStatus status);
[[nodiscard]] Result<ActionStatus> ParseActionStatus(std::string_view text);
bool IsTerminal(ActionStatus status);

// Why a node ended as it did.
struct Justification {
  enum class Reason {
    kNone,                       // not finished yet
    kSucceeded,                  // every condition held and every step succeeded
    kPreconditionFailed,         // `condition` did not hold before it started
    kOperatingConditionFailed,   // `condition` stopped holding while it ran
    kPostconditionFailed,        // `condition` did not hold after it ended
    kStepFailed,                 // its step `step` (0-based) failed
    kPrimitiveFailed,            // the robot reported a failure (see text)
    kCanceled,                   // canceled by request
    kNotRun,                     // an earlier step failed, so it never ran
    kUnsupported,                // it asks for something this version cannot do
    kConditionFalse,             // an if's `condition` did not hold (its else branch ran)
    kConditionError,             // `condition` could not be evaluated against the beliefs
  };
  Reason reason = Reason::kNone;
  std::optional<Term> condition;
  std::optional<int> step;
  std::string text;  // one English clause: "the pre-condition looking(forward) did not hold"
};
std::string_view ToString(Justification::Reason reason);

// The justification `reason` with its one-clause `text`, the condition it names and
// the 0-based step it points at, when any.
Justification Because(Justification::Reason reason, std::string text,
                      std::optional<Term> condition = std::nullopt,
                      std::optional<int> step = std::nullopt);

using NodeId = int;
inline constexpr NodeId kNoNode = -1;

struct ExecutionNode {
  enum class Kind {
    kAction,     // an action step: a primitive or a script
    kCondition,  // a check of pre-, operating or post-conditions
    kControl,    // an if / retry / choose / repeat step
  };

  NodeId id = kNoNode;
  NodeId parent = kNoNode;
  std::vector<NodeId> children;
  Kind kind = Kind::kAction;
  // For kAction: the ground action term (the signature). For kCondition: the label as
  // a constant (the checked conjunction is `conditions`). For kControl: the step's
  // one-line form as a string ("retry 3 [grasp(cup)]"); for a group: its label.
  Term action;
  std::vector<Term> conditions;        // kCondition
  // kCondition: "pre", "operating", "post", or "if" (an if's condition). kControl: "if",
  // "retry 3", "repeat 4", "choose by success"; a group under a control node:
  // "attempt 2", "run 1", "alternative 2".
  std::string label;
  const ActionScript* script = nullptr;  // kAction: the script that ran it
  // kControl: the control step of the library it runs; nullptr for a group node.
  const Step* step = nullptr;
  // kAction: the script's argument bindings. kControl and kCondition: the bindings of
  // the enclosing script.
  Bindings arguments;
  Context context;                     // the situation when it started
  ActionStatus status = ActionStatus::kPending;
  Justification justification;
  std::optional<double> start_s;
  std::optional<double> end_s;
  std::optional<SuccessEstimate> prediction;  // made just before it ran
  int depth = 0;                       // 0 for the goal's root action
  int ordinal = 0;                     // position among its parent's children
  bool ran = false;                    // it passed its checks and began running

  std::optional<double> duration_s() const {
    if (start_s && end_s) return *end_s - *start_s;
    return std::nullopt;
  }
};
std::string_view ToString(ExecutionNode::Kind kind);

class ExecutionTree {
 public:
  // Adds a node under `parent` (kNoNode for the root) and returns its id. The node's
  // id, parent and depth are set here.
  NodeId Add(ExecutionNode node, NodeId parent);
  // REQUIRES: 0 <= id < size().
  ExecutionNode& node(NodeId id);
  const ExecutionNode& node(NodeId id) const;
  std::size_t size() const { return nodes_.size(); }
  bool empty() const { return nodes_.empty(); }
  // The goal's root action node, or kNoNode when the tree is empty.
  NodeId root() const { return nodes_.empty() ? kNoNode : 0; }
  const std::vector<ExecutionNode>& nodes() const { return nodes_; }
  // The action-step children of a node (condition checks left out), in order.
  std::vector<NodeId> StepChildren(NodeId id) const;

 private:
  std::vector<ExecutionNode> nodes_;
};

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_EXECUTION_TREE_H_
