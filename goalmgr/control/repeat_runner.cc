#include "goalmgr/control/repeat_runner.h"

#include <fmt/format.h>

namespace selfassess {

void RepeatRunner::Start(ControlHost& host, NodeId node) {
  times_ = host.execution_tree().node(node).step->times;
  if (times_ <= 0) {
    host.End(node, ActionStatus::kSucceeded,
             Because(Justification::Reason::kSucceeded, "it was to run 0 times: nothing to do"));
    return;
  }
  StartNextGroup(host, node);
}

std::string RepeatRunner::GroupLabel(int run) const { return fmt::format("run {}", run); }

void RepeatRunner::Ended(ControlHost& host, NodeId node, bool succeeded,
                         const std::string& reason) {
  if (!succeeded) {
    host.End(node, ActionStatus::kFailed,
             Because(Justification::Reason::kStepFailed,
                     fmt::format("run {} of {} failed: {}", runs(), times_, reason),
                     std::nullopt, runs() - 1));
  } else if (runs() < times_) {
    StartNextGroup(host, node);
  } else {
    host.End(node, ActionStatus::kSucceeded,
             Because(Justification::Reason::kSucceeded,
                     times_ == 1 ? std::string("its only run succeeded")
                                 : fmt::format("all {} runs succeeded", times_)));
  }
}

}  // namespace selfassess
