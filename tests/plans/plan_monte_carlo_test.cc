#include "plans/plan_monte_carlo.h"

#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <numeric>

namespace selfassess {
namespace {

// Tolerances: kSe reported Monte Carlo standard errors (each test states what the SE
// is of). With fixed seeds the checks are deterministic; a correct engine would fail a
// two-sided 4-SE check with probability 6e-5.
constexpr double kSe = 4.0;

double Phi(double z) {
  return boost::math::cdf(boost::math::normal_distribution<double>(), z);
}
double PhiInverse(double p) {
  return boost::math::quantile(boost::math::normal_distribution<double>(), p);
}

// A Normal-Inverse-Gamma so concentrated that (mu, sigma) are fixed for all purposes:
// sd(mu) = sigma / sqrt(kappa) = 1e-6 sigma, relative sd of sigma^2 = 1 / sqrt(shape).
NormalInverseGamma Fixed(double mu, double sigma) {
  constexpr double kHuge = 1e12;
  return {
      .mean = mu, .kappa = kHuge, .shape = kHuge, .scale = sigma * sigma * (kHuge - 1)};
}

// Builds plans by hand.
class PlanMaker {
 public:
  int Action(double alpha, double beta, NormalInverseGamma success = Fixed(0.0, 0.5),
             NormalInverseGamma failure = Fixed(0.0, 0.5)) {
    PlanVariable variable;
    variable.name = "action" + std::to_string(plan_.variables.size());
    variable.beta = BetaBernoulli::FromAlphaBeta(alpha, beta).value();
    variable.success_duration = success;
    variable.failure_duration = failure;
    return plan_.AddVariable(variable);
  }
  int Condition(double alpha, double beta) {
    PlanVariable variable;
    variable.kind = PlanVariable::Kind::kCondition;
    variable.name = "condition" + std::to_string(plan_.variables.size());
    variable.beta = BetaBernoulli::FromAlphaBeta(alpha, beta).value();
    return plan_.AddVariable(variable);
  }
  PlanNodeId Leaf(int variable, double elapsed_s = 0.0) {
    PlanNode node;
    node.kind = PlanNode::Kind::kLeaf;
    node.variable = variable;
    node.elapsed_s = elapsed_s;
    return Root(plan_.Add(node));
  }
  PlanNodeId Node(PlanNode::Kind kind, std::vector<PlanNodeId> children, int count = 0) {
    PlanNode node;
    node.kind = kind;
    node.children = std::move(children);
    node.count = count;
    return Root(plan_.Add(node));
  }
  PlanNodeId Sequence(std::vector<PlanNodeId> children) {
    return Node(PlanNode::Kind::kSequence, std::move(children));
  }
  PlanNodeId Retry(PlanNodeId body, int attempts) {
    return Node(PlanNode::Kind::kRetry, {body}, attempts);
  }
  PlanNodeId Repeat(PlanNodeId body, int times) {
    return Node(PlanNode::Kind::kRepeat, {body}, times);
  }
  PlanNodeId If(int condition, PlanNodeId then, PlanNodeId otherwise) {
    PlanNodeId id = Node(PlanNode::Kind::kIf, {then, otherwise});
    plan_.nodes[id].condition = condition;
    return id;
  }
  // The last node added is the root unless set otherwise.
  PlanNodeId Root(PlanNodeId id) {
    plan_.root = id;
    return id;
  }
  Plan& plan() { return plan_; }

 private:
  Plan plan_;
};

MonteCarloResult Simulate(const Plan& plan, MonteCarloOptions options = {}) {
  auto result = SimulatePlan(plan, options);
  EXPECT_TRUE(result.has_value()) << result.error().message;
  return result.value_or(MonteCarloResult{});
}

TEST(PlanMonteCarlo, SingleLeafSucceedsWithTheBetaMean) {
  PlanMaker maker;
  maker.Leaf(maker.Action(2, 3));
  const MonteCarloResult result = Simulate(maker.plan(), {.samples = 200000, .seed = 3});
  EXPECT_EQ(result.samples, 200000u);
  // The SE is the binomial sqrt(p (1 - p) / n).
  EXPECT_NEAR(result.success.standard_error, std::sqrt(0.24 / 200000), 1e-5);
  EXPECT_NEAR(result.success.value, 0.4, kSe * result.success.standard_error);
  // Var[p] = a b / ((a + b)^2 (a + b + 1)) = 0.04, within 4 of its delta-method SEs.
  EXPECT_NEAR(result.success_variance.value, 0.04,
              kSe * result.success_variance.standard_error);
  EXPECT_GT(result.success_variance.standard_error, 0.0);
}

TEST(PlanMonteCarlo, SuccessVarianceOfASharedVariableAndOfAKnownP) {
  // raise twice, p ~ Beta(1, 1): P(success | p) = p^2, Var = E[p^4] - E[p^2]^2 = 4/45.
  PlanMaker shared;
  const int raise = shared.Action(1, 1);
  shared.Sequence({shared.Leaf(raise), shared.Leaf(raise)});
  const MonteCarloResult result =
      Simulate(shared.plan(), {.samples = 200000, .seed = 20});
  EXPECT_NEAR(result.success_variance.value, 4.0 / 45.0,
              kSe * result.success_variance.standard_error);
  // p ~ Beta(7e5, 3e5): Var[p] = 2.1e-7, no spread to speak of.
  PlanMaker known;
  known.Leaf(known.Action(7e5, 3e5));
  const MonteCarloResult sure = Simulate(known.plan(), {.samples = 200000, .seed = 21});
  EXPECT_NEAR(sure.success_variance.value, 2.1e-7,
              kSe * sure.success_variance.standard_error);
  // That SE is the sample variance's of 200,000 nearly normal p: Var[p] sqrt(2 / n) =
  // 6.6e-10 (an SE from the 0/1 outcomes would be near 1e-3). The SE estimate itself
  // comes from the sample fourth moment, relative sd sqrt(96 / n) / 2 / 2 = 0.55%, and
  // the variance's, 0.32%: 3% is over 4 of their combined sd.
  const double variance_se = 2.1e-7 * std::sqrt(2.0 / 200000);
  EXPECT_LT(sure.success_variance.standard_error, 0.005);
  EXPECT_NEAR(sure.success_variance.standard_error, variance_se, 0.03 * variance_se);
}

TEST(PlanMonteCarlo, OccurrencesOfOneVariableShareItsP) {
  // Two raise(arms) in a row with p ~ Beta(1, 1): P = E[p^2] = 1/3, not the product of
  // independent draws 1/4 (56 SE apart at n = 1e5).
  PlanMaker maker;
  const int raise = maker.Action(1, 1);
  maker.Sequence({maker.Leaf(raise), maker.Leaf(raise)});
  const MonteCarloResult result = Simulate(maker.plan(), {.samples = 100000, .seed = 4});
  EXPECT_NEAR(result.success.value, 1.0 / 3.0, kSe * result.success.standard_error);
  EXPECT_GT(std::fabs(result.success.value - 0.25), 10 * result.success.standard_error);
}

TEST(PlanMonteCarlo, RetryOfAUniformP) {
  // 1 - E[(1 - p)^3] = 1 - 1/4 for p ~ Beta(1, 1) (independent attempts would give 7/8).
  PlanMaker maker;
  maker.Retry(maker.Leaf(maker.Action(1, 1)), 3);
  const MonteCarloResult result = Simulate(maker.plan(), {.samples = 100000, .seed = 5});
  EXPECT_NEAR(result.success.value, 0.75, kSe * result.success.standard_error);
}

TEST(PlanMonteCarlo, RepeatIsTheFourthMoment) {
  PlanMaker maker;
  const int step = maker.Action(2, 1);
  maker.Repeat(maker.Leaf(step), 4);
  const MonteCarloResult result = Simulate(maker.plan(), {.samples = 100000, .seed = 6});
  const double expected = maker.plan().variables[step].beta.RawMoment(4);  // 1/3
  EXPECT_NEAR(result.success.value, expected, kSe * result.success.standard_error);
  EXPECT_GT(std::fabs(result.success.value - std::pow(2.0 / 3.0, 4)),
            10 * result.success.standard_error);
}

TEST(PlanMonteCarlo, UncertainIfMixesTheBranches) {
  // q ~ Beta(3, 1) (E 0.75): then p ~ Beta(9, 1), else p ~ Beta(1, 4):
  // 0.75 * 0.9 + 0.25 * 0.2 = 0.725.
  PlanMaker maker;
  const int condition = maker.Condition(3, 1);
  const PlanNodeId then = maker.Leaf(maker.Action(9, 1));
  const PlanNodeId otherwise = maker.Leaf(maker.Action(1, 4));
  maker.If(condition, then, otherwise);
  const MonteCarloResult result = Simulate(maker.plan(), {.samples = 100000, .seed = 7});
  EXPECT_NEAR(result.success.value, 0.725, kSe * result.success.standard_error);
}

TEST(PlanMonteCarlo, ConditionProbabilityIsDrawnOncePerSample) {
  // repeat 2 { if c then (always succeeds) else (always fails) }: P = E[q^2] = 1/3 for
  // q ~ Beta(1, 1); a fresh q per evaluation would give 1/4.
  PlanMaker maker;
  const int condition = maker.Condition(1, 1);
  const PlanNodeId yes = maker.Leaf(maker.Action(1e9, 1e-3));
  const PlanNodeId no = maker.Leaf(maker.Action(1e-3, 1e9));
  maker.Repeat(maker.If(condition, yes, no), 2);
  const MonteCarloResult result = Simulate(maker.plan(), {.samples = 100000, .seed = 8});
  EXPECT_NEAR(result.success.value, 1.0 / 3.0, kSe * result.success.standard_error);
}

TEST(PlanMonteCarlo, DecidedIfAndChooseTakeTheirBranch) {
  PlanMaker maker;
  const PlanNodeId fails = maker.Leaf(maker.Action(1e-3, 1e9));
  const PlanNodeId succeeds = maker.Leaf(maker.Action(1e9, 1e-3));
  const PlanNodeId decided = maker.Node(PlanNode::Kind::kIf, {fails, succeeds});
  maker.plan().nodes[decided].decided = false;  // the beliefs say: else
  const PlanNodeId choose = maker.Node(PlanNode::Kind::kChoose, {fails, succeeds});
  maker.plan().nodes[choose].chosen = 1;
  maker.Sequence({decided, choose});
  EXPECT_EQ(Simulate(maker.plan(), {.samples = 1000}).success.value, 1.0);
}

TEST(PlanMonteCarlo, DurationQuantilesOfOneLeafAreLogNormal) {
  // p ~ Beta(1e6, 1) (a failure in 1e6) and fixed (mu, sigma) = (0.5, 0.4): the
  // duration is LogNormal(0.5, 0.4^2), quantile exp(mu + sigma z_q), mean
  // exp(mu + sigma^2 / 2). The quantile SE is the order-statistic half-interval; check
  // it also against the asymptotic sqrt(q (1 - q) / n) / f(x_q): the interval spans 2k
  // uniform spacings, k = sqrt(n q (1 - q)), so its relative sd is 1 / sqrt(2 k).
  const double mu = 0.5;
  const double sigma = 0.4;
  PlanMaker maker;
  maker.Leaf(maker.Action(1e6, 1, Fixed(mu, sigma), Fixed(mu, sigma)));
  const std::size_t n = 200000;
  const MonteCarloResult result = Simulate(
      maker.plan(), {.samples = n, .seed = 9, .quantiles = {0.05, 0.5, 0.9, 0.99}});
  ASSERT_EQ(result.duration_quantiles_s.size(), 4u);
  for (const auto& [q, figure] : result.duration_quantiles_s) {
    const double z = PhiInverse(q);
    const double x = std::exp(mu + sigma * z);
    const double density = std::exp(-0.5 * z * z) / (std::sqrt(2 * M_PI) * sigma * x);
    const double asymptotic_se = std::sqrt(q * (1 - q) / n) / density;
    EXPECT_NEAR(figure.value, x, kSe * figure.standard_error) << q;
    const double k = std::ceil(std::sqrt(n * q * (1 - q)));
    EXPECT_NEAR(figure.standard_error, asymptotic_se,
                kSe / std::sqrt(2 * k) * asymptotic_se)
        << q;
  }
  EXPECT_NEAR(result.duration_mean_s.value, std::exp(mu + sigma * sigma / 2),
              kSe * result.duration_mean_s.standard_error);
  EXPECT_NEAR(result.success_duration_mean_s.value, std::exp(mu + sigma * sigma / 2),
              kSe * result.success_duration_mean_s.standard_error);
}

TEST(PlanMonteCarlo, ASequenceTakesTheSumOfItsMeans) {
  PlanMaker maker;
  const PlanNodeId a = maker.Leaf(maker.Action(1e6, 1, Fixed(0.0, 0.3)));
  const PlanNodeId b = maker.Leaf(maker.Action(1e6, 1, Fixed(1.0, 0.6)));
  maker.Sequence({a, b});
  const MonteCarloResult result = Simulate(maker.plan(), {.samples = 100000, .seed = 10});
  const double expected = std::exp(0.0 + 0.045) + std::exp(1.0 + 0.18);
  EXPECT_NEAR(result.duration_mean_s.value, expected,
              kSe * result.duration_mean_s.standard_error);
}

TEST(PlanMonteCarlo, AFailureEndsThePlan) {
  // The first leaf (almost) always fails after LogNormal(-1, 0.2^2) s; the second would
  // take about e^5 = 148 s and must never run.
  PlanMaker maker;
  const PlanNodeId first =
      maker.Leaf(maker.Action(1, 1e6, Fixed(0, 0.1), Fixed(-1.0, 0.2)));
  const PlanNodeId second = maker.Leaf(maker.Action(1e6, 1, Fixed(5.0, 0.1)));
  const PlanNodeId root = maker.Sequence({first, second});
  const MonteCarloResult result = Simulate(maker.plan(), {.samples = 50000, .seed = 11});
  EXPECT_EQ(result.success.value, 0.0);  // P(success) is 1e-6 a sample
  EXPECT_NEAR(result.duration_mean_s.value, std::exp(-1.0 + 0.02),
              kSe * result.duration_mean_s.standard_error);
  EXPECT_GT(result.failure_share[first], 0.999);
  EXPECT_EQ(result.failure_share[second], 0.0);
  EXPECT_EQ(result.failure_share[root], 0.0);
  EXPECT_EQ(result.success_duration_mean_s.value, 0.0);  // no success: 0 by definition
  EXPECT_EQ(result.success_duration_mean_s.standard_error, 0.0);
}

// E[D - e | D > e] for D ~ LogNormal(mu, sigma^2): the partial expectation
// E[D; D > e] = exp(mu + sigma^2 / 2) Phi(sigma - z0), z0 = (log e - mu) / sigma.
double ExpectedRemaining(double mu, double sigma, double elapsed) {
  const double z0 = (std::log(elapsed) - mu) / sigma;
  return std::exp(mu + sigma * sigma / 2) * Phi(sigma - z0) / (1 - Phi(z0)) - elapsed;
}

TEST(PlanMonteCarlo, ElapsedTimeConditionsTheRemainingTime) {
  // LogNormal(0, 0.5^2), 1.5 s already spent: the remaining time has mean
  // ExpectedRemaining (0.55 s, shorter than the 1.13 s of a fresh run) and median
  // exp(sigma Q^-1(Q(z0) / 2)) - e.
  const double sigma = 0.5;
  const double elapsed = 1.5;
  PlanMaker maker;
  maker.Leaf(maker.Action(1e6, 1, Fixed(0.0, sigma)), elapsed);
  const MonteCarloResult result =
      Simulate(maker.plan(), {.samples = 100000, .seed = 12, .quantiles = {0.5}});
  EXPECT_NEAR(result.duration_mean_s.value, ExpectedRemaining(0.0, sigma, elapsed),
              kSe * result.duration_mean_s.standard_error);
  EXPECT_LT(result.duration_mean_s.value, std::exp(sigma * sigma / 2));
  const double z0 = std::log(elapsed) / sigma;
  const double median = std::exp(sigma * -PhiInverse((1 - Phi(z0)) / 2)) - elapsed;
  EXPECT_NEAR(result.duration_quantiles_s[0].second.value, median,
              kSe * result.duration_quantiles_s[0].second.standard_error);
}

TEST(PlanMonteCarlo, AnInProgressStepsOutcomeIsConditionedOnItsElapsedTime) {
  // p = 0.8, success LN(log 3, 0.3^2), failure LN(log 0.5, 0.3^2), 2 s elapsed: a
  // failure would almost surely have ended by now (Q_f = Q(4.62) = 1.9e-6, Q_s =
  // Q(-1.35) = 0.91), so P(success | running) = 0.8 Q_s / (0.8 Q_s + 0.2 Q_f) ~ 1 - 5e-7.
  PlanMaker maker;
  maker.Leaf(maker.Action(8e8, 2e8, Fixed(std::log(3.0), 0.3), Fixed(std::log(0.5), 0.3)),
             2.0);
  const MonteCarloResult result = Simulate(maker.plan(), {.samples = 100000, .seed = 23});
  EXPECT_GT(result.success.value, 0.9999);
  const double q_success = 1 - Phi(std::log(2.0 / 3.0) / 0.3);
  const double q_failure = 1 - Phi(std::log(4.0) / 0.3);
  const double expected = 0.8 * q_success / (0.8 * q_success + 0.2 * q_failure);
  // Every sample's P(success | parameters) is that value (the parameters are fixed).
  EXPECT_NEAR(result.success_variance.value, 0.0, 1e-12);
  EXPECT_GT(expected, 0.99999);
  // Just started (0.1 s, where both durations survive): close to the plain 0.8.
  PlanMaker early;
  early.Leaf(early.Action(8e8, 2e8, Fixed(std::log(3.0), 0.3), Fixed(std::log(0.5), 0.3)),
             0.1);
  const MonteCarloResult fresh = Simulate(early.plan(), {.samples = 100000, .seed = 24});
  const double early_success = 1 - Phi(std::log(0.1 / 3.0) / 0.3);
  const double early_failure = 1 - Phi(std::log(0.2) / 0.3);
  const double early_expected =
      0.8 * early_success / (0.8 * early_success + 0.2 * early_failure);
  EXPECT_NEAR(fresh.success.value, early_expected, kSe * fresh.success.standard_error);
}

TEST(PlanMonteCarlo, ElapsedFarInTheTailStillWorks) {
  // z0 = 40: Q(z0) underflows and the exact exponential rejection takes over. There
  // D - e = e (exp(sigma (Z - z0)) - 1) with Z - z0 about Exp(rate z0), so the mean
  // remaining time is e sigma / z0 (1 + O(1/z0)): within 4 SE plus 5%.
  const double sigma = 0.5;
  const double elapsed = std::exp(sigma * 40.0);
  PlanMaker maker;
  maker.Leaf(maker.Action(1e6, 1, Fixed(0.0, sigma)), elapsed);
  const MonteCarloResult result = Simulate(maker.plan(), {.samples = 20000, .seed = 13});
  const double approximate = elapsed * sigma / 40.0;
  EXPECT_NEAR(result.duration_mean_s.value, approximate,
              kSe * result.duration_mean_s.standard_error + 0.05 * approximate);
}

TEST(PlanMonteCarlo, ARetriedInProgressLeafStartsAfresh) {
  // An in-progress step that always fails, retried once: the first attempt's remaining
  // time plus a whole fresh attempt.
  const double sigma = 0.5;
  const double elapsed = 1.5;
  PlanMaker maker;
  maker.Retry(
      maker.Leaf(maker.Action(1e-3, 1e9, Fixed(0.0, 0.1), Fixed(0.0, sigma)), elapsed),
      2);
  const MonteCarloResult result = Simulate(maker.plan(), {.samples = 100000, .seed = 14});
  EXPECT_EQ(result.success.value, 0.0);
  EXPECT_NEAR(result.duration_mean_s.value,
              ExpectedRemaining(0.0, sigma, elapsed) + std::exp(sigma * sigma / 2),
              kSe * result.duration_mean_s.standard_error);
}

TEST(PlanMonteCarlo, DurationGivenSuccessLeavesOutTheFailedRuns) {
  // p = 1/2, success LN(log 3, 0.1^2), failure LN(log 0.5, 0.1^2): the median given
  // success is 3 s, the mean 3 exp(0.005); over all runs the 0.9-quantile is that of
  // the successes alone at level 0.8 (half the runs fail below 1 s).
  PlanMaker maker;
  maker.Leaf(maker.Action(1e9, 1e9, Fixed(std::log(3.0), 0.1), Fixed(std::log(0.5), 0.1)));
  const MonteCarloResult result =
      Simulate(maker.plan(), {.samples = 100000, .seed = 21, .quantiles = {0.5, 0.9}});
  ASSERT_EQ(result.success_duration_quantiles_s.size(), 2u);
  EXPECT_EQ(result.success_duration_quantiles_s[0].first, 0.5);
  const MonteCarloFigure& median = result.success_duration_quantiles_s[0].second;
  EXPECT_GT(median.standard_error, 0.0);
  EXPECT_NEAR(median.value, 3.0, kSe * median.standard_error);
  EXPECT_NEAR(result.success_duration_mean_s.value, 3.0 * std::exp(0.005),
              kSe * result.success_duration_mean_s.standard_error);
  const MonteCarloFigure& high = result.success_duration_quantiles_s[1].second;
  EXPECT_NEAR(high.value, 3.0 * std::exp(0.1 * PhiInverse(0.9)), kSe * high.standard_error);
  const MonteCarloFigure& all_high = result.duration_quantiles_s[1].second;
  EXPECT_NEAR(all_high.value, 3.0 * std::exp(0.1 * PhiInverse(0.8)),
              kSe * all_high.standard_error);
  EXPECT_LT(result.duration_quantiles_s[0].second.value, 3.0);
}

TEST(PlanMonteCarlo, NoSuccessNoDurationGivenSuccess) {
  PlanMaker maker;
  maker.Leaf(maker.Action(1e-3, 1e9));
  const MonteCarloResult result = Simulate(maker.plan(), {.samples = 1000, .seed = 22});
  EXPECT_EQ(result.success.value, 0.0);
  EXPECT_TRUE(result.success_duration_quantiles_s.empty());
  EXPECT_EQ(result.duration_quantiles_s.size(), 3u);
}

TEST(PlanMonteCarlo, DeadlineFigures) {
  // p ~ Beta(3, 1); success takes LogNormal(0, 0.5^2), failure LogNormal(-1, 0.3^2):
  // P(within T) = 0.75 Phi(log T / 0.5) + 0.25 Phi((log T + 1) / 0.3),
  // P(success and within T) = 0.75 Phi(log T / 0.5). Binomial SEs.
  PlanMaker maker;
  maker.Leaf(maker.Action(3, 1, Fixed(0.0, 0.5), Fixed(-1.0, 0.3)));
  const double deadline = 1.2;
  const MonteCarloResult result =
      Simulate(maker.plan(), {.samples = 100000, .seed = 15, .deadline_s = deadline});
  ASSERT_TRUE(result.within_deadline && result.success_within_deadline);
  const double log_t = std::log(deadline);
  const double success_within = 0.75 * Phi(log_t / 0.5);
  const double within = success_within + 0.25 * Phi((log_t + 1.0) / 0.3);
  EXPECT_NEAR(result.within_deadline->value, within,
              kSe * result.within_deadline->standard_error);
  EXPECT_NEAR(result.success_within_deadline->value, success_within,
              kSe * result.success_within_deadline->standard_error);
  EXPECT_FALSE(Simulate(maker.plan(), {.samples = 10}).within_deadline.has_value());
}

TEST(PlanMonteCarlo, FailureSharesSumToTheFailureProbability) {
  // sequence [A ~ Beta(9, 1), retry 2 of B ~ Beta(4, 1)]: A ends 10% of the runs;
  // B ends E[pA] E[(1 - pB)^2] = 0.9 * (1 * 2) / (5 * 6) = 0.06. Binomial SEs.
  PlanMaker maker;
  const PlanNodeId a = maker.Leaf(maker.Action(9, 1));
  const PlanNodeId b = maker.Leaf(maker.Action(4, 1));
  const PlanNodeId retry = maker.Retry(b, 2);
  const PlanNodeId root = maker.Sequence({a, retry});
  const std::size_t n = 100000;
  const MonteCarloResult result = Simulate(maker.plan(), {.samples = n, .seed = 16});
  ASSERT_EQ(result.failure_share.size(), maker.plan().nodes.size());
  const double total =
      std::accumulate(result.failure_share.begin(), result.failure_share.end(), 0.0);
  EXPECT_NEAR(total, 1.0 - result.success.value, 1e-12);
  EXPECT_EQ(result.failure_share[retry], 0.0);
  EXPECT_EQ(result.failure_share[root], 0.0);
  EXPECT_NEAR(result.failure_share[a], 0.1, kSe * std::sqrt(0.1 * 0.9 / n));
  EXPECT_NEAR(result.failure_share[b], 0.06, kSe * std::sqrt(0.06 * 0.94 / n));
}

void ExpectIdentical(const MonteCarloResult& a, const MonteCarloResult& b) {
  EXPECT_EQ(a.success.value, b.success.value);
  EXPECT_EQ(a.success.standard_error, b.success.standard_error);
  EXPECT_EQ(a.success_variance.value, b.success_variance.value);
  EXPECT_EQ(a.success_variance.standard_error, b.success_variance.standard_error);
  EXPECT_EQ(a.duration_mean_s.value, b.duration_mean_s.value);
  EXPECT_EQ(a.duration_mean_s.standard_error, b.duration_mean_s.standard_error);
  EXPECT_EQ(a.success_duration_mean_s.value, b.success_duration_mean_s.value);
  EXPECT_EQ(a.success_duration_mean_s.standard_error,
            b.success_duration_mean_s.standard_error);
  ASSERT_EQ(a.duration_quantiles_s.size(), b.duration_quantiles_s.size());
  for (std::size_t i = 0; i < a.duration_quantiles_s.size(); ++i) {
    EXPECT_EQ(a.duration_quantiles_s[i].second.value,
              b.duration_quantiles_s[i].second.value);
    EXPECT_EQ(a.duration_quantiles_s[i].second.standard_error,
              b.duration_quantiles_s[i].second.standard_error);
  }
  ASSERT_EQ(a.within_deadline.has_value(), b.within_deadline.has_value());
  if (a.within_deadline) {
    EXPECT_EQ(a.within_deadline->value, b.within_deadline->value);
    EXPECT_EQ(a.success_within_deadline->value, b.success_within_deadline->value);
  }
  EXPECT_EQ(a.failure_share, b.failure_share);
}

// A plan with every instruction: a shared variable, an uncertain if, a retry, a repeat.
// look's duration parameters are uncertain but concentrated (E[sigma^2] = 0.09, shape
// 30): with a small shape, exp(sigma Z) with sigma^2 ~ InvGamma has an infinite mean
// and the sample mean would not settle.
Plan MixedPlan() {
  PlanMaker maker;
  const int raise = maker.Action(8, 2, Fixed(0.0, 0.3), Fixed(-0.5, 0.5));
  const int look =
      maker.Action(5, 1, {.mean = 0.2, .kappa = 20, .shape = 30, .scale = 0.09 * 29});
  const int blocked = maker.Condition(2, 3);
  const PlanNodeId raise_once = maker.Leaf(raise);
  const PlanNodeId retry = maker.Retry(maker.Leaf(look), 3);
  const PlanNodeId branch = maker.If(blocked, maker.Leaf(raise), maker.Sequence({}));
  const PlanNodeId repeat = maker.Repeat(maker.Leaf(look), 2);
  maker.Sequence({raise_once, retry, branch, repeat});
  return maker.plan();
}

TEST(PlanMonteCarlo, ThreadCountDoesNotChangeTheResult) {
  const Plan plan = MixedPlan();
  MonteCarloOptions options{
      .samples = 100003, .seed = 17, .threads = 1, .block_size = 1000, .deadline_s = 3.0};
  const MonteCarloResult one = Simulate(plan, options);
  options.threads = 2;
  ExpectIdentical(one, Simulate(plan, options));
  options.threads = 7;
  ExpectIdentical(one, Simulate(plan, options));
  options.threads = 0;
  ExpectIdentical(one, Simulate(plan, options));
}

TEST(PlanMonteCarlo, AnotherSeedGivesAnotherConsistentAnswer) {
  const Plan plan = MixedPlan();
  const MonteCarloResult a = Simulate(plan, {.samples = 50000, .seed = 18});
  const MonteCarloResult b = Simulate(plan, {.samples = 50000, .seed = 19});
  ExpectIdentical(a, Simulate(plan, {.samples = 50000, .seed = 18, .deadline_s = {}}));
  EXPECT_NE(a.success.value, b.success.value);
  EXPECT_NE(a.duration_mean_s.value, b.duration_mean_s.value);
  const auto consistent = [](const MonteCarloFigure& x, const MonteCarloFigure& y) {
    return std::fabs(x.value - y.value) <
           kSe * std::hypot(x.standard_error, y.standard_error);
  };
  EXPECT_TRUE(consistent(a.success, b.success));
  EXPECT_TRUE(consistent(a.duration_mean_s, b.duration_mean_s));
  EXPECT_TRUE(
      consistent(a.duration_quantiles_s[1].second, b.duration_quantiles_s[1].second));
}

TEST(PlanMonteCarlo, StandardErrorsMatchTheSpreadOverSeeds) {
  // 60 runs with different seeds: the sd of the estimates should equal the reported SE.
  // The sample sd of 60 values has a relative SE of about 1 / sqrt(2 * 59) = 9%, so
  // allow 35% (about 4 of those).
  const Plan plan = MixedPlan();
  constexpr int runs = 60;
  std::vector<double> success, mean, median;
  double success_se = 0, mean_se = 0, median_se = 0;
  for (int run = 0; run < runs; ++run) {
    const MonteCarloResult r = Simulate(
        plan, {.samples = 5000, .seed = 100 + static_cast<uint64_t>(run), .threads = 1});
    success.push_back(r.success.value);
    mean.push_back(r.duration_mean_s.value);
    median.push_back(r.duration_quantiles_s[1].second.value);
    success_se += r.success.standard_error / runs;
    mean_se += r.duration_mean_s.standard_error / runs;
    median_se += r.duration_quantiles_s[1].second.standard_error / runs;
  }
  const auto sd = [](const std::vector<double>& x) {
    const double m = std::accumulate(x.begin(), x.end(), 0.0) / x.size();
    double s = 0;
    for (double v : x) s += (v - m) * (v - m);
    return std::sqrt(s / (x.size() - 1));
  };
  EXPECT_NEAR(sd(success), success_se, 0.35 * success_se);
  EXPECT_NEAR(sd(mean), mean_se, 0.35 * mean_se);
  EXPECT_NEAR(sd(median), median_se, 0.35 * median_se);
}

TEST(PlanMonteCarlo, EmptyPlansSucceedAtOnce) {
  PlanMaker maker;
  const PlanNodeId leaf = maker.Leaf(maker.Action(1, 1));
  maker.Repeat(leaf, 0);
  MonteCarloResult result = Simulate(maker.plan(), {.samples = 100});
  EXPECT_EQ(result.success.value, 1.0);
  EXPECT_EQ(result.duration_mean_s.value, 0.0);
  EXPECT_EQ(result.duration_quantiles_s[2].second.value, 0.0);
  EXPECT_EQ(result.success_duration_mean_s.value, 0.0);
  maker.Sequence({});
  EXPECT_EQ(Simulate(maker.plan(), {.samples = 1}).success.value, 1.0);
}

TEST(PlanMonteCarlo, WorkPerSampleIsBounded) {
  // repeat 2e9 of a leaf would loop 2e9 times per sample: refused before sampling.
  PlanMaker huge;
  huge.Repeat(huge.Leaf(huge.Action(1e6, 1)), 2000000000);
  auto refused = SimulatePlan(huge.plan(), {.samples = 10});
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::kLimitExceeded);
  EXPECT_NE(refused.error().message.find("max_leaf_runs"), std::string::npos);
  // The bound is the worst case: retry 10 of a repeat 5 of two leaves = 100 runs.
  PlanMaker nested;
  const int a = nested.Action(1, 1);
  const int b = nested.Action(1, 1);
  nested.Retry(nested.Repeat(nested.Sequence({nested.Leaf(a), nested.Leaf(b)}), 5), 10);
  EXPECT_TRUE(SimulatePlan(nested.plan(), {.samples = 10, .max_leaf_runs = 100}));
  auto over = SimulatePlan(nested.plan(), {.samples = 10, .max_leaf_runs = 99});
  ASSERT_FALSE(over);
  EXPECT_EQ(over.error().code, ErrorCode::kLimitExceeded);
  EXPECT_FALSE(SimulatePlan(nested.plan(), {.samples = 10, .max_leaf_runs = 0}));
}

TEST(PlanMonteCarlo, InvalidOptionsAreErrors) {
  PlanMaker maker;
  maker.Leaf(maker.Action(1, 1));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const MonteCarloOptions& options :
       {MonteCarloOptions{.samples = 0}, MonteCarloOptions{.threads = -1},
        MonteCarloOptions{.block_size = 0}, MonteCarloOptions{.quantiles = {0.0}},
        MonteCarloOptions{.quantiles = {1.0}}, MonteCarloOptions{.quantiles = {nan}},
        MonteCarloOptions{.deadline_s = -1.0}, MonteCarloOptions{.deadline_s = nan},
        MonteCarloOptions{.deadline_s = std::numeric_limits<double>::infinity()}}) {
    auto result = SimulatePlan(maker.plan(), options);
    ASSERT_FALSE(result.has_value());
    EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(result.error().message.find("Monte Carlo options"), std::string::npos);
  }
}

TEST(PlanMonteCarlo, InvalidPlansAreErrors) {
  const auto code_of = [](const Plan& plan) {
    auto result = SimulatePlan(plan, {.samples = 10});
    return result.has_value() ? std::optional<ErrorCode>() : result.error().code;
  };
  EXPECT_EQ(code_of(Plan{}), ErrorCode::kInvalidArgument);  // no root
  {
    PlanMaker maker;
    maker.Retry(maker.Leaf(maker.Action(1, 1)), 0);
    EXPECT_EQ(code_of(maker.plan()), ErrorCode::kInvalidArgument);
  }
  {
    PlanMaker maker;  // a leaf of a condition variable
    maker.Leaf(maker.Condition(1, 1));
    EXPECT_EQ(code_of(maker.plan()), ErrorCode::kInvalidArgument);
  }
  {
    PlanMaker maker;  // an if on an action variable
    const int action = maker.Action(1, 1);
    maker.If(action, maker.Leaf(action), maker.Sequence({}));
    EXPECT_EQ(code_of(maker.plan()), ErrorCode::kInvalidArgument);
  }
  {
    PlanMaker maker;  // invalid duration parameters
    maker.Leaf(maker.Action(1, 1, {.shape = 0.5}));
    EXPECT_EQ(code_of(maker.plan()), ErrorCode::kInvalidArgument);
  }
  for (double elapsed : {-1.0, std::numeric_limits<double>::quiet_NaN()}) {
    PlanMaker maker;
    maker.Leaf(maker.Action(1, 1), elapsed);
    EXPECT_EQ(code_of(maker.plan()), ErrorCode::kInvalidArgument) << elapsed;
  }
  {
    // A DAG that doubles 30 times: 2^30 leaf occurrences exceed the instruction limit.
    PlanMaker maker;
    PlanNodeId node = maker.Leaf(maker.Action(1, 1));
    for (int level = 0; level < 30; ++level) node = maker.Sequence({node, node});
    EXPECT_EQ(code_of(maker.plan()), ErrorCode::kLimitExceeded);
  }
}

}  // namespace
}  // namespace selfassess
