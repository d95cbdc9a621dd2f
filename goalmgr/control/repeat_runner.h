// `repeat: STEPS, times: N`: runs the steps exactly N times; the first failed run ends
// it.
//
//   - repeat: [raise(arms), lower(arms)]   repeat 2 ─┬─ run 1 ── raise(arms), lower(arms)
//     times: 2                                       └─ run 2 ── raise(arms), lower(arms)
//
// The node succeeds when every run does ("all 2 runs succeeded"; with times: 0 at once,
// "nothing to do") and fails with the first run that fails ("run 2 of 2 failed: ...").
#ifndef SELFASSESS_GOALMGR_CONTROL_REPEAT_RUNNER_H_
#define SELFASSESS_GOALMGR_CONTROL_REPEAT_RUNNER_H_

#include "goalmgr/control/loop_runner.h"

namespace selfassess {

class RepeatRunner : public LoopRunner {
 public:
  void Start(ControlHost& host, NodeId node) override;

 private:
  void Ended(ControlHost& host, NodeId node, bool succeeded, const std::string& reason) override;
  std::string GroupLabel(int run) const override;
  const std::vector<Step>& GroupSteps(const Step& step) const override { return step.body; }

  int times_ = 0;
};

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_CONTROL_REPEAT_RUNNER_H_
