#include "plans/plan_exact.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace selfassess {
namespace {

using testing::HasSubstr;

// Builds plans by hand.
struct PlanMaker {
  Plan plan;

  int Var(double alpha, double beta,
          PlanVariable::Kind kind = PlanVariable::Kind::kAction) {
    PlanVariable variable;
    variable.kind = kind;
    variable.name = "v" + std::to_string(plan.variables.size());
    variable.beta = *BetaBernoulli::FromAlphaBeta(alpha, beta);
    return plan.AddVariable(variable);
  }
  PlanNodeId Node(PlanNode::Kind kind, std::vector<PlanNodeId> children, int count = 0) {
    PlanNode node;
    node.kind = kind;
    node.children = std::move(children);
    node.count = count;
    return plan.Add(node);
  }
  PlanNodeId Leaf(int variable) {
    PlanNode node;
    node.kind = PlanNode::Kind::kLeaf;
    node.variable = variable;
    return plan.Add(node);
  }
  PlanNodeId Seq(std::vector<PlanNodeId> children) {
    return Node(PlanNode::Kind::kSequence, std::move(children));
  }
  PlanNodeId If(int condition, PlanNodeId then_id, PlanNodeId else_id) {
    PlanNodeId id = Node(PlanNode::Kind::kIf, {then_id, else_id});
    plan.nodes[id].condition = condition;
    return id;
  }
  PlanNodeId Decided(bool holds, PlanNodeId then_id, PlanNodeId else_id) {
    PlanNodeId id = Node(PlanNode::Kind::kIf, {then_id, else_id});
    plan.nodes[id].decided = holds;
    return id;
  }
  PlanNodeId Retry(int attempts, PlanNodeId body) {
    return Node(PlanNode::Kind::kRetry, {body}, attempts);
  }
  PlanNodeId Repeat(int times, PlanNodeId body) {
    return Node(PlanNode::Kind::kRepeat, {body}, times);
  }
  PlanNodeId Choose(int chosen, std::vector<PlanNodeId> children) {
    PlanNodeId id = Node(PlanNode::Kind::kChoose, std::move(children));
    plan.nodes[id].chosen = chosen;
    return id;
  }
  const Plan& Root(PlanNodeId root) {
    plan.root = root;
    return plan;
  }
};

ExactSuccess ExactOrDie(const Plan& plan, const ExactOptions& options = {}) {
  Result<ExactSuccess> result = ComputeExactSuccess(plan, options);
  EXPECT_TRUE(result.has_value()) << result.error().message;
  EXPECT_TRUE(result.has_value() && result->exact) << result->reason;
  return result.value_or(ExactSuccess{});
}

// E[p^k] of Beta(a, b), written out independently of BetaBernoulli.
double Moment(double a, double b, int k) {
  double moment = 1.0;
  for (int j = 0; j < k; ++j) moment *= (a + j) / (a + b + j);
  return moment;
}

TEST(PlanExact, SingleLeafIsItsBetaMean) {
  PlanMaker maker;
  const Plan& plan = maker.Root(maker.Leaf(maker.Var(2, 3)));
  ExactSuccess success = ExactOrDie(plan);
  EXPECT_NEAR(success.mean, 0.4, 1e-15);
  EXPECT_NEAR(success.second_moment, 2.0 * 3.0 / (5.0 * 6.0), 1e-15);
  EXPECT_NEAR(success.variance(), 0.04, 1e-15);  // 2 * 3 / (25 * 6)
  EXPECT_EQ(success.factors, 1u);
}

TEST(PlanExact, SameSignatureTwiceIsOneUnknownSquared) {
  PlanMaker maker;
  const int p = maker.Var(4.5, 0.5);
  const Plan& plan = maker.Root(maker.Seq({maker.Leaf(p), maker.Leaf(p)}));
  ExactSuccess success = ExactOrDie(plan);
  // E[p^2] = a (a + 1) / ((a + b)(a + b + 1)), not E[p]^2 = 0.81.
  EXPECT_NEAR(success.mean, 4.5 * 5.5 / (5.0 * 6.0), 1e-14);
  EXPECT_NEAR(success.second_moment, Moment(4.5, 0.5, 4), 1e-14);
  EXPECT_EQ(success.factors, 1u);
}

TEST(PlanExact, SharedNodeCountsEachOccurrence) {
  PlanMaker maker;
  const PlanNodeId leaf = maker.Leaf(maker.Var(2, 3));
  const Plan& plan = maker.Root(maker.Seq({leaf, leaf}));
  EXPECT_NEAR(ExactOrDie(plan).mean, Moment(2, 3, 2), 1e-15);
}

TEST(PlanExact, DistinctSignaturesMultiplyTheirMeans) {
  PlanMaker maker;
  const Plan& plan =
      maker.Root(maker.Seq({maker.Leaf(maker.Var(2, 3)), maker.Leaf(maker.Var(4, 1))}));
  ExactSuccess success = ExactOrDie(plan);
  EXPECT_NEAR(success.mean, 0.4 * 0.8, 1e-15);
  EXPECT_NEAR(success.second_moment, Moment(2, 3, 2) * Moment(4, 1, 2), 1e-15);
  EXPECT_EQ(success.factors, 2u);
}

TEST(PlanExact, UncertainIfMixesByTheConditionProbability) {
  PlanMaker maker;
  const int q = maker.Var(3, 7, PlanVariable::Kind::kCondition);
  const int a = maker.Var(2, 3);
  const int b = maker.Var(4, 1);
  const Plan& plan = maker.Root(maker.If(q, maker.Leaf(a), maker.Leaf(b)));
  ExactSuccess success = ExactOrDie(plan);
  EXPECT_NEAR(success.mean, 0.3 * 0.4 + 0.7 * 0.8, 1e-15);
  // E[(q a + (1-q) b)^2] = E[q^2] E[a^2] + 2 E[q(1-q)] E[a] E[b] + E[(1-q)^2] E[b^2],
  // E[q^2] = 12/110, E[q(1-q)] = 21/110, E[(1-q)^2] = 56/110.
  const double expected =
      (12.0 * 0.2 + 2.0 * 21.0 * 0.4 * 0.8 + 56.0 * (20.0 / 30.0)) / 110.0;
  EXPECT_NEAR(success.second_moment, expected, 1e-15);
}

TEST(PlanExact, UncertainIfWithoutElseSucceedsWhenTheConditionFails) {
  PlanMaker maker;
  const int q = maker.Var(3, 7, PlanVariable::Kind::kCondition);
  const Plan& plan = maker.Root(maker.If(q, maker.Leaf(maker.Var(2, 3)), maker.Seq({})));
  EXPECT_NEAR(ExactOrDie(plan).mean, 0.3 * 0.4 + 0.7, 1e-15);
}

TEST(PlanExact, RetryThreeOfUniformIsThreeQuarters) {
  PlanMaker maker;
  const Plan& plan = maker.Root(maker.Retry(3, maker.Leaf(maker.Var(1, 1))));
  ExactSuccess success = ExactOrDie(plan);
  // 1 - E[(1-p)^3] = 1 - 1/4; E[S^2] = 1 - 2 E[(1-p)^3] + E[(1-p)^6] = 1/2 + 1/7.
  EXPECT_NEAR(success.mean, 0.75, 1e-15);
  EXPECT_NEAR(success.second_moment, 0.5 + 1.0 / 7.0, 1e-15);
}

TEST(PlanExact, NestedRetriesOfTenStayAccurate) {
  // retry 10 of retry 10 of p: S = 1 - (1-p)^100. In powers of p alone its coefficients
  // reach C(100, 50) ~ 1e29 with alternating signs; here nothing is subtracted.
  PlanMaker maker;
  const Plan& plan =
      maker.Root(maker.Retry(10, maker.Retry(10, maker.Leaf(maker.Var(2, 3)))));
  ExactSuccess success = ExactOrDie(plan);
  const double fail100 = Moment(3, 2, 100);  // E[(1-p)^100]: 1 - p ~ Beta(3, 2)
  const double fail200 = Moment(3, 2, 200);
  EXPECT_NEAR(1.0 - success.mean, fail100, 1e-12 * fail100);
  EXPECT_NEAR(success.second_moment, 1.0 - 2.0 * fail100 + fail200, 1e-14);
}

TEST(PlanExact, RepeatIsAPowerOfTheOneUnknown) {
  PlanMaker maker;
  const Plan& plan = maker.Root(maker.Repeat(4, maker.Leaf(maker.Var(2, 3))));
  ExactSuccess success = ExactOrDie(plan);
  EXPECT_NEAR(success.mean, Moment(2, 3, 4), 1e-15);
  EXPECT_NEAR(success.second_moment, Moment(2, 3, 8), 1e-15);
}

TEST(PlanExact, RepeatZeroTimesAlwaysSucceeds) {
  PlanMaker maker;
  const Plan& plan = maker.Root(maker.Repeat(0, maker.Leaf(maker.Var(2, 3))));
  ExactSuccess success = ExactOrDie(plan);
  EXPECT_EQ(success.mean, 1.0);
  EXPECT_EQ(success.variance(), 0.0);
  BetaBernoulli matched = success.MomentMatched();  // mean 1 is kept inside (0, 1)
  EXPECT_GT(matched.Mean(), 0.999);
}

// Regression: repeat 0 of a body with a polynomial factor left a constant factor
// without variables, which the product of a sequence could not place.
TEST(PlanExact, RepeatZeroOfARetryInASequence) {
  PlanMaker maker;
  const int a = maker.Var(2, 3);
  const PlanNodeId nothing = maker.Repeat(0, maker.Retry(2, maker.Leaf(a)));
  ExactSuccess success = ExactOrDie(maker.Root(maker.Seq({nothing, maker.Leaf(a)})));
  EXPECT_NEAR(success.mean, 0.4, 1e-15);
  // Below a retry (failure needed): retry 2 of [repeat 0 ...] never fails.
  ExactSuccess retried = ExactOrDie(maker.Root(maker.Retry(2, maker.Seq({nothing}))));
  EXPECT_EQ(retried.mean, 1.0);
}

TEST(PlanExact, LongRepeatUsesLogGamma) {
  // E[p^n] for Beta(2, 3) is 4! (n + 1)! / (n + 4)! = 24 / ((n + 2)(n + 3)(n + 4)).
  PlanMaker maker;
  const double n = 1e6;
  const Plan& plan = maker.Root(maker.Repeat(1000000, maker.Leaf(maker.Var(2, 3))));
  EXPECT_NEAR(ExactOrDie(plan).mean, 24.0 / ((n + 2) * (n + 3) * (n + 4)),
              1e-9 * 24 / 1e18);
}

TEST(PlanExact, DecidedIfRunsItsBranch) {
  PlanMaker maker;
  const int a = maker.Var(2, 3);
  const int b = maker.Var(4, 1);
  PlanNodeId then_id = maker.Leaf(a);
  PlanNodeId else_id = maker.Leaf(b);
  EXPECT_NEAR(ExactOrDie(maker.Root(maker.Decided(true, then_id, else_id))).mean, 0.4,
              1e-15);
  EXPECT_NEAR(ExactOrDie(maker.Root(maker.Decided(false, then_id, else_id))).mean, 0.8,
              1e-15);
}

TEST(PlanExact, ChooseRunsTheChosenAlternative) {
  PlanMaker maker;
  const int a = maker.Var(2, 3);
  const int b = maker.Var(4, 1);
  const Plan& plan = maker.Root(
      maker.Choose(1, {maker.Leaf(a), maker.Seq({maker.Leaf(b), maker.Leaf(b)})}));
  EXPECT_NEAR(ExactOrDie(plan).mean, Moment(4, 1, 2), 1e-15);
}

TEST(PlanExact, EmptySequenceSucceeds) {
  PlanMaker maker;
  ExactSuccess success = ExactOrDie(maker.Root(maker.Seq({})));
  EXPECT_EQ(success.mean, 1.0);
  EXPECT_EQ(success.second_moment, 1.0);
}

TEST(PlanExact, TenThousandStepsUnderflowToZeroWithoutNaN) {
  PlanMaker maker;
  std::vector<PlanNodeId> leaves;
  for (int i = 0; i < 10000; ++i) leaves.push_back(maker.Leaf(maker.Var(1, 1)));
  ExactSuccess success = ExactOrDie(maker.Root(maker.Seq(leaves)));
  EXPECT_EQ(success.mean, 0.0);  // 2^-10000
  EXPECT_EQ(success.factors, 10000u);
  BetaBernoulli matched = success.MomentMatched();
  EXPECT_LT(matched.Mean(), 1e-11);
}

TEST(PlanExact, MomentMatchedKeepsMeanAndVariance) {
  PlanMaker maker;
  const int q = maker.Var(3, 7, PlanVariable::Kind::kCondition);
  const int a = maker.Var(2, 3);
  const Plan& plan = maker.Root(maker.Seq(
      {maker.If(q, maker.Retry(2, maker.Leaf(a)), maker.Leaf(a)), maker.Leaf(a)}));
  ExactSuccess success = ExactOrDie(plan);
  BetaBernoulli matched = success.MomentMatched();
  EXPECT_NEAR(matched.Mean(), success.mean, 1e-12);
  EXPECT_NEAR(matched.Variance(), success.variance(), 1e-12);
}

// ---- Brute force: the moments by quadrature over the Beta densities. ----

// Gauss–Legendre nodes and weights on [0, 1] (Newton on P_n from the Chebyshev guess).
void GaussLegendre(int n, std::vector<double>& nodes, std::vector<double>& weights) {
  nodes.assign(n, 0.0);
  weights.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(M_PI * (i + 0.75) / (n + 0.5));
    double derivative = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      derivative = n * (x * p1 - p0) / (x * x - 1.0);
      double step = p1 / derivative;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    nodes[i] = (1.0 + x) / 2.0;
    weights[i] = 1.0 / ((1.0 - x * x) * derivative * derivative);  // (2 / ...) / 2
  }
}

// S(p) by the plan's semantics, evaluated at one point (independent of the engine).
double DirectSuccess(const Plan& plan, PlanNodeId id, const std::vector<double>& p) {
  const PlanNode& node = plan.nodes[id];
  auto child = [&](std::size_t i) { return DirectSuccess(plan, node.children[i], p); };
  switch (node.kind) {
    case PlanNode::Kind::kLeaf:
      return p[node.variable];
    case PlanNode::Kind::kSequence: {
      double product = 1.0;
      for (std::size_t i = 0; i < node.children.size(); ++i) product *= child(i);
      return product;
    }
    case PlanNode::Kind::kIf:
      if (node.decided) return child(*node.decided ? 0 : 1);
      return p[node.condition] * child(0) + (1.0 - p[node.condition]) * child(1);
    case PlanNode::Kind::kRetry:
      return 1.0 - std::pow(1.0 - child(0), node.count);
    case PlanNode::Kind::kRepeat:
      return std::pow(child(0), node.count);
    case PlanNode::Kind::kChoose:
      return child(node.chosen);
  }
  return 0.0;
}

// The degree of S in variable v (an upper bound), from the semantics.
int Degree(const Plan& plan, PlanNodeId id, int v) {
  const PlanNode& node = plan.nodes[id];
  auto child = [&](std::size_t i) { return Degree(plan, node.children[i], v); };
  switch (node.kind) {
    case PlanNode::Kind::kLeaf:
      return node.variable == v ? 1 : 0;
    case PlanNode::Kind::kSequence: {
      int sum = 0;
      for (std::size_t i = 0; i < node.children.size(); ++i) sum += child(i);
      return sum;
    }
    case PlanNode::Kind::kIf:
      if (node.decided) return child(*node.decided ? 0 : 1);
      return std::max(child(0), child(1)) + (node.condition == v ? 1 : 0);
    case PlanNode::Kind::kRetry:
    case PlanNode::Kind::kRepeat:
      return node.count * child(0);
    case PlanNode::Kind::kChoose:
      return child(node.chosen);
  }
  return 0;
}

// E[S] and E[S^2] by a tensor-product Gauss–Legendre rule against the Beta densities.
// Every Beta here has integer parameters, so density * S^2 is a polynomial of degree
// a + b - 2 + 2 deg_v(S) in each p_v, and n nodes integrate degree 2n - 1 exactly: the
// quadrature has no truncation error, only rounding (~1e-15 relative; all terms >= 0).
std::pair<double, double> BruteForceMoments(const Plan& plan) {
  const std::size_t dims = plan.variables.size();
  std::vector<std::vector<double>> nodes(dims), weights(dims);
  for (std::size_t v = 0; v < dims; ++v) {
    const double a = plan.variables[v].beta.alpha(), b = plan.variables[v].beta.beta();
    const int degree =
        static_cast<int>(a + b) - 2 + 2 * Degree(plan, plan.root, static_cast<int>(v));
    GaussLegendre(degree / 2 + 1, nodes[v], weights[v]);
    for (std::size_t i = 0; i < nodes[v].size(); ++i) {
      // Beta(a, b) density with integer a, b: (a+b-1)! / ((a-1)! (b-1)!) x^{a-1}
      // (1-x)^{b-1}.
      const double x = nodes[v][i];
      weights[v][i] *= std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b)) *
                       std::pow(x, a - 1) * std::pow(1 - x, b - 1);
    }
  }
  std::vector<std::size_t> index(dims, 0);
  std::vector<double> p(dims);
  double mean = 0.0, second = 0.0;
  while (true) {
    double weight = 1.0;
    for (std::size_t v = 0; v < dims; ++v) {
      p[v] = nodes[v][index[v]];
      weight *= weights[v][index[v]];
    }
    const double s = DirectSuccess(plan, plan.root, p);
    mean += weight * s;
    second += weight * s * s;
    std::size_t v = 0;
    while (v < dims && ++index[v] == nodes[v].size()) index[v++] = 0;
    if (v == dims) break;
  }
  return {mean, second};
}

// A random plan of depth <= 4 over two or three action variables and one condition,
// so that signatures recur across branches, retries and repeats.
PlanNodeId RandomNode(PlanMaker& maker, std::mt19937_64& rng, int depth, int actions,
                      int condition) {
  auto uniform = [&](int lo, int hi) {
    return std::uniform_int_distribution<int>(lo, hi)(rng);
  };
  // Composite near the root (so every plan has structure), leaves at depth 4.
  const int kind = depth >= 4 ? 0 : uniform(depth <= 2 ? 1 : 0, 6);
  auto sub = [&] { return RandomNode(maker, rng, depth + 1, actions, condition); };
  switch (kind) {
    case 0:
      return maker.Leaf(uniform(0, actions - 1));
    case 1: {
      std::vector<PlanNodeId> children;
      for (int i = uniform(depth <= 2 ? 2 : 0, 3); i > 0; --i) children.push_back(sub());
      return maker.Seq(children);
    }
    case 2: {
      PlanNodeId then_id = sub();
      return maker.If(condition, then_id, sub());
    }
    case 3: {
      PlanNodeId then_id = sub();
      return maker.Decided(uniform(0, 1) == 1, then_id, sub());
    }
    case 4:
      return maker.Retry(uniform(2, 3), sub());
    case 5:
      return maker.Repeat(uniform(1, 3), sub());
    default: {
      PlanNodeId first = sub();
      return maker.Choose(uniform(0, 1), {first, sub()});
    }
  }
}

TEST(PlanExactBruteForce, RandomSharedPlansMatchQuadrature) {
  std::mt19937_64 rng(20240611);
  int checked = 0;
  while (checked < 40) {
    PlanMaker maker;
    const int actions = 2 + checked % 2;
    maker.Var(2, 3);
    maker.Var(1, 1);
    if (actions == 3) maker.Var(5, 2);
    const int condition = maker.Var(3, 7, PlanVariable::Kind::kCondition);
    const Plan& plan = maker.Root(RandomNode(maker, rng, 1, actions, condition));
    int max_degree = 0;
    for (int v = 0; v < static_cast<int>(plan.variables.size()); ++v) {
      max_degree = std::max(max_degree, Degree(plan, plan.root, v));
    }
    if (max_degree > 30) continue;  // keeps the quadrature small
    ++checked;
    const auto [mean, second] = BruteForceMoments(plan);
    ExactSuccess success = ExactOrDie(plan);
    // Relative 1e-9: both sides are accurate to ~1e-14; the brief asks for 1e-6.
    EXPECT_NEAR(success.mean, mean, 1e-9 * mean) << "plan " << checked;
    EXPECT_NEAR(success.second_moment, second, 1e-9 * second) << "plan " << checked;
  }
}

// Retries of ten, nested, over shared signatures. In powers of p alone their
// coefficients alternate in sign and reach ~1e29 (C(100, 50)) or more.
TEST(PlanExactBruteForce, NestedRetriesOfTenMatchQuadrature) {
  for (int shape = 0; shape < 3; ++shape) {
    PlanMaker maker;
    const int a = maker.Var(2, 3);
    const int b = maker.Var(3, 2);
    PlanNodeId root = kNoPlanNode;
    if (shape == 0) {  // one signature throughout: degree 210 in a
      const PlanNodeId inner = maker.Retry(10, maker.Seq({maker.Leaf(a), maker.Leaf(a)}));
      root = maker.Retry(10, maker.Seq({maker.Leaf(a), inner}));
    } else if (shape == 1) {  // retry 10 of [a, retry 10 of b]
      root = maker.Retry(10, maker.Seq({maker.Leaf(a), maker.Retry(10, maker.Leaf(b))}));
    } else {  // retry 4 of [a, retry 4 of [b, a]]
      const PlanNodeId inner = maker.Retry(4, maker.Seq({maker.Leaf(b), maker.Leaf(a)}));
      root = maker.Retry(4, maker.Seq({maker.Leaf(a), inner}));
    }
    const Plan& plan = maker.Root(root);
    const auto [mean, second] = BruteForceMoments(plan);
    ExactSuccess success = ExactOrDie(plan);
    EXPECT_NEAR(success.mean, mean, 1e-10 * mean) << "shape " << shape;
    EXPECT_NEAR(success.second_moment, second, 1e-10 * second) << "shape " << shape;
  }
}

// ---- Limits and errors. ----

TEST(PlanExactLimits, ExplodingRetriesFallBackWithAReason) {
  PlanMaker maker;
  PlanNodeId body = maker.Leaf(maker.Var(2, 3));
  for (int level = 0; level < 6; ++level) {
    body = maker.Retry(
        5, maker.Seq({maker.Leaf(maker.Var(2, 3)), body, maker.Leaf(maker.Var(4, 1))}));
  }
  const Plan& plan = maker.Root(body);
  Result<ExactSuccess> small = ComputeExactSuccess(plan, ExactOptions{.max_terms = 200});
  ASSERT_TRUE(small.has_value()) << small.error().message;
  EXPECT_FALSE(small->exact);
  EXPECT_THAT(small->reason, HasSubstr("max_terms"));
  Result<ExactSuccess> defaults = ComputeExactSuccess(plan);
  ASSERT_TRUE(defaults.has_value()) << defaults.error().message;
  EXPECT_FALSE(defaults->exact);
  EXPECT_FALSE(defaults->reason.empty());
}

// Issue 12: a retry of two uncertain ifs on one condition and a repeat fell back to
// Monte Carlo ("a factor would exceed 20000 terms") although S has 99 terms in the
// powers of the p's and 648 in the engine's basis: only the square formed for E[S^2]
// grew past the cap. The library action `retry: [{if: [c2(w)], p: 0.75, then: [pb],
// else: [pa, pa]}, {if: [c2(w)], p: 0.75, then: [pb]}, {repeat: [pd, pc, pf], times:
// 2}], attempts: 3` with one success and one failure per primitive (Beta(2, 2) on the
// uniform default) and the condition's prior Beta(1.5, 0.5) (mean 0.75, strength 2).
// The reference is exact rational arithmetic, independent of the engine: S = 1 - (1 -
// B)^3, B = (q pb + (1 - q) pa^2) (q pb + 1 - q) (pd pc pf)^2, expanded in powers of
// the p's by sympy, each monomial's moment the product of E[p^k] = prod_{j<k} (a + j) /
// (a + b + j):
//   E[S]   = 1509068800697 / 63727534080000          = 0.023680012454312118898
//   E[S^2] = 24649180451197407689 / 8613626724420157440000 = 0.0028616494816655424374
//   sd     = 0.047967765132734351485.
TEST(PlanExact, RetriedIfsOnOneConditionStayExact) {
  PlanMaker maker;
  const int q = maker.Var(1.5, 0.5, PlanVariable::Kind::kCondition);
  const int pa = maker.Var(2, 2), pb = maker.Var(2, 2), pc = maker.Var(2, 2);
  const int pd = maker.Var(2, 2), pf = maker.Var(2, 2);
  const PlanNodeId first = maker.If(q, maker.Seq({maker.Leaf(pb)}),
                                    maker.Seq({maker.Leaf(pa), maker.Leaf(pa)}));
  const PlanNodeId second = maker.If(q, maker.Seq({maker.Leaf(pb)}), maker.Seq({}));
  const PlanNodeId repeat =
      maker.Repeat(2, maker.Seq({maker.Leaf(pd), maker.Leaf(pc), maker.Leaf(pf)}));
  const Plan& plan = maker.Root(maker.Retry(3, maker.Seq({first, second, repeat})));
  const ExactSuccess success = ExactOrDie(plan);
  // Sums of positive terms, a few dozen roundings each: 1e-13 relative is ample.
  EXPECT_NEAR(success.mean, 0.023680012454312118898, 1e-13 * 0.0237);
  EXPECT_NEAR(success.second_moment, 0.0028616494816655424374, 1e-13 * 0.00286);
  EXPECT_NEAR(std::sqrt(success.variance()), 0.047967765132734351485, 1e-12);
}

TEST(PlanExactLimits, WorkBudgetFallsBack) {
  PlanMaker maker;
  const PlanNodeId body =
      maker.Seq({maker.Leaf(maker.Var(2, 3)), maker.Leaf(maker.Var(1, 1))});
  const Plan& plan = maker.Root(maker.Retry(10, maker.Retry(10, body)));
  Result<ExactSuccess> result = ComputeExactSuccess(plan, ExactOptions{.max_work = 100});
  ASSERT_TRUE(result.has_value());
  EXPECT_FALSE(result->exact);
  EXPECT_THAT(result->reason, HasSubstr("max_work"));
}

TEST(PlanExactLimits, TooDeepIsAnError) {
  PlanMaker maker;
  PlanNodeId node = maker.Leaf(maker.Var(2, 3));
  for (int i = 0; i < 300; ++i) node = maker.Seq({node});
  Result<ExactSuccess> result = ComputeExactSuccess(maker.Root(node));
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().code, ErrorCode::kLimitExceeded);
  EXPECT_THAT(result.error().message, HasSubstr("max_depth = 256"));
  EXPECT_THAT(result.error().message, HasSubstr("301 nodes deep"));
}

TEST(PlanExactLimits, TooLargeIsAnError) {
  PlanMaker maker;
  std::vector<PlanNodeId> leaves;
  for (int i = 0; i < 20; ++i) leaves.push_back(maker.Leaf(maker.Var(2, 3)));
  Result<ExactSuccess> result =
      ComputeExactSuccess(maker.Root(maker.Seq(leaves)), ExactOptions{.max_nodes = 10});
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().code, ErrorCode::kLimitExceeded);
  EXPECT_THAT(result.error().message, HasSubstr("max_nodes"));
  EXPECT_THAT(result.error().message, HasSubstr("21 nodes"));
}

TEST(PlanExactLimits, InvalidPlanErrorPassesThrough) {
  PlanMaker maker;
  Result<ExactSuccess> result =
      ComputeExactSuccess(maker.Root(maker.Retry(0, maker.Leaf(maker.Var(2, 3)))));
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(result.error().message, HasSubstr("retry attempts 0"));
  Plan empty;
  EXPECT_FALSE(ComputeExactSuccess(empty).has_value());
}

TEST(PlanExactLimits, LeafChildrenAreCheckedWhereTheyAreTakenInline) {
  // Plan::Validate and the size check take a leaf child without a frame of its own; the
  // errors still name the leaf, and leaves still count as occurrences and as depth.
  {
    PlanMaker maker;
    const int a = maker.Var(2, 3);
    const PlanNodeId bad = maker.Leaf(7);  // no such variable
    Result<ExactSuccess> result =
        ComputeExactSuccess(maker.Root(maker.Seq({maker.Leaf(a), bad, maker.Leaf(a)})));
    ASSERT_FALSE(result.has_value());
    EXPECT_THAT(result.error().message,
                HasSubstr("plan node " + std::to_string(bad) + ": a leaf without"));
  }
  {
    PlanMaker maker;
    const int a = maker.Var(2, 3);
    const PlanNodeId leaf = maker.Leaf(a);
    const PlanNodeId parent = maker.Leaf(a);
    maker.plan.nodes[parent].children = {leaf};
    Result<ExactSuccess> result =
        ComputeExactSuccess(maker.Root(maker.Retry(2, maker.Seq({leaf, parent}))));
    ASSERT_FALSE(result.has_value());
    EXPECT_THAT(result.error().message,
                HasSubstr("plan node " + std::to_string(parent) + ": a leaf with"));
  }
  {
    PlanMaker maker;  // one shared leaf, five uses: six occurrences with the root
    const PlanNodeId leaf = maker.Leaf(maker.Var(2, 3));
    const Plan& plan = maker.Root(maker.Seq({leaf, leaf, leaf, leaf, leaf}));
    EXPECT_NEAR(ExactOrDie(plan, ExactOptions{.max_nodes = 6}).mean, Moment(2, 3, 5),
                1e-15);
    Result<ExactSuccess> result = ComputeExactSuccess(plan, ExactOptions{.max_nodes = 5});
    ASSERT_FALSE(result.has_value());
    EXPECT_EQ(result.error().code, ErrorCode::kLimitExceeded);
  }
  {
    PlanMaker maker;  // three deep, the leaf included
    const Plan& plan = maker.Root(maker.Seq({maker.Seq({maker.Leaf(maker.Var(2, 3))})}));
    EXPECT_TRUE(ComputeExactSuccess(plan, ExactOptions{.max_depth = 3}).has_value());
    Result<ExactSuccess> result = ComputeExactSuccess(plan, ExactOptions{.max_depth = 2});
    ASSERT_FALSE(result.has_value());
    EXPECT_THAT(result.error().message, HasSubstr("3 nodes deep"));
  }
}

TEST(PlanExactLimits, InvalidOptionsAreAnError) {
  PlanMaker maker;
  const Plan& plan = maker.Root(maker.Leaf(maker.Var(2, 3)));
  Result<ExactSuccess> result = ComputeExactSuccess(plan, ExactOptions{.max_terms = 0});
  ASSERT_FALSE(result.has_value());
  EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument);
  EXPECT_FALSE(ExactOptions{.max_depth = 0}.Validate().has_value());
  EXPECT_TRUE(ExactOptions{}.Validate().has_value());
}

// ---- A pinned variable. ----

TEST(PlanExactWith, PinningOneStepToCertainSuccessLeavesTheOther) {
  PlanMaker maker;
  const int a = maker.Var(2, 3);
  const int b = maker.Var(4, 1);
  const Plan& plan = maker.Root(maker.Seq({maker.Leaf(a), maker.Leaf(b)}));
  Result<ExactSuccess> pinned = ComputeExactSuccessWith(plan, a, 1.0);
  ASSERT_TRUE(pinned.has_value()) << pinned.error().message;
  ASSERT_TRUE(pinned->exact);
  EXPECT_NEAR(pinned->mean, 0.8, 1e-15);
  EXPECT_NEAR(pinned->second_moment, Moment(4, 1, 2), 1e-15);
  Result<ExactSuccess> never = ComputeExactSuccessWith(plan, b, 0.0);
  ASSERT_TRUE(never.has_value());
  EXPECT_EQ(never->mean, 0.0);
}

TEST(PlanExactWith, PinnedRetryIsAPointMass) {
  PlanMaker maker;
  const int a = maker.Var(2, 3);
  const Plan& plan =
      maker.Root(maker.Seq({maker.Retry(3, maker.Leaf(a)), maker.Leaf(a)}));
  Result<ExactSuccess> pinned = ComputeExactSuccessWith(plan, a, 0.5);
  ASSERT_TRUE(pinned.has_value());
  EXPECT_NEAR(pinned->mean, 0.875 * 0.5, 1e-15);
  EXPECT_NEAR(pinned->variance(), 0.0, 1e-15);
}

TEST(PlanExactWith, BadVariableOrProbabilityIsAnError) {
  PlanMaker maker;
  const Plan& plan = maker.Root(maker.Leaf(maker.Var(2, 3)));
  EXPECT_EQ(ComputeExactSuccessWith(plan, 1, 1.0).error().code,
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(ComputeExactSuccessWith(plan, -1, 1.0).error().code,
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(ComputeExactSuccessWith(plan, 0, 1.5).error().code,
            ErrorCode::kInvalidArgument);
  EXPECT_EQ(ComputeExactSuccessWith(plan, 0, NAN).error().code,
            ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace selfassess
