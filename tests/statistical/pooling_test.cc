// Partial pooling against no pooling and complete pooling on simulated hierarchical
// data: the empirical-Bayes prior must predict held-out trials better than both.
//
// Simulation, per replicate (R = 200 per setting, seeded std::mt19937_64):
//   p_c ~ Beta(μκ, (1-μ)κ) for 50 contexts, n_c ~ Uniform{2, ..., 30} training trials,
//   s_c ~ Binomial(n_c, p_c), and 20 held-out trials k_c ~ Binomial(20, p_c).
// Predictive probability of success per context (each a posterior mean):
//   no pooling        (1 + s_c) / (2 + n_c)                    Beta(1, 1) per context
//   complete pooling  μ̂ = (1 + Σ s) / (2 + Σ n)               one Beta(1, 1) for all
//   partial pooling   (μ̂ κ̂ + s_c) / (κ̂ + n_c)                 κ̂ = FitConcentration(μ̂)
// (a fit that does not converge falls back to the parent, i.e. complete pooling).
// Held-out log loss of a replicate: the mean over its 50 x 20 held-out trials of
// -[y log q + (1 - y) log(1 - q)].
//
// Tolerance: the replicates are independent, so the paired differences
// d_r = loss_other,r - loss_partial,r are iid; their mean has standard error
// sd(d) / sqrt(R) and is close to Normal at R = 200 (CLT). Requiring mean(d) > 3 SE
// means a method no better than its rival passes with probability ~0.0013.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <random>
#include <vector>

#include "estimators/empirical_bayes.h"

namespace selfassess {
namespace {

constexpr int kReplicates = 200;
constexpr int kContexts = 50;
constexpr int kMinTrials = 2;
constexpr int kMaxTrials = 30;
constexpr int kHeldOutTrials = 20;

double SampleBeta(std::mt19937_64& rng, double alpha, double beta) {
  double x = std::gamma_distribution<double>(alpha, 1.0)(rng);
  double y = std::gamma_distribution<double>(beta, 1.0)(rng);
  return x / (x + y);
}

// Mean log loss per held-out trial of predicting `probability` for k of n successes.
double LogLoss(int successes, int trials, double probability) {
  return -(successes * std::log(probability) +
           (trials - successes) * std::log1p(-probability)) /
         trials;
}

struct PairedSummary {
  double mean = 0.0;
  double standard_error = 0.0;
};

PairedSummary Summarize(const std::vector<double>& differences) {
  const double n = static_cast<double>(differences.size());
  double sum = 0.0;
  for (double d : differences) sum += d;
  const double mean = sum / n;
  double squares = 0.0;
  for (double d : differences) squares += (d - mean) * (d - mean);
  return {mean, std::sqrt(squares / (n - 1.0) / n)};
}

struct Setting {
  double mean;
  double concentration;
  unsigned seed;
};

// Names the setting in test output (else gtest prints its bytes, padding included).
void PrintTo(const Setting& setting, std::ostream* out) {
  *out << "mean " << setting.mean << ", concentration " << setting.concentration
       << ", seed " << setting.seed;
}

class PoolingTest : public testing::TestWithParam<Setting> {};

TEST_P(PoolingTest, PartialPoolingBeatsNoPoolingAndCompletePoolingOnHeldOutLogLoss) {
  const Setting setting = GetParam();
  std::mt19937_64 rng(setting.seed);
  std::uniform_int_distribution<int> trials_distribution(kMinTrials, kMaxTrials);
  std::vector<double> versus_none;
  std::vector<double> versus_complete;
  double loss_none_total = 0.0, loss_complete_total = 0.0, loss_partial_total = 0.0;
  int fallbacks = 0;
  for (int replicate = 0; replicate < kReplicates; ++replicate) {
    std::vector<BinomialCounts> cells(kContexts);
    std::vector<int> held_out(kContexts);
    double total_successes = 0.0, total_trials = 0.0;
    for (int c = 0; c < kContexts; ++c) {
      const double p = SampleBeta(rng, setting.mean * setting.concentration,
                                  (1.0 - setting.mean) * setting.concentration);
      const int trials = trials_distribution(rng);
      const int successes = std::binomial_distribution<int>(trials, p)(rng);
      held_out[c] = std::binomial_distribution<int>(kHeldOutTrials, p)(rng);
      cells[c] = {static_cast<double>(successes),
                  static_cast<double>(trials - successes)};
      total_successes += successes;
      total_trials += trials;
    }
    const double pooled_mean = (1.0 + total_successes) / (2.0 + total_trials);
    auto fit = FitConcentration(cells, pooled_mean);
    ASSERT_TRUE(fit) << fit.error().message;
    ASSERT_TRUE(std::isfinite(fit->concentration));
    if (!fit->converged) ++fallbacks;

    double loss_none = 0.0, loss_complete = 0.0, loss_partial = 0.0;
    for (int c = 0; c < kContexts; ++c) {
      const double s = cells[c].successes;
      const double n = cells[c].successes + cells[c].failures;
      const double none = (1.0 + s) / (2.0 + n);
      const double partial = fit->converged ? (pooled_mean * fit->concentration + s) /
                                                  (fit->concentration + n)
                                            : pooled_mean;
      loss_none += LogLoss(held_out[c], kHeldOutTrials, none) / kContexts;
      loss_complete += LogLoss(held_out[c], kHeldOutTrials, pooled_mean) / kContexts;
      loss_partial += LogLoss(held_out[c], kHeldOutTrials, partial) / kContexts;
    }
    versus_none.push_back(loss_none - loss_partial);
    versus_complete.push_back(loss_complete - loss_partial);
    loss_none_total += loss_none;
    loss_complete_total += loss_complete;
    loss_partial_total += loss_partial;
  }
  const PairedSummary none = Summarize(versus_none);
  const PairedSummary complete = Summarize(versus_complete);
  std::printf(
      "μ = %.2f, κ = %.1f: mean held-out log loss none %.4f, complete %.4f, partial "
      "%.4f; "
      "none - partial = %.5f (SE %.5f), complete - partial = %.5f (SE %.5f); %d "
      "fallbacks\n",
      setting.mean, setting.concentration, loss_none_total / kReplicates,
      loss_complete_total / kReplicates, loss_partial_total / kReplicates, none.mean,
      none.standard_error, complete.mean, complete.standard_error, fallbacks);
  EXPECT_GT(none.mean, 3.0 * none.standard_error);
  EXPECT_GT(complete.mean, 3.0 * complete.standard_error);
  // Falling back to the parent must stay the exception (a fit per 50 contexts should
  // almost always converge); more than 5% would mean the "partial" column mostly measures
  // complete pooling.
  EXPECT_LE(fallbacks, kReplicates / 20);
}

INSTANTIATE_TEST_SUITE_P(Hierarchical, PoolingTest,
                         testing::Values(Setting{0.7, 8.0, 20240611u},
                                         Setting{0.3, 3.0, 31337u}),
                         [](const testing::TestParamInfo<Setting>& info) {
                           return info.index == 0 ? std::string("Mean07Concentration8")
                                                  : std::string("Mean03Concentration3");
                         });

}  // namespace
}  // namespace selfassess
