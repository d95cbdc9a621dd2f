// The rules of in situ self-assessment: how sure the robot is of a goal while it runs,
// given the top-level steps that have succeeded so far (DESIGN.md section 5, README.md
// "In situ"). The same rules answer the what-if "as if the first k steps were done".
//
// With C_k the composed success of the first k top-level steps of the plan (C_0 = 1,
// C_n the whole plan's), frozen when the goal starts:
//  - a plan without a model of its own conditions exactly: the rest succeeds with
//    P(rest | k done) = C_n / C_k (RemainingComposedSuccess), which conditions the
//    unknowns the steps done share with the rest;
//  - an action with a model of its own (the dance: 0.9 over seven steps) spreads its
//    log-risk -log P over its steps in proportion to their composed log-risk:
//    P' = P^(log C_rest / log C_n) (ScaleByPlan). When the plan is riskless (C_n = 1)
//    the log-risk is spread evenly: P' = P^(steps left / steps) (RemainingShare).
// Both equal the a priori answer before the first step, never fall while steps
// succeed, and reach 1 when the last one has.
#ifndef SELFASSESS_PLANS_IN_SITU_H_
#define SELFASSESS_PLANS_IN_SITU_H_

#include <optional>
#include <vector>

namespace selfassess {

// What the executor has done so far in a running goal.
struct Progress {
  int completed = 0;       // top-level steps finished successfully
  double elapsed_s = 0.0;  // seconds the current top-level step has been running
};

// Frozen at the start of a goal so that in situ answers are coherent while the model
// learns: the a priori success and the composed success of each prefix of its
// top-level steps.
struct InSituBaseline {
  double a_priori_mean = 1.0;
  double a_priori_strength = 2.0;      // alpha + beta of the a priori estimate
  bool own_model = false;              // the goal's action has a model of its own
  std::vector<double> prefix_success;  // C_0 = 1, C_1, ..., C_n (never increasing)

  // n: the number of top-level steps. REQUIRES: !prefix_success.empty().
  int steps() const { return static_cast<int>(prefix_success.size()) - 1; }
};

// C_n / C_k, at most 1; 0 when the steps done could not succeed (C_k = 0).
double RemainingComposedSuccess(double composed_all, double composed_done);

// The fraction of `steps` top-level steps still to run after `done`: the share of an
// own model's log-risk they carry when the plan itself is riskless. 0 for no steps.
double RemainingShare(int steps, int done);

// The own model's P spread over its plan: P^(log composed_rest / log composed_all),
// or P^share_if_riskless when composed_all is 1 (or 0: no information in the plan);
// 0 when composed_rest is 0. The exponent is never negative.
double ScaleByPlan(double own_mean, double composed_rest, double composed_all,
                   double share_if_riskless);

// The success once `done` of `steps` top-level steps have succeeded, C_all and C_done
// the composed success of the whole plan and of the steps done, the rest's composed
// success multiplied by `running_factor` (the factor by which the time already spent
// in the current step changes it; 1 when none has been spent): the own model's rule
// when `own_mean` is given, else the plan's. What in situ answers and the what-if "as
// if the first k steps were done" both compute.
double SuccessAfterSteps(std::optional<double> own_mean, double composed_all,
                         double composed_done, int steps, int done,
                         double running_factor = 1.0);

// SuccessAfterSteps of a running goal from its frozen baseline.
double InSituSuccess(const InSituBaseline& baseline, int done, double running_factor);

}  // namespace selfassess

#endif  // SELFASSESS_PLANS_IN_SITU_H_
