// The runner of each kind of control step, one per file of goalmgr/control/, where its
// contract and an example are written. Internal to goalmgr/: the executor gets one
// through MakeControlRunner (goalmgr/control/control_runner.h).
#ifndef SELFASSESS_GOALMGR_CONTROL_RUNNERS_H_
#define SELFASSESS_GOALMGR_CONTROL_RUNNERS_H_

#include <memory>

#include "goalmgr/control/control_runner.h"

namespace selfassess {

std::unique_ptr<ControlRunner> MakeIfRunner();      // if_runner.cc
std::unique_ptr<ControlRunner> MakeRetryRunner();   // retry_runner.cc
std::unique_ptr<ControlRunner> MakeRepeatRunner();  // repeat_runner.cc
std::unique_ptr<ControlRunner> MakeChooseRunner();  // choose_runner.cc

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_CONTROL_RUNNERS_H_
