#include "plans/random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/gamma.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>
#include <cmath>
#include <concepts>
#include <random>
#include <set>
#include <vector>

namespace selfassess {
namespace {

// Statistical checks use fixed seeds and a tolerance of kSe standard errors of the
// statistic, the SE derived from the distribution's own moments (stated per test). At
// 4.5 SE a correct generator fails a two-sided check with probability 7e-6.
constexpr double kSe = 4.5;

// Sample moments about the origin and the centre.
struct Moments {
  double mean = 0.0;
  double variance = 0.0;
};
template <typename Draw>
Moments SampleMoments(int n, Draw draw) {
  double sum = 0.0;
  double sum_squares = 0.0;
  std::vector<double> values(static_cast<std::size_t>(n));
  for (double& value : values) {
    value = draw();
    sum += value;
  }
  const double mean = sum / n;
  for (double value : values) sum_squares += (value - mean) * (value - mean);
  return {mean, sum_squares / (n - 1)};
}

TEST(Xoshiro256PlusPlus, MatchesTheReferenceImplementation) {
  // Outputs of Vigna's xoshiro256plusplus.c from the state {1, 2, 3, 4}.
  Xoshiro256PlusPlus rng = Xoshiro256PlusPlus::FromState({1, 2, 3, 4});
  EXPECT_EQ(rng.Next(), 0x0000000002800001ULL);
  EXPECT_EQ(rng.Next(), 0x0000000003800067ULL);
  EXPECT_EQ(rng.Next(), 0x000cc00003800067ULL);
  rng.Jump();
  const std::array<uint64_t, 4> jumped = {0x7e1e036bd21bbb15ULL, 0xa6a66958e55e55d7ULL,
                                          0x08c0e77620152656ULL, 0x6ab91677d39e88d4ULL};
  EXPECT_EQ(rng.state(), jumped);
  EXPECT_EQ(rng.Next(), 0x6ff0e08dc71026a1ULL);
}

TEST(Xoshiro256PlusPlus, SeedsThroughSplitMix64) {
  uint64_t state = 0;
  EXPECT_EQ(SplitMix64(state), 0xe220a8397b1dcdafULL);  // the reference's first output
  EXPECT_EQ(SplitMix64(state), 0x6e789e6aa1b965f4ULL);
  Xoshiro256PlusPlus rng(42);
  EXPECT_EQ(rng.Next(), 0xd0764d4f4476689fULL);
  EXPECT_EQ(rng.Next(), 0x519e4174576f3791ULL);
  EXPECT_EQ(Xoshiro256PlusPlus(7), Xoshiro256PlusPlus(7));
  EXPECT_NE(Xoshiro256PlusPlus(7), Xoshiro256PlusPlus(8));
  static_assert(std::uniform_random_bit_generator<Xoshiro256PlusPlus>);
}

TEST(Xoshiro256PlusPlus, JumpsAreDistinctAndDeterministic) {
  Xoshiro256PlusPlus a(5);
  Xoshiro256PlusPlus b(5);
  a.Jump();
  b.Jump();
  EXPECT_EQ(a, b);
  b.LongJump();
  EXPECT_NE(a, b);
  EXPECT_NE(a, Xoshiro256PlusPlus(5));
}

TEST(RandomUniform, MeanVarianceAndRange) {
  // U[0,1): mean 1/2 with SE sqrt(1/12 / n); variance 1/12 with SE
  // sqrt((mu4 - sigma^4) / n), mu4 = 1/80, sigma^4 = 1/144.
  constexpr int n = 1000000;
  Xoshiro256PlusPlus rng(11);
  double low = 1.0;
  double high = 0.0;
  const Moments m = SampleMoments(n, [&] {
    const double u = rng.Uniform();
    low = std::min(low, u);
    high = std::max(high, u);
    return u;
  });
  EXPECT_NEAR(m.mean, 0.5, kSe * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(m.variance, 1.0 / 12.0, kSe * std::sqrt((1.0 / 80.0 - 1.0 / 144.0) / n));
  EXPECT_GE(low, 0.0);
  EXPECT_LT(high, 1.0);
  EXPECT_LT(low, 1e-5);  // 1e6 draws get this close to the ends (P(miss) = e^-10)
  EXPECT_GT(high, 1.0 - 1e-5);
  for (int i = 0; i < 1000; ++i) {
    const double open = rng.OpenUniform();
    EXPECT_GT(open, 0.0);
    EXPECT_LT(open, 1.0);
  }
}

TEST(RandomNormal, MeanVarianceKurtosisAndTail) {
  // N(0,1): mean SE 1/sqrt(n); E[z^2] = 1 with SE sqrt(2/n); E[z^4] = 3 with SE
  // sqrt((E z^8 - 9) / n) = sqrt(96 / n); P(z > 3) = 0.0013499 (beyond the ziggurat's
  // base, so the tail path is exercised) with the binomial SE.
  constexpr int n = 2000000;
  Xoshiro256PlusPlus rng(12);
  double sum = 0.0;
  double sum2 = 0.0;
  double sum4 = 0.0;
  int beyond_three = 0;
  int beyond_tail_start = 0;
  for (int i = 0; i < n; ++i) {
    const double z = StandardNormal(rng);
    sum += z;
    sum2 += z * z;
    sum4 += z * z * z * z;
    beyond_three += z > 3.0;
    beyond_tail_start += std::fabs(z) > 3.6541528853610088;
  }
  EXPECT_NEAR(sum / n, 0.0, kSe / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 1.0, kSe * std::sqrt(2.0 / n));
  EXPECT_NEAR(sum4 / n, 3.0, kSe * std::sqrt(96.0 / n));
  const boost::math::normal_distribution<double> normal;
  const double p3 = boost::math::cdf(boost::math::complement(normal, 3.0));
  EXPECT_NEAR(static_cast<double>(beyond_three) / n, p3,
              kSe * std::sqrt(p3 * (1 - p3) / n));
  const double pr =
      2.0 * boost::math::cdf(boost::math::complement(normal, 3.6541528853610088));
  EXPECT_NEAR(static_cast<double>(beyond_tail_start) / n, pr,
              kSe * std::sqrt(pr * (1 - pr) / n));
  // The table closes: the top layer has the common area V.
  const auto& table = internal::NormalZiggurat();
  EXPECT_NEAR(table.x[255] * (1.0 - table.density[255]), 4.92867323399e-3, 1e-9);
}

// Pearson's chi-square statistic of `n` draws in `bins` bins equiprobable under the
// reference distribution whose quantile function the caller gives.
template <typename Draw, typename Quantile>
double ChiSquare(int n, int bins, Draw draw, Quantile quantile) {
  std::vector<double> edges;
  for (int k = 1; k < bins; ++k) edges.push_back(quantile(static_cast<double>(k) / bins));
  std::vector<int> counts(static_cast<std::size_t>(bins), 0);
  for (int i = 0; i < n; ++i) {
    const double x = draw();
    ++counts[std::upper_bound(edges.begin(), edges.end(), x) - edges.begin()];
  }
  const double expected = static_cast<double>(n) / bins;
  double chi2 = 0.0;
  for (int count : counts) chi2 += (count - expected) * (count - expected) / expected;
  return chi2;
}

TEST(RandomNormal, ChiSquareAgainstTheNormalCdf) {
  // 100 equiprobable bins, 99 degrees of freedom; reject above the 0.999 quantile of
  // chi-square(99) (a correct generator fails with probability 0.001).
  Xoshiro256PlusPlus rng(13);
  const boost::math::normal_distribution<double> normal;
  const double chi2 = ChiSquare(
      400000, 100, [&] { return StandardNormal(rng); },
      [&](double p) { return boost::math::quantile(normal, p); });
  EXPECT_LT(chi2, boost::math::quantile(boost::math::chi_squared_distribution<double>(99),
                                        0.999));
}

TEST(RandomExponential, MomentsAndChiSquare) {
  // Exp(1): mean 1 with SE 1/sqrt(n); E[x^2] = 2 with SE sqrt((24 - 4) / n); P(x > 7.7,
  // the ziggurat's tail) = e^-7.7 with the binomial SE; then a chi-square over 100
  // equiprobable bins against the exponential CDF (reject above the 0.999 quantile).
  constexpr int n = 2000000;
  Xoshiro256PlusPlus rng(22);
  double sum = 0.0;
  double sum2 = 0.0;
  int tail = 0;
  bool non_negative = true;
  for (int i = 0; i < n; ++i) {
    const double x = StandardExponential(rng);
    non_negative = non_negative && x >= 0.0;
    sum += x;
    sum2 += x * x;
    tail += x > 7.697117470131487;
  }
  EXPECT_TRUE(non_negative);
  EXPECT_NEAR(sum / n, 1.0, kSe / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, 2.0, kSe * std::sqrt(20.0 / n));
  const double p_tail = std::exp(-7.697117470131487);
  EXPECT_NEAR(static_cast<double>(tail) / n, p_tail, kSe * std::sqrt(p_tail / n));
  const double chi2 = ChiSquare(
      400000, 100, [&] { return StandardExponential(rng); },
      [](double p) { return -std::log1p(-p); });
  EXPECT_LT(chi2, boost::math::quantile(boost::math::chi_squared_distribution<double>(99),
                                        0.999));
  // The table closes: the top layer has the common area V.
  const auto& table = internal::ExponentialZiggurat();
  EXPECT_NEAR(table.x[255] * (1.0 - std::exp(-table.x[255])), 3.949659822581572e-3, 1e-9);
}

class RandomGammaTest : public testing::TestWithParam<double> {};

TEST_P(RandomGammaTest, MeanAndVariance) {
  // Gamma(a, 1): mean a, variance a. The sample mean has SE sqrt(a / n); the sample
  // variance has SE sqrt((mu4 - a^2) / n) with the central fourth moment
  // mu4 = 3 a^2 + 6 a, so sqrt((2 a^2 + 6 a) / n).
  const double a = GetParam();
  constexpr int n = 400000;
  Xoshiro256PlusPlus rng(14);
  const GammaDistribution gamma(a);
  bool all_non_negative = true;
  const Moments m = SampleMoments(n, [&] {
    const double x = gamma(rng);
    all_non_negative = all_non_negative && x >= 0.0;
    return x;
  });
  EXPECT_TRUE(all_non_negative);
  EXPECT_NEAR(m.mean, a, kSe * std::sqrt(a / n));
  EXPECT_NEAR(m.variance, a, kSe * std::sqrt((2 * a * a + 6 * a) / n));
}

INSTANTIATE_TEST_SUITE_P(Shapes, RandomGammaTest, testing::Values(0.3, 1.0, 2.5, 40.0));

TEST(RandomGamma, ChiSquareAgainstBoostCdf) {
  // Gamma(2) and the boosted Gamma(0.3), 50 bins equiprobable under Boost.Math's
  // gamma_distribution: reject above the 0.999 quantile of chi-square(49).
  const double critical =
      boost::math::quantile(boost::math::chi_squared_distribution<double>(49), 0.999);
  for (double shape : {2.0, 0.3}) {
    Xoshiro256PlusPlus rng(15);
    const GammaDistribution gamma(shape);
    const boost::math::gamma_distribution<double> reference(shape, 1.0);
    const double chi2 = ChiSquare(
        200000, 50, [&] { return gamma(rng); },
        [&](double p) { return boost::math::quantile(reference, p); });
    EXPECT_LT(chi2, critical) << "shape " << shape;
  }
}

TEST(RandomGamma, LogSampleAgreesAndNeverUnderflows) {
  // E[log X] = digamma(a) for X ~ Gamma(a), Var[log X] = trigamma(a): for a = 0.3 the
  // SE of the mean log is sqrt(trigamma(0.3) / n) = sqrt(12.25 / n).
  constexpr int n = 200000;
  Xoshiro256PlusPlus rng(16);
  const GammaDistribution gamma(0.3);
  const Moments m = SampleMoments(n, [&] { return gamma.LogSample(rng); });
  EXPECT_NEAR(m.mean, boost::math::digamma(0.3),
              kSe * std::sqrt(boost::math::trigamma(0.3) / n));
  // A tiny shape: the variate underflows to 0 but its log stays finite.
  const GammaDistribution tiny(1e-3);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_TRUE(std::isfinite(tiny.LogSample(rng)));
    EXPECT_GE(tiny(rng), 0.0);
  }
  EXPECT_NEAR(Gamma(rng, 1e6), 1e6, kSe * 1e3);  // one draw: sd sqrt(a) = 1e3
}

TEST(RandomBeta, MeansMatchAcrossShapes) {
  // Beta(a, b): mean a / (a + b), SE sqrt(a b / ((a + b)^2 (a + b + 1)) / n). The
  // shapes cover every method: gamma ratio, boosted gammas, the log domain (a shape
  // below 0.1), products of powers of uniforms for a small integer shape (b or a = 1,
  // 2, 3; both small: the smaller taken; 4 is beyond kMaxPowerFactors), the uniform.
  constexpr int n = 200000;
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{{2.0, 3.0},
                                                                   {0.5, 0.5},
                                                                   {0.05, 0.2},
                                                                   {1e6, 1.0},
                                                                   {1.0, 1.0},
                                                                   {4.5, 0.5},
                                                                   {9.0, 1.0},
                                                                   {1.0, 3.0},
                                                                   {0.05, 1.0},
                                                                   {1.0, 0.05},
                                                                   {12.0, 2.0},
                                                                   {6.5, 3.0},
                                                                   {3.0, 7.0},
                                                                   {2.0, 0.3},
                                                                   {3.0, 2.0},
                                                                   {5.0, 4.0},
                                                                   {2e4, 3.0}}) {
    Xoshiro256PlusPlus rng(17);
    const BetaDistribution beta(a, b);
    bool in_range = true;
    const Moments m = SampleMoments(n, [&] {
      const double x = beta(rng);
      in_range = in_range && x >= 0.0 && x <= 1.0;
      return x;
    });
    const double mean = a / (a + b);
    const double variance = a * b / ((a + b) * (a + b) * (a + b + 1));
    EXPECT_TRUE(in_range) << a << ", " << b;
    EXPECT_NEAR(m.mean, mean, kSe * std::sqrt(variance / n)) << a << ", " << b;
    // The variance too: SE <= sqrt(mu4 / n) <= sqrt(variance / n) for values in [0, 1].
    EXPECT_NEAR(m.variance, variance, kSe * std::sqrt(variance / n)) << a << ", " << b;
  }
}

TEST(RandomBeta, ChiSquareAgainstBoostCdf) {
  // One shape per method, 50 bins equiprobable under Boost.Math's beta_distribution:
  // reject above the 0.999 quantile of chi-square(49).
  const double critical =
      boost::math::quantile(boost::math::chi_squared_distribution<double>(49), 0.999);
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{{2.5, 3.5},
                                                                   {9.5, 0.5},
                                                                   {0.05, 0.3},
                                                                   {9.0, 1.0},
                                                                   {1.0, 3.0},
                                                                   {12.0, 2.0},
                                                                   {6.5, 3.0},
                                                                   {3.0, 7.0},
                                                                   {0.4, 2.0},
                                                                   {2.0, 2.0}}) {
    Xoshiro256PlusPlus rng(19);
    const BetaDistribution beta(a, b);
    const boost::math::beta_distribution<double> reference(a, b);
    const double chi2 = ChiSquare(
        100000, 50, [&] { return beta(rng); },
        [&](double p) { return boost::math::quantile(reference, p); });
    EXPECT_LT(chi2, critical) << a << ", " << b;
  }
}

TEST(RandomBeta, TinyShapesNeverGiveNaN) {
  // Beta(0.001, 0.001): both gammas underflow to 0 in the direct form (0/0 = NaN).
  Xoshiro256PlusPlus rng(18);
  int near_one = 0;
  constexpr int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double x = Beta(rng, 1e-3, 1e-3);
    ASSERT_TRUE(x >= 0.0 && x <= 1.0) << x;
    near_one += x > 0.5;
  }
  // Symmetric: P(x > 1/2) = 1/2, binomial SE.
  EXPECT_NEAR(static_cast<double>(near_one) / n, 0.5, kSe * std::sqrt(0.25 / n));
}

TEST(RandomTruncatedNormal, MeanIsTheInverseMillsRatio) {
  // Z | Z > z0 has mean lambda = phi(z0) / Q(z0) and variance 1 + z0 lambda - lambda^2;
  // SE = sd / sqrt(n). z0 = 40 (Q underflows: the exponential rejection) uses the
  // asymptotic lambda = z0 + 1/z0 - 2/z0^3 and variance 1/z0^2 (relative error 1e-6).
  constexpr int n = 100000;
  const boost::math::normal_distribution<double> normal;
  for (double z0 : {-1.0, 0.5, 3.0, 8.0, 40.0}) {
    Xoshiro256PlusPlus rng(20);
    double lambda = z0 + 1 / z0 - 2 / (z0 * z0 * z0);
    double variance = 1 / (z0 * z0);
    if (z0 < 30) {
      lambda = boost::math::pdf(normal, z0) /
               boost::math::cdf(boost::math::complement(normal, z0));
      variance = 1 + z0 * lambda - lambda * lambda;
    }
    bool above = true;
    const Moments m = SampleMoments(n, [&] {
      const double z = TruncatedStandardNormalAbove(rng, z0);
      above = above && z >= z0;
      return z;
    });
    EXPECT_TRUE(above) << z0;
    EXPECT_NEAR(m.mean, lambda, kSe * std::sqrt(variance / n)) << z0;
  }
}

TEST(RandomFastExp, AgreesWithStdExp) {
  // Relative error within 1e-15 (a few ulp of 2.2e-16) wherever the result is a normal
  // double, |x| up to 708 and the overflow edge (the range beyond 700 is computed as
  // exp(x -+ 700) e^+-700); 2e-15 more for the second rounding there.
  Xoshiro256PlusPlus rng(21);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = (rng.Uniform() * 2 - 1) * (i % 3 == 0   ? 708.0
                                                : i % 3 == 1 ? 3.0
                                                             : 709.7);
    if (x < -708.0) continue;  // subnormal results: fewer bits, checked below
    worst = std::max(worst, std::fabs(internal::FastExp(x) / std::exp(x) - 1));
  }
  EXPECT_LT(worst, 3e-15);
  EXPECT_EQ(internal::FastExp(0.0), 1.0);
  EXPECT_EQ(internal::FastExp(709.9), HUGE_VAL);
  EXPECT_EQ(internal::FastExp(800.0), HUGE_VAL);
  EXPECT_EQ(internal::FastExp(HUGE_VAL), HUGE_VAL);
  EXPECT_EQ(internal::FastExp(-746.0), 0.0);
  EXPECT_EQ(internal::FastExp(-800.0), 0.0);
  EXPECT_EQ(internal::FastExp(-HUGE_VAL), 0.0);
  EXPECT_TRUE(std::isnan(internal::FastExp(std::nan(""))));
  // Subnormal results, within a few of their ulps (4.9e-324) of std::exp.
  for (double x : {-709.0, -720.0, -740.0, -745.0}) {
    EXPECT_NEAR(internal::FastExp(x), std::exp(x), 4 * 4.9e-324 + 1e-15 * std::exp(x))
        << x;
  }
}

TEST(RandomOneMinusExpNegative, AgreesWithExpm1) {
  // 1 - e^-s to a relative error within 2e-14 (the bound written at the function) over
  // many decades of s, the series branch (s < 1/16) and the FastExp branch both.
  Xoshiro256PlusPlus rng(22);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double s = std::exp((rng.Uniform() * 2 - 1) * 25.0);  // e^-25 .. e^25
    const double expected = -std::expm1(-s);
    worst = std::max(worst, std::fabs(internal::OneMinusExpNegative(s) / expected - 1));
  }
  EXPECT_LT(worst, 2e-14);
  EXPECT_EQ(internal::OneMinusExpNegative(0.0), 0.0);
  EXPECT_EQ(internal::OneMinusExpNegative(HUGE_VAL), 1.0);
  EXPECT_EQ(internal::OneMinusExpNegative(1e-300), 1e-300);
  EXPECT_TRUE(std::isnan(internal::OneMinusExpNegative(std::nan(""))));
}

TEST(RandomFastLog, AgreesWithStdLog) {
  // Absolute error within 1e-15 (1 + |log x|) over uniforms (the variates' use), over
  // the whole exponent range and over subnormals (scaled by 2^54 first); the edge
  // values of std::log for zero, negatives, infinity and NaN.
  Xoshiro256PlusPlus rng(23);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = i % 3 == 0   ? rng.OpenUniform()
                     : i % 3 == 1 ? std::exp((rng.Uniform() * 2 - 1) * 700)
                                  : rng.OpenUniform() * 0x1p-1022;  // subnormal
    if (x == 0.0) continue;
    worst = std::max(worst, std::fabs(internal::FastLog(x) - std::log(x)) /
                                (1.0 + std::fabs(std::log(x))));
  }
  EXPECT_LT(worst, 1e-15);
  EXPECT_NEAR(internal::FastLog(1.0), 0.0, 1e-16);
  EXPECT_EQ(internal::FastLog(0.0), -HUGE_VAL);
  EXPECT_TRUE(std::isnan(internal::FastLog(-1.0)));
  EXPECT_EQ(internal::FastLog(HUGE_VAL), HUGE_VAL);
  EXPECT_TRUE(std::isnan(internal::FastLog(-HUGE_VAL)));
  EXPECT_TRUE(std::isnan(internal::FastLog(std::nan(""))));
  EXPECT_NEAR(internal::FastLog(4.9e-324), std::log(4.9e-324), 1e-12);
}

TEST(RandomStreamFor, StreamsDifferAndAreReproducible) {
  std::set<uint64_t> first_outputs;
  for (uint64_t block = 0; block < 10000; ++block) {
    Xoshiro256PlusPlus stream = StreamFor(99, block);
    EXPECT_EQ(stream, StreamFor(99, block));
    first_outputs.insert(stream.Next());
  }
  EXPECT_EQ(first_outputs.size(), 10000u);  // 64-bit collisions: chance 3e-12
  EXPECT_NE(StreamFor(99, 0), StreamFor(100, 0));
  EXPECT_NE(StreamFor(99, 1), StreamFor(100, 0));
  Xoshiro256PlusPlus a = StreamFor(99, 3);
  Xoshiro256PlusPlus b = StreamFor(99, 3);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.Next(), b.Next());
}

TEST(RandomStreamFor, NeighbouringStreamsAreUncorrelated) {
  // Pairs (U from block b, U from block b + 1) at the same position: E[U V] = 1/4 if
  // independent, Var[U V] = 1/9 - 1/16 = 7/144.
  constexpr int per_block = 1000;
  constexpr int blocks = 400;
  double sum = 0.0;
  for (uint64_t block = 0; block < blocks; ++block) {
    Xoshiro256PlusPlus a = StreamFor(7, block);
    Xoshiro256PlusPlus b = StreamFor(7, block + 1);
    for (int i = 0; i < per_block; ++i) sum += a.Uniform() * b.Uniform();
  }
  constexpr double n = static_cast<double>(per_block) * blocks;
  EXPECT_NEAR(sum / n, 0.25, kSe * std::sqrt(7.0 / 144.0 / n));
}

}  // namespace
}  // namespace selfassess
