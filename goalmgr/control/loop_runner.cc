#include "goalmgr/control/loop_runner.h"

namespace selfassess {

void LoopRunner::StartNextGroup(ControlHost& host, NodeId node) {
  ++runs_;
  const Step& step = *host.execution_tree().node(node).step;
  host.StartGroup(node, GroupLabel(runs_), GroupSteps(step));
}

void LoopRunner::GroupEnded(ControlHost& host, NodeId node, NodeId group) {
  const ExecutionNode& ended = host.execution_tree().node(group);
  const ActionStatus status = ended.status;
  const std::string label = ended.label;
  const std::string reason = ended.justification.text;
  if (status == ActionStatus::kCanceled) {
    host.End(node, ActionStatus::kCanceled,
             Because(Justification::Reason::kCanceled, label + " was canceled",
                     std::nullopt, runs_ - 1));
    return;
  }
  Ended(host, node, status == ActionStatus::kSucceeded, reason);
}

}  // namespace selfassess
