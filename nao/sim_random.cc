#include "nao/sim_random.h"

#include <bit>
#include <cmath>
#include <numbers>

#include "model/error.h"
#include "plans/random.h"  // SplitMix64, XoshiroAdvance

namespace selfassess {

SimRandom::SimRandom(std::uint64_t seed) {
  for (std::uint64_t& word : state_) word = SplitMix64(seed);
}

std::uint64_t SimRandom::Next() {
  const std::uint64_t result = std::rotl(state_[1] * 5, 7) * 9;  // the ** scrambler
  XoshiroAdvance(state_);
  return result;
}

double SimRandom::Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

bool SimRandom::Bernoulli(double p) {
  SELFASSESS_CHECK(p >= 0.0 && p <= 1.0);
  return Uniform() < p;
}

double SimRandom::Normal() {
  const double u1 = 1.0 - Uniform();  // (0, 1]: log(u1) is finite
  const double u2 = Uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace selfassess
