// `if: [CONDITIONS], then: STEPS, else: STEPS` (p: optional): decides its conjunction
// when execution reaches it and runs the branch it decided, as its own children.
//
//   - if: [far(person)]      if ─┬─ if (check)   far(person) held (observed by the robot)
//     p: 0.4                     └─ walk(closer)
//     then: [walk(closer)]
//
// An `if` with p: is observed when every condition is ground and the robot can observe
// each one (Robot::Observe): the observation is recorded like an action's outcome
// (under ConditionSignature, model/signature.h) and the beliefs brought in line with
// it. Otherwise — no p:, or the robot cannot observe — the beliefs decide. The check
// node succeeds when the conjunction held, fails with kConditionFalse when not (the
// else branch runs), and fails with kConditionError when the beliefs cannot evaluate
// it (the if fails too). With no branch to run the node succeeds at once.
#ifndef SELFASSESS_GOALMGR_CONTROL_IF_RUNNER_H_
#define SELFASSESS_GOALMGR_CONTROL_IF_RUNNER_H_

#include <optional>
#include <string>

#include "goalmgr/control/control_runner.h"

namespace selfassess {

class IfRunner : public ControlRunner {
 public:
  void Start(ControlHost& host, NodeId node) override;

 private:
  // Decides the conjunction under a check node added to `node`; whether it held, and in
  // `why` how it was decided. nullopt when the beliefs could not evaluate it.
  std::optional<bool> Decide(ControlHost& host, NodeId node, std::string& why);
};

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_CONTROL_IF_RUNNER_H_
