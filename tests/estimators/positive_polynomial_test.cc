// The positive-polynomial arithmetic of the exact plan engine, at its edge cases.
#include "estimators/positive_polynomial.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace selfassess::internal
