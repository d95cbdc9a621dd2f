#include "bench/diarc_assessment.h"

#include <cmath>
#include <cstdlib>
#include <optional>

#include "model/action_script.h"

namespace selfassess::bench {
namespace {

// Welford's update of one kind's mean and sum of squared differences after its
// `count`-th run (count >= 1); the first run sets the mean.
void AddTime(double time_s, int count, double& mean_s, double& sum_squared_differences) {
  if (count == 1) {
    mean_s = time_s;
    return;
  }
  const double delta = time_s - mean_s;
  mean_s += delta / count;
  sum_squared_differences += delta * (time_s - mean_s);
}

void Update(DiarcNode& node, bool success, std::optional<double> duration_s) {
  ++node.experience;
  if (success) ++node.successes;
  if (!duration_s) return;
  if (success) {
    AddTime(*duration_s, node.successes, node.success_time_mean_s,
            node.success_sum_squared_differences);
  } else {
    AddTime(*duration_s, node.experience - node.successes, node.failure_time_mean_s,
            node.failure_sum_squared_differences);
  }
}

// A time drawn as DIARC's sampleTime does: 1 s when the mean is 0 (nothing timed),
// else Normal(mean, variance) redrawn until positive.
double SampleTime(double mean_s, double variance, std::mt19937_64& rng) {
  if (mean_s == 0.0) return 1.0;
  std::normal_distribution<double> noise(0.0, 1.0);
  const double sd = std::sqrt(variance);
  double time_s = 0.0;
  while (time_s <= 0.0) time_s = mean_s + noise(rng) * sd;
  return time_s;
}

}  // namespace

double DiarcNode::SuccessTimeVariance() const {
  return successes > 0 ? success_sum_squared_differences / successes : 0.0;
}

double DiarcNode::FailureTimeVariance() const {
  const int failures = experience - successes;
  return failures > 0 ? failure_sum_squared_differences / failures : 0.0;
}

void DiarcPerformanceMeasures::Record(const Signature& signature, bool success,
                                      std::optional<double> duration_s) {
  DiarcNode* node = &actions_[signature.action()];
  Update(*node, success, duration_s);
  for (const Term& argument : signature.term().args()) {
    std::unique_ptr<DiarcNode>& child = node->children[argument.ToString()];
    if (!child) child = std::make_unique<DiarcNode>();
    node = child.get();
    Update(*node, success, duration_s);
  }
}

const DiarcNode* DiarcPerformanceMeasures::Find(const Signature& signature) const {
  auto action = actions_.find(signature.action());
  if (action == actions_.end()) return nullptr;
  const DiarcNode* node = &action->second;
  for (const Term& argument : signature.term().args()) {
    auto child = node->children.find(argument.ToString());
    if (child == node->children.end()) break;
    node = child->second.get();
  }
  return node;
}

void DiarcPerformanceMeasures::OnExecution(const Goal& goal, const ExecutionNode& node,
                                           const Observation& observation) {
  (void)goal;
  if (node.kind != ExecutionNode::Kind::kAction || node.script == nullptr ||
      !node.script->primitive) {
    return;
  }
  if (observation.outcome == Outcome::kCanceled) return;
  Record(observation.signature, observation.outcome == Outcome::kSuccess,
         observation.duration_s);
}

DiarcAssessor::DiarcAssessor(const DiarcPerformanceMeasures& measures, int samples)
    : measures_(measures), samples_(samples) {
  if (samples < 1) std::abort();
}

DiarcAssessment DiarcAssessor::Assess(const std::vector<Signature>& steps,
                                      std::mt19937_64& rng) const {
  std::vector<const DiarcNode*> nodes;
  nodes.reserve(steps.size());
  for (const Signature& step : steps) nodes.push_back(measures_.Find(step));
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  int successes = 0;
  double success_time_total_s = 0.0;
  for (int sample = 0; sample < samples_; ++sample) {
    bool succeeded = true;
    double time_s = 0.0;
    for (const DiarcNode* node : nodes) {
      bool step_succeeded = true;  // no experience: counted as succeeding
      if (node != nullptr && node->experience > 0) {
        step_succeeded =
            uniform(rng) < static_cast<double>(node->successes) / node->experience;
      }
      if (node == nullptr) {
        time_s += 1.0;
      } else if (step_succeeded) {
        time_s += SampleTime(node->success_time_mean_s, node->SuccessTimeVariance(), rng);
      } else {
        time_s += SampleTime(node->failure_time_mean_s, node->FailureTimeVariance(), rng);
      }
      if (!step_succeeded) {
        succeeded = false;
        break;
      }
    }
    if (succeeded) {
      ++successes;
      success_time_total_s += time_s;
    }
  }
  DiarcAssessment assessment;
  assessment.samples = samples_;
  assessment.success = static_cast<double>(successes) / samples_;
  assessment.mean_duration_s = successes > 0 ? success_time_total_s / successes : 0.0;
  return assessment;
}

}  // namespace selfassess::bench
