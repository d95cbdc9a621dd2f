// The positive-polynomial arithmetic of the exact plan engine, at its edge cases.
#include "plans/positive_polynomial.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace selfassess::internal {
namespace {

TEST(PositivePolynomial, GeometricOfAZeroThatListsVariablesIsY) {
  // x = 0 with variables listed but no terms (so no exponent rows): y sum_{j<3} x^j = y,
  // and x^3 = 0. The exponents of x must not be read (they do not exist; a debug or
  // sanitizer build flags the read).
  Poly zero;
  for (int v = 0; v < 12; ++v) zero.vars.push_back(v);
  PolyArithmetic arithmetic(1000, 100000);
  Poly out;
  Poly zero_to_n;
  ASSERT_TRUE(arithmetic.Geometric(zero, 3, Constant(2.0), out, &zero_to_n));
  ASSERT_EQ(out.terms(), 1u);
  EXPECT_DOUBLE_EQ(out.coefs[0], 2.0);
  for (Exponent e : out.exps) EXPECT_EQ(e, 0u);
  EXPECT_EQ(zero_to_n.terms(), 0u);
}

// sum_i coefs[i] p^(ups[i]) (1 - p)^(degree - ups[i]) in variable `var`: canonical.
Poly Bernstein(int var, Exponent degree, const std::vector<Exponent>& ups,
               const std::vector<double>& coefs) {
  Poly poly;
  poly.vars.push_back(var);
  for (std::size_t i = 0; i < ups.size(); ++i) {
    poly.exps.push_back(ups[i]);
    poly.exps.push_back(degree - ups[i]);
    poly.coefs.push_back(coefs[i]);
  }
  return poly;
}

// The coefficient of p^up in a one-variable polynomial (0 when absent).
double CoefficientOf(const Poly& poly, Exponent up) {
  for (std::size_t t = 0; t < poly.terms(); ++t)
    if (poly.exps[2 * t] == up) return poly.coefs[t];
  return 0.0;
}

TEST(PositivePolynomial, MultiplyUnivariateEqualsRepeatedMultiply) {
  // Random canonical polynomials in one variable, some terms missing: the dense
  // product of all equals the products formed one by one, coefficient by coefficient.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> coefficient(0.1, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Poly> factors;
    const int count = 2 + trial % 5;
    for (int f = 0; f < count; ++f) {
      const Exponent degree = 1 + (trial + f) % 4;
      std::vector<Exponent> ups;
      std::vector<double> coefs;
      for (Exponent up = 0; up <= degree; ++up) {
        if ((up + f) % 3 == 2) continue;  // a gap in the support
        ups.push_back(up);
        coefs.push_back(coefficient(rng));
      }
      factors.push_back(Bernstein(7, degree, ups, coefs));
    }
    std::vector<const Poly*> pointers;
    for (const Poly& factor : factors) pointers.push_back(&factor);
    ASSERT_TRUE(PolyArithmetic::CanMultiplyUnivariate(pointers));
    PolyArithmetic dense_arithmetic(1000, 100000), repeated_arithmetic(1000, 100000);
    Poly dense;
    ASSERT_TRUE(dense_arithmetic.MultiplyUnivariate(pointers, dense));
    Poly repeated = factors[0];
    for (int f = 1; f < count; ++f)
      ASSERT_TRUE(repeated_arithmetic.Multiply(repeated, factors[f], repeated));
    ASSERT_EQ(dense.terms(), repeated.terms()) << trial;
    ASSERT_EQ(dense.vars.size(), 1u);
    EXPECT_EQ(dense.vars[0], 7);
    const Exponent degree = dense.exps[0] + dense.exps[1];
    EXPECT_EQ(degree, repeated.exps[0] + repeated.exps[1]);
    for (Exponent up = 0; up <= degree; ++up) {
      EXPECT_NEAR(CoefficientOf(dense, up), CoefficientOf(repeated, up),
                  1e-13 * CoefficientOf(repeated, up))
          << trial << " " << up;
    }
  }
}

TEST(PositivePolynomial, MultiplyUnivariateRefusesWhatItCannotDo) {
  const Poly a = Bernstein(1, 2, {0, 1, 2}, {1, 1, 1});
  const Poly b = Bernstein(2, 2, {0, 2}, {1, 1});
  std::vector<const Poly*> two_variables = {&a, &b};
  EXPECT_FALSE(PolyArithmetic::CanMultiplyUnivariate(two_variables));
  Poly mixed_degrees = a;  // p^0 (1-p)^2 + p (1-p) + p^2 (1 - p): not canonical
  mixed_degrees.exps[5] = 1;
  std::vector<const Poly*> not_canonical = {&a, &mixed_degrees};
  EXPECT_FALSE(PolyArithmetic::CanMultiplyUnivariate(not_canonical));
  EXPECT_FALSE(PolyArithmetic::CanMultiplyUnivariate({}));
  // The limit on terms: a^3 has 7 terms, more than 5.
  std::vector<const Poly*> cubed = {&a, &a, &a};
  PolyArithmetic small(5, 100000);
  Poly out;
  EXPECT_FALSE(small.MultiplyUnivariate(cubed, out));
  EXPECT_EQ(small.failure(), PolyArithmetic::Failure::kTooManyTerms);
  // The budget of work, charged pair by pair (3 x 3 then 5 x 3).
  PolyArithmetic poor(1000, 20);
  EXPECT_FALSE(poor.MultiplyUnivariate(cubed, out));
  EXPECT_EQ(poor.failure(), PolyArithmetic::Failure::kTooMuchWork);
}

TEST(PositivePolynomial, HugeDegreeProductsSkipTheDenseConvolution) {
  // (p^D + (1-p)^D)^2 with D = 2^23: two sparse terms of a huge degree, beyond the
  // dense convolution's 2^22 (which would hold 2^24 + 1 coefficients): the hashed
  // builder's product has the three terms, p^2D + 2 p^D (1-p)^D + (1-p)^2D.
  constexpr Exponent kDegree = Exponent{1} << 23;
  const Poly a = Bernstein(3, kDegree, {0, kDegree}, {1.0, 1.0});
  PolyArithmetic arithmetic(1000, 100000);
  Poly square;
  ASSERT_TRUE(arithmetic.Multiply(a, a, square));
  ASSERT_EQ(square.terms(), 3u);
  for (std::size_t t = 0; t < square.terms(); ++t)
    EXPECT_EQ(square.exps[2 * t] + square.exps[2 * t + 1], 2 * kDegree);
  // Over the variables' single column the exponents are p^up (1-p)^down.
  double middle = 0.0, ends = 0.0;
  for (std::size_t t = 0; t < square.terms(); ++t)
    (square.exps[2 * t] == kDegree ? middle : ends) += square.coefs[t];
  EXPECT_EQ(middle, 2.0);
  EXPECT_EQ(ends, 2.0);
}

TEST(PositivePolynomial, PlainMomentsAgreeWithTheScaledDomainOrStepAside) {
  // The plain-double fast path and the log (scaled) path give the same moments; near
  // underflow the fast path refuses and the log path still answers.
  const std::vector<BetaBernoulli> betas = {*BetaBernoulli::FromAlphaBeta(2.0, 3.0),
                                            *BetaBernoulli::FromAlphaBeta(5.0, 1.5)};
  PolyMoments moments(betas, -1, 0.0);
  Poly poly;  // 2 p0 (1 - p1)^2 + 3 p0^2 p1 + (1 - p0)
  poly.vars = {0, 1};
  poly.exps = {1, 0, 0, 2, 2, 0, 1, 0, 0, 1, 0, 0};
  poly.coefs = {2.0, 3.0, 1.0};
  double mean = 0.0, second = 0.0;
  ASSERT_TRUE(moments.PlainExpectation(poly, mean));
  ASSERT_TRUE(moments.PlainSquareExpectation(poly, second));
  // By hand: E[p0] = 2/5, E[p0^2] = 1/5, E[1 - p0] = 3/5; E[(1-p1)^2] = (1.5 * 2.5) /
  // (6.5 * 7.5), E[p1] = 5/6.5.
  const double expected = 2 * 0.4 * (1.5 * 2.5) / (6.5 * 7.5) + 3 * 0.2 * (5 / 6.5) + 0.6;
  EXPECT_NEAR(mean, expected, 1e-15);
  EXPECT_NEAR(std::log(mean), moments.LogExpectation(poly), 1e-14);
  PolyArithmetic arithmetic(1000, 100000);
  double log_second = 0.0;
  ASSERT_TRUE(moments.LogSquareExpectation(poly, arithmetic, log_second));
  EXPECT_NEAR(std::log(second), log_second, 1e-14);
  // p2^16 + p2^15 with p2 ~ Beta(1e-3, 1e12): exponents small enough for the fast
  // path, but E[p2^32] is about 1e-3 31! / 1e384 and the plain product underflows;
  // E[p2^16], about 1e-3 15! / 1e192 = 1e-183, is still above the floor.
  Poly tiny = Monomial(2, 16, 0);
  tiny.exps.push_back(15);
  tiny.exps.push_back(0);
  tiny.coefs.push_back(1.0);
  PolyMoments far({betas[0], betas[1], *BetaBernoulli::FromAlphaBeta(1e-3, 1e12)}, -1,
                  0.0);
  EXPECT_FALSE(far.PlainSquareExpectation(tiny, second));
  ASSERT_TRUE(far.PlainExpectation(tiny, mean));
  EXPECT_NEAR(std::log(mean), far.LogExpectation(tiny), 1e-12);
  ASSERT_TRUE(far.LogSquareExpectation(tiny, arithmetic, log_second));
  EXPECT_TRUE(std::isfinite(log_second));
  EXPECT_LT(log_second, std::log(1e-300));
  EXPECT_TRUE(std::isfinite(far.LogExpectation(tiny)));
}

TEST(PositivePolynomial, LonePowerMomentsMatchALongDoubleProduct) {
  // log E[p^up (1 - p)^down] is a product of ratios taken in chunks (numerators and
  // denominators apart): every chunk length and remainder, a strength so large that a
  // chunk is one factor, a tiny shape and ratios near 1e-150, against one ratio at a time
  // in long double (64-bit mantissa, errors ~1e-19 per step). The double result is good
  // to ~1e-16 per factor: 1e-15 (1 + up + down) bounds it with room to spare.
  const std::vector<BetaBernoulli> betas = {
      *BetaBernoulli::FromAlphaBeta(2.0, 3.0), *BetaBernoulli::FromAlphaBeta(0.3, 7.5),
      *BetaBernoulli::FromAlphaBeta(4e120, 3e120),
      *BetaBernoulli::FromAlphaBeta(1e-9, 2.0),
      *BetaBernoulli::FromAlphaBeta(1.0, 1e150)};  // ratios near 1e-150
  const PolyMoments moments(betas, -1, 0.0);
  const auto reference = [&](int var, Exponent up, Exponent down) {
    const long double a = betas[var].alpha(), b = betas[var].beta();
    long double log_moment = 0.0L, product = 1.0L;
    for (Exponent l = 0; l < up + down; ++l) {
      product *= l < up ? (a + l) / (a + b + l) : (b + (l - up)) / (a + b + l);
      if (product < 1e-300L) log_moment += std::log(product), product = 1.0L;
    }
    return static_cast<double>(log_moment + std::log(product));
  };
  for (int var = 0; var < 5; ++var) {
    for (Exponent up : {0u, 1u, 2u, 3u, 4u, 5u, 63u, 64u, 65u, 66u, 200u, 1000u}) {
      for (Exponent down : {0u, 1u, 4u, 7u, 129u, 1048u}) {
        const double expected = reference(var, up, down);
        EXPECT_NEAR(moments.LonePowerLog(var, up, down), expected,
                    1e-15 * (1 + up + down) * (1 + std::fabs(expected)))
            << "var " << var << ", up " << up << ", down " << down;
      }
    }
  }
}

}  // namespace
}  // namespace selfassess::internal
