// A re-implementation, for comparison only, of the assessment the paper's system
// (DIARC) makes: raw success frequencies and raw duration moments per action and
// argument, sampled 50 times over the plan. bench/paper_estimator_study.cc measures
// it beside our estimators on simulated missions with known truth.
#ifndef SELFASSESS_BENCH_DIARC_ASSESSMENT_H_
#define SELFASSESS_BENCH_DIARC_ASSESSMENT_H_

#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "goalmgr/observer.h"
#include "model/signature.h"

namespace selfassess::bench {

// The model, as DIARC's performance measures keep it (core/.../action/db/
// performanceMeasures/PerformanceMeasuresNode.java in the public DIARC repository;
// facts taken from it, no code):
//  - no context: one tree per action name, one level per argument in order; every
//    execution updates the node of each level on its path (the root holds the action
//    over all arguments, raise/1 over raise(arms), raise(leftarm), ...);
//  - success: the count of executions and of successes, nothing else (no prior);
//  - duration: the mean and the variance of the raw seconds of the successful runs, and
//    apart those of the failed runs, by Welford's update with the population variance
//    (sum of squared differences / n); the first run of a kind sets its mean, variance 0.
// A lookup walks down the tree by the arguments while a child for the next argument
// exists and returns the deepest node reached: a never-tried raise(leftarm) answers
// with raise/1 pooled over its arguments once raise(arms) has run.
struct DiarcNode {
  int experience = 0;  // executions
  int successes = 0;
  double success_time_mean_s = 0.0;
  double success_sum_squared_differences = 0.0;
  double failure_time_mean_s = 0.0;
  double failure_sum_squared_differences = 0.0;
  std::map<std::string, std::unique_ptr<DiarcNode>> children;  // by argument value

  // Population variances (0 before the second run of a kind).
  double SuccessTimeVariance() const;
  double FailureTimeVariance() const;
};

// The performance measures of every action, fed by the goal manager as an observer of
// executions (DIARC updates them after every action it executes). Only primitives are
// recorded: a script's success in DIARC's simulation is that of its steps. Not
// thread-safe; the goal manager calls it with its lock held.
class DiarcPerformanceMeasures final : public ExecutionObserver {
 public:
  // Records `outcome` of `signature`: success, or failure (a failure, a time-out); a
  // canceled run is not an outcome and is skipped. A run without a duration counts
  // for success and leaves the time model unchanged.
  void Record(const Signature& signature, bool success, std::optional<double> duration_s);

  // The deepest node of `signature`'s path that exists, or nullptr when the action has
  // never run.
  const DiarcNode* Find(const Signature& signature) const;

  // ExecutionObserver: records every primitive's execution.
  void OnExecution(const Goal& goal, const ExecutionNode& node,
                   const Observation& observation) override;

 private:
  std::map<std::string, DiarcNode> actions_;  // by action name
};

// What one assessment answers.
struct DiarcAssessment {
  double success = 0.0;          // successful samples / samples
  double mean_duration_s = 0.0;  // over the successful samples (0 when none succeeded)
  int samples = 0;
};

// DIARC's query (PerformanceAssessment.estimatePerformanceMeasures: 50 samples by
// default; each sample a simulated execution of the plan, ActionContext in
// SIMULATE_PERFORMANCE): for each primitive step in order, success is drawn with the
// node's raw frequency successes / experience, or is certain when the action has no
// experience at all (DIARC leaves that case unhandled in its code and returns success,
// which is the behaviour measured here); its time is drawn from Normal(mean, variance) of the successful or the failed
// runs, redrawn until positive (1 s when that mean is 0: nothing timed). The sample
// succeeds when every step does and stops at the first failure, as a script fails with
// its first failed step. Simplification: DIARC samples a primitive with declared
// success effects by its learned effect probabilities; for the Nao's primitives, whose
// effects hold exactly when they succeed, that is the same frequency.
class DiarcAssessor {
 public:
  // `measures` must outlive the assessor. REQUIRES: samples >= 1.
  explicit DiarcAssessor(const DiarcPerformanceMeasures& measures, int samples = 50);

  // The assessment of the sequence `steps` (primitive signatures, in order). Draws
  // from `rng` only.
  DiarcAssessment Assess(const std::vector<Signature>& steps, std::mt19937_64& rng) const;

 private:
  const DiarcPerformanceMeasures& measures_;
  int samples_;
};

}  // namespace selfassess::bench

#endif  // SELFASSESS_BENCH_DIARC_ASSESSMENT_H_
