// An ExecutionObserver that keeps every event, for assertions in tests.
#ifndef SELFASSESS_TESTS_SUPPORT_RECORDING_OBSERVER_H_
#define SELFASSESS_TESTS_SUPPORT_RECORDING_OBSERVER_H_

#include <string>
#include <vector>

#include "goalmgr/observer.h"

namespace selfassess::testing_support {

class RecordingObserver : public ExecutionObserver {
 public:
  void OnGoal(const Goal& goal) override { goals.push_back(goal); }
  void OnNode(const Goal&, const ExecutionNode& node) override { nodes.push_back(node); }
  void OnPrediction(const Goal&, const ExecutionNode& node, const SuccessEstimate& prediction,
                    double clock_s) override {
    predictions.push_back({node.action.ToString(), prediction, clock_s});
  }
  void OnExecution(const Goal&, const ExecutionNode&, const Observation& observation) override {
    executions.push_back(observation);
  }

  struct Prediction {
    std::string action;
    SuccessEstimate estimate;
    double clock_s;
  };
  std::vector<Goal> goals;
  std::vector<ExecutionNode> nodes;
  std::vector<Prediction> predictions;
  std::vector<Observation> executions;
};

}  // namespace selfassess::testing_support

#endif  // SELFASSESS_TESTS_SUPPORT_RECORDING_OBSERVER_H_
