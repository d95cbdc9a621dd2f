// GoalExecutor's side of the control-step seam (goalmgr/control/control_runner.h): a
// control node started through its runner, and the ControlHost the runners act through
// (branches and groups of steps as frames, ending a node, choosing an alternative,
// recording an observed condition).
#include <memory>
#include <utility>

#include "goalmgr/goal_executor.h"

namespace selfassess {

void GoalExecutor::StartControl(NodeId id) {
  ExecutionNode& node = tree_.node(id);
  SELFASSESS_CHECK(node.step != nullptr);
  node.status = ActionStatus::kRunning;
  node.ran = true;
  NotifyNode(id);
  std::shared_ptr<ControlRunner> runner = MakeControlRunner(*node.step);
  if (node.step->kind != Step::Kind::kIf) {
    // An if's branch is a group of the if node itself; the others keep their runner.
    Frame frame;
    frame.kind = Frame::Kind::kControl;
    frame.node = id;
    frame.runner = runner;
    frames_.push_back(std::move(frame));
  }
  runner->Start(*this, id);
}

void GoalExecutor::RunBranch(NodeId node, const std::vector<Step>& steps,
                             std::string why) {
  tree_.node(node).justification =
      Because(Justification::Reason::kNone, why);  // while it runs
  NotifyNode(node);
  AddStepNodes(node, steps);
  PushStepsFrame(Frame::Kind::kGroup, node, std::move(why));
}

NodeId GoalExecutor::StartGroup(NodeId node, std::string label,
                                const std::vector<Step>& steps) {
  ExecutionNode group;
  group.kind = ExecutionNode::Kind::kControl;
  group.label = std::move(label);
  group.action = Term::String(group.label);
  group.arguments = tree_.node(node).arguments;
  group.context = env_.robot->CurrentContext();
  group.start_s = env_.clock->NowS();
  group.status = ActionStatus::kRunning;
  group.ran = true;
  const NodeId group_id = tree_.Add(std::move(group), node);
  NotifyNode(group_id);
  AddStepNodes(group_id, steps);
  PushStepsFrame(Frame::Kind::kGroup, group_id);
  return group_id;
}

void GoalExecutor::End(NodeId node, ActionStatus status, Justification justification) {
  if (!frames_.empty() && frames_.back().kind == Frame::Kind::kControl &&
      frames_.back().node == node) {
    frames_.pop_back();
  }
  Finish(node, status, std::move(justification));
}

Result<AlternativeChoice> GoalExecutor::ChooseAlternative(const Step& choose,
                                                          const Bindings& bindings,
                                                          const Context& context) {
  if (!env_.choose) {
    return MakeError(ErrorCode::kFailedPrecondition, "no way to choose was given");
  }
  return env_.choose(choose, bindings, context);
}

void GoalExecutor::RecordCondition(NodeId check_node, const Term& signature_term,
                                   bool held) {
  auto signature = Signature::FromTerm(signature_term);
  if (!signature) return;
  const ExecutionNode& node = tree_.node(check_node);
  Observation observation{*signature, node.context,
                          held ? Outcome::kSuccess : Outcome::kFailure, 0.0};
  if (!env_.model->Record(observation)) return;
  for (ExecutionObserver* observer : env_.observers) {
    observer->OnExecution(goal_, node, observation);
  }
}

}  // namespace selfassess
