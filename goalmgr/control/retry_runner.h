// `retry: STEPS, attempts: N`: runs the steps up to N times, until an attempt succeeds.
//
//   - retry: grasp(cup)        retry 3 ─┬─ attempt 1 ── grasp(cup)   failed
//     attempts: 3                       └─ attempt 2 ── grasp(cup)   succeeded
//
// The node succeeds with the first attempt that does ("attempt 2 of 3 succeeded") and
// fails when the last fails ("all 3 attempts failed; the last: ..."). A failed
// attempt's failure post-conditions stay applied when the next one starts.
#ifndef SELFASSESS_GOALMGR_CONTROL_RETRY_RUNNER_H_
#define SELFASSESS_GOALMGR_CONTROL_RETRY_RUNNER_H_

#include "goalmgr/control/loop_runner.h"

namespace selfassess {

class RetryRunner : public LoopRunner {
 public:
  void Start(ControlHost& host, NodeId node) override;

 private:
  void Ended(ControlHost& host, NodeId node, bool succeeded, const std::string& reason) override;
  std::string GroupLabel(int run) const override;
  const std::vector<Step>& GroupSteps(const Step& step) const override { return step.body; }

  int attempts_ = 1;
};

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_CONTROL_RETRY_RUNNER_H_
