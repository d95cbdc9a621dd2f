#include "goalmgr/control/control_runner.h"

#include "goalmgr/control/choose_runner.h"
#include "goalmgr/control/if_runner.h"
#include "goalmgr/control/repeat_runner.h"
#include "goalmgr/control/retry_runner.h"

namespace selfassess {

void ControlRunner::GroupEnded(ControlHost& host, NodeId node, NodeId group) {
  (void)host;
  (void)node;
  (void)group;
  SELFASSESS_CHECK(false && "GroupEnded of a runner that starts no groups");
}

std::unique_ptr<ControlRunner> MakeControlRunner(const Step& step) {
  switch (step.kind) {
    case Step::Kind::kIf: return std::make_unique<IfRunner>();
    case Step::Kind::kRetry: return std::make_unique<RetryRunner>();
    case Step::Kind::kRepeat: return std::make_unique<RepeatRunner>();
    case Step::Kind::kChoose: return std::make_unique<ChooseRunner>();
    case Step::Kind::kAction: break;
  }
  SELFASSESS_CHECK(false && "MakeControlRunner of an action step");
  return nullptr;
}

}  // namespace selfassess
