#include "goalmgr/control/retry_runner.h"

#include <algorithm>

#include <fmt/format.h>

namespace selfassess {

void RetryRunner::Start(ControlHost& host, NodeId node) {
  attempts_ = std::max(host.execution_tree().node(node).step->attempts, 1);
  StartNextGroup(host, node);
}

std::string RetryRunner::GroupLabel(int run) const { return fmt::format("attempt {}", run); }

void RetryRunner::Ended(ControlHost& host, NodeId node, bool succeeded,
                        const std::string& reason) {
  if (succeeded) {
    host.End(node, ActionStatus::kSucceeded,
             Because(Justification::Reason::kSucceeded,
                     fmt::format("attempt {} of {} succeeded", runs(), attempts_)));
  } else if (runs() < attempts_) {
    StartNextGroup(host, node);
  } else {
    host.End(node, ActionStatus::kFailed,
             Because(Justification::Reason::kStepFailed,
                     attempts_ == 1 ? fmt::format("its only attempt failed: {}", reason)
                                    : fmt::format("all {} attempts failed; the last: {}",
                                                  attempts_, reason),
                     std::nullopt, runs() - 1));
  }
}

}  // namespace selfassess
