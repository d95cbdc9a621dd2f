// The Monte Carlo engine of plans: samples whole executions of a plan (plans/plan.h)
// with every parameter uncertainty drawn from its posterior, on all cores, and reports
// success, duration and deadline figures, each with its Monte Carlo standard error.
#ifndef SELFASSESS_PLANS_PLAN_MONTE_CARLO_H_
#define SELFASSESS_PLANS_PLAN_MONTE_CARLO_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "plans/plan.h"
#include "model/error.h"

namespace selfassess {

struct MonteCarloOptions {
  // Number of simulated executions (>= 1, at most 2^32). The standard errors shrink as
  // 1/sqrt(samples); 100000 gives about +-0.0016 on a probability near 0.5.
  std::size_t samples = 100000;
  // The run is a pure function of (plan, options): the same seed reproduces it exactly.
  uint64_t seed = 1;
  // Worker threads: 0 uses std::thread::hardware_concurrency(); 1 runs on the calling
  // thread only. Never more threads than blocks. Does not change the result.
  int threads = 0;
  // Samples per block (>= 1). Block b always draws from StreamFor(seed, b) and blocks
  // are combined in block order, so the result is bit-identical for any thread count.
  // Smaller blocks balance threads better; larger ones amortise the per-block set-up.
  std::size_t block_size = 4096;
  // Quantile levels of the total duration, each in (0, 1), reported both over all runs
  // and over the runs that succeeded. Quantiles keep every sample's duration and
  // outcome (9 bytes a sample); an empty list saves that memory.
  std::vector<double> quantiles = {0.1, 0.5, 0.9};
  // When set (finite, >= 0 seconds): P(done within) and P(succeeded and done within).
  std::optional<double> deadline_s = std::nullopt;
  // Default 100000 (>= 1). The most leaf runs one sample may take in the worst case
  // (every retry using all its attempts, every repeat all its times, the longer branch
  // of every uncertain if); a plan beyond it is kLimitExceeded before anything is
  // simulated. The work of a run is up to samples x this many leaf runs (about 1e8
  // a second per core): the default keeps a library's `repeat times: 10000` of ten
  // steps possible and a `repeat` of two billion from hanging the assessment.
  uint64_t max_leaf_runs = 100000;

  // Errors (kInvalidArgument) for samples 0 or above 2^32, max_leaf_runs 0, negative
  // threads,
  // block_size 0, a quantile outside (0, 1) or NaN, a negative or non-finite deadline.
  [[nodiscard]] Result<void> Validate() const;
};

// An estimate and its Monte Carlo standard error (the sd of the estimator over reruns
// with other seeds; it says nothing about the model's own uncertainty, which is inside
// the value).
struct MonteCarloFigure {
  double value = 0.0;
  double standard_error = 0.0;
};

struct MonteCarloResult {
  std::size_t samples = 0;
  MonteCarloFigure success;  // P(plan succeeds)
  // Var[P(plan succeeds | the parameters)] over their posterior: the spread of the
  // success probability itself (what a SuccessEstimate's sd and interval need), not the
  // Monte Carlo error of its mean (that is success.standard_error).
  MonteCarloFigure success_variance;
  // All runs: E[total time, whether the plan ends in success or in failure] (see the
  // caveat at SimulatePlan). A run that fails early is short, so these figures reward
  // plans that fail fast; "how long will it take" is the time given success below.
  MonteCarloFigure duration_mean_s;
  // All runs: q -> seconds, in the order of MonteCarloOptions::quantiles
  // (order-statistic SE).
  std::vector<std::pair<double, MonteCarloFigure>> duration_quantiles_s;
  // Runs that succeeded: E[time | success] (value 0, se 0 when no sample succeeded).
  MonteCarloFigure success_duration_mean_s;
  // Runs that succeeded: q -> seconds given success, in the order of
  // MonteCarloOptions::quantiles, with the order-statistic SE over the successful
  // samples. Empty when no sample succeeded or no quantile was asked for.
  std::vector<std::pair<double, MonteCarloFigure>> success_duration_quantiles_s;
  // With MonteCarloOptions::deadline_s = T: P(done within T) over all runs,
  // P(succeeded and done within T).
  std::optional<MonteCarloFigure> within_deadline;
  std::optional<MonteCarloFigure> success_within_deadline;
  // Per plan node: the fraction of samples whose failure happened at that leaf (the
  // failing leaf that ended the plan), for "which step is most likely to fail". Indexed
  // by PlanNodeId; 0 for non-leaves. Sums to 1 - success.value (up to rounding).
  std::vector<double> failure_share;
};

// Simulates `options.samples` executions of `plan` (plan.h gives the semantics) and
// summarises them. Per sample:
//   - each variable's p (q for a condition) is drawn once, p ~ Beta(alpha, beta), and
//     shared by all its occurrences; each action variable's log-duration parameters are
//     drawn once for successes and once for failures from their Normal-Inverse-Gamma,
//     sigma^2 = scale / G with G ~ Gamma(shape), mu ~ N(mean, sigma^2 / kappa). The
//     duration draws are lazy (at the first run that needs them), which changes nothing
//     in distribution: parameters the sample never uses cannot affect it;
//   - each leaf occurrence succeeds with probability p and takes exp(N(mu, sigma^2))
//     seconds, with the success or the failure parameters by its outcome; a failure
//     ends the innermost retry attempt, or else the plan (its time still counts);
//   - a leaf with elapsed_s = e > 0 is in progress: on its first run in the sample both
//     its success and failure duration parameters are drawn, it succeeds with
//     P(success | still running after e) = p Q_s / (p Q_s + (1 - p) Q_f), Q_o =
//     Q((log e - mu_o) / sigma_o) the survival at e of the outcome's duration (an
//     attempt that has run far beyond its usual failure time is probably succeeding),
//     and its total duration (with the parameters of its outcome) is drawn conditional
//     on exceeding e, by the inverse normal CDF on the upper tail beyond
//     z0 = (log e - mu) / sigma; only the remaining time counts. A later run of the
//     same leaf (a retry) is a fresh attempt;
//   - an uncertain if takes `then` with probability q at each evaluation; decided ifs
//     and chooses are resolved when the plan is compiled;
//   - P(success | the sample's parameters) is computed exactly (given the parameters
//     all runs are independent: a sequence multiplies, retry k gives 1 - (1 - x)^k,
//     repeat k gives x^k, an uncertain if q t + (1 - q) e; an in-progress leaf counts
//     with its conditioned probability, also for the fresh attempts of a retry around
//     it, a small bias of success_variance alone), and success_variance is the sample
//     variance of these values (so every variable the plan uses is drawn, reached or
//     not).
// The plan is compiled once into a flat instruction array (jumps instead of recursion)
// so that a sample allocates nothing.
//
// A caveat on duration_mean_s: with sigma^2 ~ InvGamma(a, b) drawn per sample, a
// duration exp(mu + sigma Z) has an infinite mean (E[exp(sigma^2 / 2)] diverges; the
// predictive of log duration is a Student-t), so the sample mean of durations is finite
// but does not converge, and its SE understates the error when some shape a is small
// (a few observations). Quantiles and probabilities are unaffected. With data (a in
// the tens) the divergence sits far beyond any reachable sample size.
//
// Standard errors. Samples are independent and identically distributed (each one draws
// its own parameters), so no batch-means correction is needed:
//   - probabilities: the binomial formula sqrt(p (1 - p) / n);
//   - success_variance: sqrt((m4 - m2^2) / n), m2 and m4 the central moments of the
//     values P(success | parameters) (the large-sample SE of a sample variance);
//   - means: s / sqrt(n), s the sample sd (for E[time | success], n = successes);
//   - quantiles given success: as below over the successful samples only (n =
//     successes);
//   - the q-quantile (linear interpolation at rank h = (n - 1) q, as numpy's default):
//     the order-statistic interval (x_(j+k) - x_(j-k)) / 2 with j = round(h) and
//     k = ceil(sqrt(n q (1 - q))), the sd of the rank of the q-quantile; clamped to the
//     sample. Asymptotically sqrt(q (1 - q) / n) / f(x_q).
// Threads: workers pull block indices from an atomic counter; block b always draws from
// StreamFor(seed, b) (plans/random.h), its sums are formed in the block, and the
// blocks are combined in block order (Chan et al.'s and Pebay's pairwise updates; the
// counts are integers), so the result is the same bit for bit whatever the thread count.
//
// Errors: kInvalidArgument from Plan::Validate, from options.Validate, for a leaf whose
// variable is a condition or an undecided if whose variable is an action, for invalid
// duration parameters of a variable a leaf uses, for a negative or non-finite
// elapsed_s; kLimitExceeded when the compiled plan would exceed 2^20 instructions (a
// plan DAG whose shared nodes expand too far) or nest deeper than 10000, when one
// sample could take more than options.max_leaf_runs leaf runs, or when the duration
// buffer cannot be allocated. Thread-safe: `plan` is only read.
[[nodiscard]] Result<MonteCarloResult> SimulatePlan(
    const Plan& plan, const MonteCarloOptions& options = {});

}  // namespace selfassess

#endif  // SELFASSESS_PLANS_PLAN_MONTE_CARLO_H_
