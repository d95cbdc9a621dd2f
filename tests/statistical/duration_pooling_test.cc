// Statistical test of the duration estimator's context level with censoring: a context
// cell is pooled towards the signature level, and that centre must keep the slow,
// right-censored runs, or the pooled answer inherits the bias that dropping them
// causes. Fixed seed; the tolerance is derived where it is used.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "estimators/duration_estimator.h"
#include "model/duration_model.h"
#include "model/performance_model.h"
#include "tests/support/test_library.h"

namespace selfassess {
namespace {

// Contexts with no effect on duration, 30% right-censored. Truth: every run of
// lower(arms) (no duration_prior: the weak default) is log-normal with median 10 s and
// sigma 0.3 whatever the floor; 5 floor values x 30 runs per replicate; every run
// times out at the true 70% quantile 10 exp(0.3 z_0.7) = 11.70 s, so 30% are censored.
// The query is lower(arms) in floor=f0.
//   The old behaviour centred the cell's prior on the signature's posterior from its
//   uncensored runs only, and with no real effect the fitted between-cell spread tau
//   went to its lower bound and kappa to 1e4: the cell's median was pinned at that
//   centre, the median of a sample truncated at the 70% quantile, whose log mean is
//   mu - sigma phi(z_0.7) / 0.7 = mu - 0.149: 0.86 of the truth, 14% short. The test
//   computes that centre (`uncensored_centre`) and checks it misses by more than 10%.
// Tolerance: the context answer lies between the cell's own censored fit (30 runs:
//   sd of its log median about 1.2 sigma / sqrt(30) = 0.066, the 1.2 for information
//   lost to censoring) and the signature level's (150 runs: 0.029), nearer the latter
//   because without an effect tau is mostly fitted near 0; E|error| = 0.8 sd gives
//   0.023 to 0.053, so the average over 200 replicates (sd of that mean below 0.003)
//   lies below 0.05 unless the centre is biased. The bias alone of the old centre
//   (0.14) fails it.
TEST(DurationPoolingStatistics, ContextMedianKeepsTheCensoredRunsOfItsCentre) {
  const ActionLibrary library = testing_support::LoadTestLibrary();
  const Signature signature = *Signature::Parse("lower(arms)");
  const double true_median_s = 10.0, sigma = 0.3;
  const double z70 = 0.52440051270804067;  // Phi^-1(0.7)
  const double timeout_s = true_median_s * std::exp(sigma * z70);
  const int replicates = 200, floors = 5, runs_per_floor = 30;
  std::mt19937_64 rng(5005);
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  double context_error = 0.0, context_ratio = 0.0, signature_error = 0.0;
  double centre_error = 0.0, censored = 0.0;
  int context_answers = 0;
  for (int r = 0; r < replicates; ++r) {
    PerformanceModel model;
    LogDurationStats uncensored;
    for (int f = 0; f < floors; ++f) {
      const Context context = *Context::Parse({"floor=f" + std::to_string(f)});
      for (int i = 0; i < runs_per_floor; ++i) {
        const double x = std::log(true_median_s) + sigma * standard_normal(rng);
        Observation observation{signature, context, Outcome::kSuccess, std::exp(x)};
        if (x >= std::log(timeout_s)) {
          observation.outcome = Outcome::kTimeout;
          observation.duration_s = timeout_s;
          censored += 1.0;
        } else {
          uncensored.Add(x);
        }
        ASSERT_TRUE(model.Record(observation));
      }
    }
    DurationEstimator estimator(library, model);
    auto in_context = estimator.Estimate(signature.term(), *Context::Parse({"floor=f0"}));
    auto overall = estimator.Estimate(signature.term());
    ASSERT_TRUE(in_context && overall);
    EXPECT_FALSE(std::isnan(in_context->median_s));
    if (in_context->source == EstimateSource::kContext) ++context_answers;
    context_error += std::abs(in_context->median_s / true_median_s - 1.0);
    context_ratio += in_context->median_s / true_median_s;
    signature_error += std::abs(overall->median_s / true_median_s - 1.0);
    const double uncensored_centre =
        LogNormalDurationModel::WeakDefault().Updated(uncensored).PredictiveMedianS();
    centre_error += std::abs(uncensored_centre / true_median_s - 1.0);
  }
  context_error /= replicates;
  context_ratio /= replicates;
  signature_error /= replicates;
  centre_error /= replicates;
  std::printf(
      "[ pooling  ] %.1f%% censored; mean |median/true - 1|: context %.4f (mean ratio "
      "%.4f, %d of %d answered by the cell), signature %.4f, uncensored centre %.4f\n",
      100.0 * censored / (replicates * floors * runs_per_floor), context_error,
      context_ratio, context_answers, replicates, signature_error, centre_error);
  EXPECT_EQ(context_answers, replicates);
  EXPECT_LT(context_error, 0.05);
  EXPECT_LT(signature_error, 0.05);
  EXPECT_GT(centre_error, 0.10) << "the old centre must fail this test";
  // No systematic shortfall: the mean ratio's sd is below 0.004; the weak prior's pull
  // is about +0.01 (tests/statistical/duration_test.cc), so the band is 0.03.
  EXPECT_NEAR(context_ratio, 1.0, 0.03);
}

}  // namespace
}  // namespace selfassess
