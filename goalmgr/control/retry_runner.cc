// `retry: STEPS, attempts: N`: runs the steps up to N times, until an attempt succeeds.
//
//   - retry: grasp(cup)        retry 3 ─┬─ attempt 1 ── grasp(cup)   failed
//     attempts: 3                       └─ attempt 2 ── grasp(cup)   succeeded
//
// The node succeeds with the first attempt that does ("attempt 2 of 3 succeeded") and
// fails when the last fails ("all 3 attempts failed; the last: ..."). A failed
// attempt's failure post-conditions stay applied when the next one starts.
#include <fmt/format.h>

#include <algorithm>
#include <memory>

#include "goalmgr/control/loop_runner.h"
#include "goalmgr/control/runners.h"

namespace selfassess {
namespace {

class RetryRunner : public LoopRunner {
 public:
  void Start(ControlHost& host, NodeId node) override {
    attempts_ = std::max(host.execution_tree().node(node).step->attempts, 1);
    StartNextGroup(host, node);
  }

 private:
  std::string GroupLabel(int run) const override {
    return fmt::format("attempt {}", run);
  }
  const std::vector<Step>& GroupSteps(const Step& step) const override {
    return step.body;
  }

  void Ended(ControlHost& host, NodeId node, bool succeeded,
             const std::string& reason) override {
    if (succeeded) {
      host.End(node, ActionStatus::kSucceeded,
               Because(Justification::Reason::kSucceeded,
                       fmt::format("attempt {} of {} succeeded", runs(), attempts_)));
      return;
    }
    if (runs() < attempts_) return StartNextGroup(host, node);
    // The last attempt failed: its reason is the step's.
    const std::string text =
        attempts_ == 1
            ? fmt::format("its only attempt failed: {}", reason)
            : fmt::format("all {} attempts failed; the last: {}", attempts_, reason);
    host.End(node, ActionStatus::kFailed,
             Because(Justification::Reason::kStepFailed, text, std::nullopt, runs() - 1));
  }

  int attempts_ = 1;
};

}  // namespace

std::unique_ptr<ControlRunner> MakeRetryRunner() {
  return std::make_unique<RetryRunner>();
}

}  // namespace selfassess
