// ExecutionObserver: how the goal manager reports what happens, like a logger. The CLI
// wires the SQLite experience store in as an observer; goalmgr never includes data/.
#ifndef SELFASSESS_GOALMGR_OBSERVER_H_
#define SELFASSESS_GOALMGR_OBSERVER_H_

#include "estimators/success_estimate.h"
#include "goalmgr/execution_tree.h"
#include "goalmgr/goal.h"
#include "model/performance_model.h"

namespace selfassess {

// Every method is called with the goal manager's lock held, from whichever thread
// drives execution; implementations must be quick and must not call back into the
// GoalManager. Default implementations ignore the event.
class ExecutionObserver {
 public:
  virtual ~ExecutionObserver() = default;
  // A goal was submitted, or its status, times or justification changed.
  virtual void OnGoal(const Goal& goal) { (void)goal; }
  // A node was added to the goal's tree (the first call for its id) or changed.
  virtual void OnNode(const Goal& goal, const ExecutionNode& node) {
    (void)goal;
    (void)node;
  }
  // The prediction made just before `node` ran (for the root node: the goal's).
  virtual void OnPrediction(const Goal& goal, const ExecutionNode& node,
                            const SuccessEstimate& prediction, double clock_s) {
    (void)goal;
    (void)node;
    (void)prediction;
    (void)clock_s;
  }
  // An execution ended and was recorded in the performance model.
  virtual void OnExecution(const Goal& goal, const ExecutionNode& node,
                           const Observation& observation) {
    (void)goal;
    (void)node;
    (void)observation;
  }
};

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_OBSERVER_H_
