#include "estimators/empirical_bayes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

namespace selfassess {
namespace {

// p ~ Beta(alpha, beta) as X / (X + Y), X ~ Gamma(alpha), Y ~ Gamma(beta).
double SampleBeta(std::mt19937_64& rng, double alpha, double beta) {
  double x = std::gamma_distribution<double>(alpha, 1.0)(rng);
  double y = std::gamma_distribution<double>(beta, 1.0)(rng);
  return x / (x + y);
}

// `cell_count` cells of `trials` trials each, p_c ~ Beta(μκ, (1-μ)κ).
std::vector<BinomialCounts> SimulateCells(std::mt19937_64& rng, int cell_count,
                                          int trials, double mean, double concentration) {
  std::vector<BinomialCounts> cells;
  for (int c = 0; c < cell_count; ++c) {
    double p = SampleBeta(rng, mean * concentration, (1.0 - mean) * concentration);
    int successes = std::binomial_distribution<int>(trials, p)(rng);
    cells.push_back(
        {static_cast<double>(successes), static_cast<double>(trials - successes)});
  }
  return cells;
}

// Every cell with the same p: no between-cell variation at all (κ = ∞).
std::vector<BinomialCounts> SimulateHomogeneousCells(std::mt19937_64& rng, int cell_count,
                                                     int trials, double p) {
  std::vector<BinomialCounts> cells;
  for (int c = 0; c < cell_count; ++c) {
    int successes = std::binomial_distribution<int>(trials, p)(rng);
    cells.push_back(
        {static_cast<double>(successes), static_cast<double>(trials - successes)});
  }
  return cells;
}

// --- BetaBinomialLogLikelihood ------------------------------------------------------

TEST(BetaBinomial, OneSuccessOnAUniformPriorHasProbabilityOneHalf) {
  // P(s = 1 | n = 1) = E[p] = 1/2 under Beta(1, 1); C(1, 1) = 1, so both forms agree.
  EXPECT_NEAR(BetaBinomialLogLikelihood(1, 0, 1, 1), std::log(0.5), 1e-15);
  EXPECT_NEAR(BetaBinomialLogLikelihood(1, 0, 1, 1, false), std::log(0.5), 1e-15);
}

TEST(BetaBinomial, MatchesAHandComputedPmf) {
  // P(s = 2 | n = 3, a = 2, b = 3) = C(3, 2) B(4, 4) / B(2, 3)
  //   = 3 * (3! 3! / 7!) / (1! 2! / 4!) = 3 * (1/140) / (1/12) = 9/35.
  EXPECT_NEAR(BetaBinomialLogLikelihood(2, 1, 2, 3), std::log(9.0 / 35.0), 1e-14);
  // Without C(3, 2) = 3: the probability of one sequence with 2 successes, 1 failure.
  EXPECT_NEAR(BetaBinomialLogLikelihood(2, 1, 2, 3, false), std::log(3.0 / 35.0), 1e-14);
}

TEST(BetaBinomial, PmfSumsToOneOverTheSuccessCount) {
  // Both branches of the lgamma differences: small (a, b) and a, b above the Stirling
  // threshold (12). Summing 18 terms of ~1e-16 relative error each: tolerance 1e-13.
  for (auto [alpha, beta] :
       {std::pair{0.7, 2.3}, std::pair{40.0, 25.5}, std::pair{3e6, 1e6}}) {
    const int trials = 17;
    double total = 0.0;
    for (int s = 0; s <= trials; ++s) {
      total += std::exp(BetaBinomialLogLikelihood(s, trials - s, alpha, beta));
    }
    EXPECT_NEAR(total, 1.0, 1e-13) << "a = " << alpha << ", b = " << beta;
  }
}

TEST(BetaBinomial, ZeroTrialsHaveProbabilityOne) {
  EXPECT_EQ(BetaBinomialLogLikelihood(0, 0, 0.3, 7.0), 0.0);
  EXPECT_EQ(BetaBinomialLogLikelihood(0, 0, 1e12, 1e12, false), 0.0);
}

TEST(BetaBinomial, HugeConcentrationTendsToTheBinomial) {
  // κ = 1e12, μ = 0.6: BetaBinomial(5, μκ, (1-μ)κ) = Binomial(5, 0.6) up to O(n²/κ) =
  // 2.5e-11 relative. P(s = 3) = C(5, 3) 0.6³ 0.4² = 0.3456. Naive lgamma differences of
  // ~2.7e13 would lose everything below ~1e-2 here.
  const double value = BetaBinomialLogLikelihood(3, 2, 0.6e12, 0.4e12);
  EXPECT_TRUE(std::isfinite(value));
  EXPECT_NEAR(value, std::log(0.3456), 1e-9);
}

TEST(BetaBinomial, MatchesALongDoubleReferenceAcrossTheAsymptoticThreshold) {
  // Reference: the same formula in long double lgammal (64-bit mantissa; ~1e-18 relative
  // on lgamma values below 1e5, so ~1e-13 absolute at most). Fractional counts, and
  // alpha on both sides of the switch to the Stirling series at 12.
  auto reference = [](long double s, long double f, long double a, long double b) {
    return std::lgammal(s + a) - std::lgammal(a) + std::lgammal(f + b) - std::lgammal(b) +
           std::lgammal(a + b) - std::lgammal(s + f + a + b);
  };
  for (double alpha : {0.05, 1.0, 11.999, 12.0, 12.001, 50.0, 1e4}) {
    const double s = 7.5, f = 3.25, beta = 13.5;
    EXPECT_NEAR(BetaBinomialLogLikelihood(s, f, alpha, beta, false),
                static_cast<double>(reference(s, f, alpha, beta)), 1e-11)
        << "alpha = " << alpha;
  }
}

// --- The objective and its gradient ------------------------------------------------

TEST(EmpiricalBayes, ConcentrationGradientMatchesCentralDifference) {
  std::mt19937_64 rng(11);
  std::vector<BinomialCounts> cells = SimulateCells(rng, 60, 12, 0.7, 8.0);
  cells.push_back({2.5, 0.75});  // a fractional cell
  EmpiricalBayesOptions options;
  // Central difference with h = 1e-5: truncation h² |f'''| / 6 < 1e-8 for |f'''| < 600,
  // rounding ~1e-16 |f| / h ~ 1e-8 for |f| ~ 1e3; tolerance 1e-6 (1 + |gradient|).
  const double h = 1e-5;
  for (double theta : {-3.0, 0.0, 2.0, 5.0, 9.0, 20.0}) {
    double gradient = 0.0;
    ConcentrationLogPosterior(cells, 0.7, theta, options, &gradient);
    const double numeric = (ConcentrationLogPosterior(cells, 0.7, theta + h, options) -
                            ConcentrationLogPosterior(cells, 0.7, theta - h, options)) /
                           (2.0 * h);
    EXPECT_NEAR(gradient, numeric, 1e-6 * (1.0 + std::abs(numeric))) << "θ = " << theta;
  }
}

TEST(EmpiricalBayes, JointGradientMatchesCentralDifference) {
  std::mt19937_64 rng(12);
  std::vector<BinomialCounts> cells = SimulateCells(rng, 60, 12, 0.3, 4.0);
  EmpiricalBayesOptions options;
  BetaBernoulli prior = *BetaBernoulli::FromAlphaBeta(3.0, 2.0);
  const double h = 1e-5;  // tolerance as in ConcentrationGradientMatchesCentralDifference
  for (auto [eta, theta] :
       {std::pair{-1.0, 1.0}, std::pair{0.5, 3.0}, std::pair{-3.0, 12.0}}) {
    double gradient[2] = {0.0, 0.0};
    MeanConcentrationLogPosterior(cells, prior, eta, theta, options, gradient);
    const double d_eta =
        (MeanConcentrationLogPosterior(cells, prior, eta + h, theta, options) -
         MeanConcentrationLogPosterior(cells, prior, eta - h, theta, options)) /
        (2.0 * h);
    const double d_theta =
        (MeanConcentrationLogPosterior(cells, prior, eta, theta + h, options) -
         MeanConcentrationLogPosterior(cells, prior, eta, theta - h, options)) /
        (2.0 * h);
    EXPECT_NEAR(gradient[0], d_eta, 1e-6 * (1.0 + std::abs(d_eta)))
        << eta << ", " << theta;
    EXPECT_NEAR(gradient[1], d_theta, 1e-6 * (1.0 + std::abs(d_theta)))
        << eta << ", " << theta;
  }
}

// --- FitConcentration ------------------------------------------------------------------

TEST(EmpiricalBayes, RecoversTheConcentrationOfSimulatedCells) {
  // 400 cells x 30 trials from Beta(0.6 * 8, 0.4 * 8). The posterior of log κ is close to
  // Normal(log κ̂, sd²) with the Laplace sd; the truth lies within 3 sd with probability
  // 0.997. The sd itself must be plausible: Fisher information of 400 such cells puts it
  // near 0.1 (checked loosely in [0.03, 0.3]).
  std::mt19937_64 rng(2024);
  const std::vector<BinomialCounts> cells = SimulateCells(rng, 400, 30, 0.6, 8.0);
  auto fit = FitConcentration(cells, 0.6);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_TRUE(fit->converged) << fit->message;
  EXPECT_EQ(fit->cells_used, 400);
  EXPECT_GT(fit->log_concentration_sd, 0.03);
  EXPECT_LT(fit->log_concentration_sd, 0.3);
  EXPECT_LT(std::abs(std::log(fit->concentration) - std::log(8.0)),
            3.0 * fit->log_concentration_sd)
      << "κ̂ = " << fit->concentration << ", sd = " << fit->log_concentration_sd;
}

TEST(EmpiricalBayes, HomogeneousCellsPoolStronglyHeterogeneousOnesWeakly) {
  std::mt19937_64 rng(7);
  // All p = 0.7: the data carry no between-cell variance, κ̂ is set by how far the
  // hyperprior lets it run (the likelihood is nearly flat beyond κ ~ n_cells x n).
  const std::vector<BinomialCounts> homogeneous =
      SimulateHomogeneousCells(rng, 200, 30, 0.7);
  // p ~ Beta(0.7, 0.3): κ = 1, cells mostly near 0 or 1.
  const std::vector<BinomialCounts> heterogeneous = SimulateCells(rng, 200, 30, 0.7, 1.0);
  auto pooled = FitConcentration(homogeneous, 0.7);
  auto separate = FitConcentration(heterogeneous, 0.7);
  ASSERT_TRUE(pooled && separate);
  EXPECT_TRUE(std::isfinite(pooled->concentration));
  EXPECT_GT(pooled->concentration, 100.0) << pooled->message;
  EXPECT_LT(separate->concentration, 2.0) << separate->message;
  EXPECT_TRUE(separate->converged) << separate->message;
}

TEST(EmpiricalBayes, PerfectAgreementStaysFiniteThroughTheHyperprior) {
  // 50 identical cells at exactly the mean: the marginal likelihood increases in κ all
  // the way to infinity; the Normal(log 10, 2) hyperprior on log κ makes the mode finite.
  const std::vector<BinomialCounts> cells(50, BinomialCounts{21, 9});
  auto fit = FitConcentration(cells, 0.7);
  ASSERT_TRUE(fit);
  EXPECT_TRUE(fit->converged) << fit->message;
  EXPECT_TRUE(std::isfinite(fit->concentration));
  EXPECT_GT(fit->concentration, 100.0);
  EXPECT_LT(fit->concentration, EmpiricalBayesOptions().max_concentration);
  // A tighter hyperprior holds κ closer to its median of 10.
  EmpiricalBayesOptions tight;
  tight.log_concentration_sd = 0.5;
  auto held = FitConcentration(cells, 0.7, tight);
  ASSERT_TRUE(held);
  EXPECT_LT(held->concentration, fit->concentration);
}

TEST(EmpiricalBayes, AnOptimumBeyondTheBoundIsClampedAndReported) {
  const std::vector<BinomialCounts> cells(50, BinomialCounts{21, 9});
  EmpiricalBayesOptions options;
  options.max_concentration = 20.0;
  auto fit = FitConcentration(cells, 0.7, options);
  ASSERT_TRUE(fit);
  EXPECT_FALSE(fit->converged);
  EXPECT_DOUBLE_EQ(fit->concentration, 20.0);
  EXPECT_NE(fit->message.find("max_concentration"), std::string::npos) << fit->message;
  EXPECT_TRUE(std::isfinite(fit->log_concentration_sd));
}

TEST(EmpiricalBayes, FewerThanTwoCellsWithDataIsNotAnError) {
  for (const std::vector<BinomialCounts>& cells :
       {std::vector<BinomialCounts>{}, std::vector<BinomialCounts>{{3, 1}},
        std::vector<BinomialCounts>{{3, 1}, {0, 0}, {0, 0}}}) {
    auto fit = FitConcentration(cells, 0.4);
    ASSERT_TRUE(fit) << fit.error().message;
    EXPECT_FALSE(fit->converged);
    EXPECT_LE(fit->cells_used, 1);
    EXPECT_NE(fit->message.find("nothing to pool"), std::string::npos) << fit->message;
    EXPECT_TRUE(std::isfinite(fit->concentration));
    EXPECT_NEAR(fit->concentration, 10.0, 1e-9);  // the hyperprior median
    EXPECT_DOUBLE_EQ(fit->log_concentration_sd, 2.0);
  }
  auto joint = FitMeanAndConcentration(std::vector<BinomialCounts>{{3, 1}}, std::nullopt);
  ASSERT_TRUE(joint);
  EXPECT_FALSE(joint->converged);
  EXPECT_NEAR(joint->mean, 4.0 / 6.0, 1e-12);  // Beta(1, 1) updated with 3 and 1
  EXPECT_TRUE(std::isfinite(joint->logit_mean_sd));
}

TEST(EmpiricalBayes, RejectsInvalidInput) {
  const std::vector<BinomialCounts> good = {{3, 1}, {2, 2}};
  auto expect_invalid = [](const auto& result, const std::string& names) {
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(result.error().message.find(names), std::string::npos)
        << result.error().message;
  };
  expect_invalid(FitConcentration(good, 0.0), "mean 0");
  expect_invalid(FitConcentration(good, 1.0), "mean 1");
  expect_invalid(FitConcentration(good, NAN), "mean nan");
  expect_invalid(FitConcentration(std::vector<BinomialCounts>{{3, 1}, {-1, 2}}, 0.5),
                 "cell 1: successes -1");
  expect_invalid(FitConcentration(std::vector<BinomialCounts>{{3, NAN}}, 0.5),
                 "cell 0: failures nan");
  expect_invalid(FitMeanAndConcentration(std::vector<BinomialCounts>{{INFINITY, 1}}, {}),
                 "successes inf");
  // Regression: {1e300, 0} and {0, 1e300} once "converged" to the hyperprior median,
  // because 1e300 + κ == 1e300 hides κ; such counts are now refused.
  expect_invalid(
      FitConcentration(std::vector<BinomialCounts>{{1e300, 0}, {0, 1e300}}, 0.5),
      "successes 1e+300");
  EmpiricalBayesOptions options;
  options.log_concentration_sd = 0.0;
  expect_invalid(FitConcentration(good, 0.5, options), "log_concentration_sd 0");
  options = {};
  options.min_concentration = 10.0;
  options.max_concentration = 5.0;
  expect_invalid(FitConcentration(good, 0.5, options), "max_concentration 5");
  options = {};
  options.max_iterations = 0;
  expect_invalid(FitMeanAndConcentration(good, {}, options), "max_iterations 0");
  EXPECT_TRUE(EmpiricalBayesOptions().Validate());
}

TEST(EmpiricalBayes, FractionalCountsFitLikeScaledIntegers) {
  // Decayed experience: counts x 0.5. Halving the counts halves the information, so the
  // fit stays finite and its Laplace sd grows (more than 1.2x: ~sqrt(2) for
  // data-dominated curvature).
  std::mt19937_64 rng(5);
  const std::vector<BinomialCounts> cells = SimulateCells(rng, 300, 20, 0.5, 6.0);
  std::vector<BinomialCounts> halved;
  for (const BinomialCounts& cell : cells) {
    halved.push_back({0.5 * cell.successes, 0.5 * cell.failures});
  }
  auto full = FitConcentration(cells, 0.5);
  auto half = FitConcentration(halved, 0.5);
  ASSERT_TRUE(full && half);
  EXPECT_TRUE(half->converged) << half->message;
  EXPECT_TRUE(std::isfinite(half->concentration));
  EXPECT_GT(half->log_concentration_sd, 1.2 * full->log_concentration_sd);
}

TEST(EmpiricalBayes, AnIterationLimitGivesAFiniteClampedResult) {
  std::mt19937_64 rng(3);
  const std::vector<BinomialCounts> cells = SimulateCells(rng, 100, 10, 0.5, 0.3);
  EmpiricalBayesOptions options;
  options.max_iterations = 1;
  auto fit = FitConcentration(cells, 0.5, options);
  ASSERT_TRUE(fit);
  EXPECT_TRUE(std::isfinite(fit->concentration));
  EXPECT_GE(fit->concentration, options.min_concentration);
  EXPECT_LE(fit->concentration, options.max_concentration);
  EXPECT_TRUE(std::isfinite(fit->log_concentration_sd));
  EXPECT_EQ(fit->converged, fit->message.empty()) << fit->message;
}

// --- FitMeanAndConcentration --------------------------------------------------------

TEST(EmpiricalBayes, JointFitRecoversMeanAndConcentration) {
  // 400 cells x 30 trials, μ = 0.3, κ = 5. Truth within 3 Laplace sds of each estimate
  // (probability 0.997 each). Cross-check on the scale: a cell's proportion has variance
  // μ(1-μ)(κ+n)/(n(κ+1)) = 0.0408, so the sd of μ̂ is about sqrt(0.0408/400) = 0.010.
  std::mt19937_64 rng(99);
  const std::vector<BinomialCounts> cells = SimulateCells(rng, 400, 30, 0.3, 5.0);
  auto fit = FitMeanAndConcentration(cells, std::nullopt);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_TRUE(fit->converged) << fit->message;
  const double mean_sd =
      fit->mean * (1.0 - fit->mean) * fit->logit_mean_sd;  // delta method
  EXPECT_GT(mean_sd, 0.005);
  EXPECT_LT(mean_sd, 0.02);
  EXPECT_LT(std::abs(fit->mean - 0.3), 3.0 * mean_sd) << "μ̂ = " << fit->mean;
  EXPECT_LT(std::abs(std::log(fit->concentration) - std::log(5.0)),
            3.0 * fit->log_concentration_sd)
      << "κ̂ = " << fit->concentration;
}

// Issue 12: Ceres' line search stopped on its function tolerance at a gradient of up
// to 1e-6 although the stated tolerance is 1e-8 (κ off by 5e-8 relative here). Fifty
// fixed cells (n = 5 + (7c + 5) mod 23 trials, s = (13c² + 25) mod (n + 1)
// successes). The references maximize the same log posterior in 40-digit arithmetic
// (mpmath: loggamma, the gradient by mpmath.diff, its root by mpmath.findroot from
// (logit μ, log κ) = (0, log 10)), independently of this code:
//   joint, Beta(1, 1) on μ: α = 0.89849080140657337963, β = 0.84438812446395897156
//   μ fixed at 0.4:         α = 0.67296804366507660816 (κ = 1.6824201091626915204).
std::vector<BinomialCounts> FiftyFixedCells() {
  std::vector<BinomialCounts> cells;
  for (int c = 0; c < 50; ++c) {
    const int trials = 5 + (7 * c + 5) % 23;
    const int successes = (13 * c * c + 25) % (trials + 1);
    cells.push_back(
        {static_cast<double>(successes), static_cast<double>(trials - successes)});
  }
  return cells;
}

TEST(EmpiricalBayes, JointFitConvergesToTheStatedGradientTolerance) {
  const std::vector<BinomialCounts> cells = FiftyFixedCells();
  auto fit = FitMeanAndConcentration(cells, std::nullopt);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_TRUE(fit->converged) << fit->message;
  const double alpha = fit->mean * fit->concentration;
  const double beta = (1.0 - fit->mean) * fit->concentration;
  EXPECT_NEAR(alpha, 0.89849080140657337963, 1e-8 * 0.8985);
  EXPECT_NEAR(beta, 0.84438812446395897156, 1e-8 * 0.8444);
  double gradient[2] = {0.0, 0.0};
  MeanConcentrationLogPosterior(
      cells, BetaBernoulli(), std::log(fit->mean) - std::log1p(-fit->mean),
      std::log(fit->concentration), EmpiricalBayesOptions{}, gradient);
  EXPECT_LE(std::max(std::abs(gradient[0]), std::abs(gradient[1])), 1e-8);
}

TEST(EmpiricalBayes, ConcentrationFitConvergesToTheStatedGradientTolerance) {
  const std::vector<BinomialCounts> cells = FiftyFixedCells();
  auto fit = FitConcentration(cells, 0.4);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_TRUE(fit->converged) << fit->message;
  EXPECT_NEAR(0.4 * fit->concentration, 0.67296804366507660816, 1e-8 * 0.673);
  double gradient = 0.0;
  ConcentrationLogPosterior(cells, 0.4, std::log(fit->concentration),
                            EmpiricalBayesOptions{}, &gradient);
  EXPECT_LE(std::abs(gradient), 1e-8);
}

TEST(EmpiricalBayes, JointFitWithOnlySuccessesStaysInsideTheUnitInterval) {
  const std::vector<BinomialCounts> cells = {{5, 0}, {12, 0}, {3, 0}, {8, 0}};
  auto fit = FitMeanAndConcentration(cells, std::nullopt);
  ASSERT_TRUE(fit);
  EXPECT_TRUE(std::isfinite(fit->mean));
  EXPECT_GT(fit->mean, 0.5);
  EXPECT_LT(fit->mean, 1.0);
  EXPECT_TRUE(std::isfinite(fit->concentration));
  EXPECT_TRUE(std::isfinite(fit->logit_mean_sd));
}

TEST(EmpiricalBayes, JointFitMeanPriorPullsTheMeanOfFewCells) {
  const std::vector<BinomialCounts> cells = {{1, 2}, {2, 1}, {1, 1}};
  auto flat = FitMeanAndConcentration(cells, std::nullopt);
  auto confident =
      FitMeanAndConcentration(cells, BetaBernoulli::FromAlphaBeta(90, 10).value());
  ASSERT_TRUE(flat && confident);
  // The cells (1, 2), (2, 1), (1, 1) are the same set with successes and failures
  // swapped, and the flat prior is symmetric too: the fitted mean is 1/2 exactly, up
  // to the optimizer's tolerance (the confident prior's pull is what is tested).
  EXPECT_NEAR(flat->mean, 0.5, 1e-9);
  EXPECT_GT(confident->mean, 0.8);
}

}  // namespace
}  // namespace selfassess
