#include "nao/sim_random.h"

#include <gtest/gtest.h>

#include <cmath>

namespace selfassess {
namespace {

TEST(SimRandom, SameSeedSameSequence) {
  SimRandom a(42);
  SimRandom b(42);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.Next(), b.Next());
  SimRandom c(43);
  SimRandom d(42);
  int equal = 0;
  for (int i = 0; i < 100; ++i) equal += c.Next() == d.Next();
  EXPECT_EQ(equal, 0);
}

TEST(SimRandom, SeedZeroIsWellMixed) {
  SimRandom random(0);
  EXPECT_NE(random.Next(), 0u);
}

// Moments of 100,000 draws: the standard error of a uniform mean is
// sqrt(1/12 / n) = 0.0009 and of a normal mean 0.0032; 5 standard errors allowed.
TEST(SimRandom, UniformAndNormalMoments) {
  SimRandom random(7);
  constexpr int kDraws = 100000;
  double uniform_sum = 0.0;
  double normal_sum = 0.0;
  double normal_squares = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double u = random.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    uniform_sum += u;
    const double z = random.Normal();
    ASSERT_TRUE(std::isfinite(z));
    normal_sum += z;
    normal_squares += z * z;
  }
  EXPECT_NEAR(uniform_sum / kDraws, 0.5, 5 * 0.0009);
  EXPECT_NEAR(normal_sum / kDraws, 0.0, 5 * 0.0032);
  // sd of the sample second moment: sqrt(2 / n) = 0.0045.
  EXPECT_NEAR(normal_squares / kDraws, 1.0, 5 * 0.0045);
}

TEST(SimRandom, BernoulliExtremes) {
  SimRandom random(3);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_FALSE(random.Bernoulli(0.0));
    EXPECT_TRUE(random.Bernoulli(1.0));
  }
}

}  // namespace
}  // namespace selfassess
