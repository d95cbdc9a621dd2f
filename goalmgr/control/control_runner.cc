#include "goalmgr/control/control_runner.h"

#include "goalmgr/control/runners.h"

namespace selfassess {

void ControlRunner::GroupEnded(ControlHost& host, NodeId node, NodeId group) {
  (void)host;
  (void)node;
  (void)group;
  SELFASSESS_CHECK(false && "GroupEnded of a runner that starts no groups");
}

std::unique_ptr<ControlRunner> MakeControlRunner(const Step& step) {
  switch (step.kind) {
    case Step::Kind::kIf:
      return MakeIfRunner();
    case Step::Kind::kRetry:
      return MakeRetryRunner();
    case Step::Kind::kRepeat:
      return MakeRepeatRunner();
    case Step::Kind::kChoose:
      return MakeChooseRunner();
    case Step::Kind::kAction:
      break;
  }
  SELFASSESS_CHECK(false && "MakeControlRunner of an action step");
  return nullptr;
}

}  // namespace selfassess
