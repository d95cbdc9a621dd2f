// `repeat: STEPS, times: N`: runs the steps exactly N times; the first failed run ends
// it.
//
//   - repeat: [raise(arms), lower(arms)]   repeat 2 ─┬─ run 1 ── raise(arms), lower(arms)
//     times: 2                                       └─ run 2 ── raise(arms), lower(arms)
//
// The node succeeds when every run does ("all 2 runs succeeded"; with times: 0 at once,
// "nothing to do") and fails with the first run that fails ("run 2 of 2 failed: ...").
#include <fmt/format.h>

#include <memory>

#include "goalmgr/control/loop_runner.h"
#include "goalmgr/control/runners.h"

namespace selfassess {
namespace {

class RepeatRunner : public LoopRunner {
 public:
  void Start(ControlHost& host, NodeId node) override {
    times_ = host.execution_tree().node(node).step->times;
    if (times_ > 0) return StartNextGroup(host, node);
    host.End(node, ActionStatus::kSucceeded,
             Because(Justification::Reason::kSucceeded,
                     "it was to run 0 times: nothing to do"));
  }

 private:
  std::string GroupLabel(int run) const override { return fmt::format("run {}", run); }
  const std::vector<Step>& GroupSteps(const Step& step) const override {
    return step.body;
  }

  void Ended(ControlHost& host, NodeId node, bool succeeded,
             const std::string& reason) override {
    if (!succeeded) {
      // The first failed run ends the step.
      host.End(node, ActionStatus::kFailed,
               Because(Justification::Reason::kStepFailed,
                       fmt::format("run {} of {} failed: {}", runs(), times_, reason),
                       std::nullopt, runs() - 1));
    } else if (runs() == times_) {
      host.End(node, ActionStatus::kSucceeded,
               Because(Justification::Reason::kSucceeded,
                       times_ == 1 ? std::string("its only run succeeded")
                                   : fmt::format("all {} runs succeeded", times_)));
    } else {
      StartNextGroup(host, node);
    }
  }

  int times_ = 0;
};

}  // namespace

std::unique_ptr<ControlRunner> MakeRepeatRunner() {
  return std::make_unique<RepeatRunner>();
}

}  // namespace selfassess
