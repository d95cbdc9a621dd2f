// The part that retry, repeat and choose share: they run groups of steps one after
// another under their node ("attempt 1", "run 2", "alternative 1"), and a group that
// was canceled ends the step canceled ("attempt 2 was canceled").
#ifndef SELFASSESS_GOALMGR_CONTROL_LOOP_RUNNER_H_
#define SELFASSESS_GOALMGR_CONTROL_LOOP_RUNNER_H_

#include <string>
#include <vector>

#include "goalmgr/control/control_runner.h"

namespace selfassess {

class LoopRunner : public ControlRunner {
 public:
  void GroupEnded(ControlHost& host, NodeId node, NodeId group) final;

 protected:
  // Starts group number runs() + 1: its label and its steps come from the subclass.
  void StartNextGroup(ControlHost& host, NodeId node);
  // The group `runs()` ended, succeeded or failed (`reason`: its justification).
  virtual void Ended(ControlHost& host, NodeId node, bool succeeded,
                     const std::string& reason) = 0;
  // The label of group number `run` (1-based): "attempt 2", "run 1".
  virtual std::string GroupLabel(int run) const = 0;
  // The steps every group of the control step `step` runs.
  virtual const std::vector<Step>& GroupSteps(const Step& step) const = 0;

  // How many groups have been started.
  int runs() const { return runs_; }

 private:
  int runs_ = 0;
};

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_CONTROL_LOOP_RUNNER_H_
