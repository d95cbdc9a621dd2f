#include "plans/random.h"

#include <algorithm>
#include <boost/math/special_functions/erf.hpp>

#include "model/error.h"

namespace selfassess {
namespace {

// The reference jump polynomials of xoshiro256 (https://prng.di.unimi.it).
constexpr std::array<uint64_t, 4> kJump = {0x180ec6d33cfd0abaULL, 0xd5a61266f0c9392cULL,
                                           0xa9582618e03fc9aaULL, 0x39abdc4529b1661cULL};
constexpr std::array<uint64_t, 4> kLongJump = {
    0x76e15d3efefdcbbfULL, 0xc5004e441c522fb3ULL, 0x77710069854ee241ULL,
    0x39109bb02acbe635ULL};
constexpr uint64_t kGolden = 0x9e3779b97f4a7c15ULL;

}  // namespace

Xoshiro256PlusPlus::Xoshiro256PlusPlus(uint64_t seed) {
  for (uint64_t& word : state_) word = SplitMix64(seed);
}

Xoshiro256PlusPlus Xoshiro256PlusPlus::FromState(const std::array<uint64_t, 4>& state) {
  SELFASSESS_CHECK(state[0] != 0 || state[1] != 0 || state[2] != 0 || state[3] != 0);
  Xoshiro256PlusPlus rng;
  rng.state_ = state;
  return rng;
}

void Xoshiro256PlusPlus::ApplyJump(const std::array<uint64_t, 4>& polynomial) {
  std::array<uint64_t, 4> jumped = {0, 0, 0, 0};
  for (uint64_t word : polynomial) {
    for (int bit = 0; bit < 64; ++bit) {
      if (word & (uint64_t{1} << bit)) {
        for (int i = 0; i < 4; ++i) jumped[i] ^= state_[i];
      }
      Next();
    }
  }
  state_ = jumped;
}

void Xoshiro256PlusPlus::Jump() { ApplyJump(kJump); }
void Xoshiro256PlusPlus::LongJump() { ApplyJump(kLongJump); }

Xoshiro256PlusPlus StreamFor(uint64_t seed, uint64_t block) {
  uint64_t mixed_seed = seed;
  const uint64_t h = SplitMix64(mixed_seed);  // the mix of seed + g: a bijection of seed
  return Xoshiro256PlusPlus(h + 4 * block * kGolden);
}

namespace internal {

double StandardExponentialSlowPath(Xoshiro256PlusPlus& rng, double u, unsigned layer) {
  constexpr double kR = kExponentialTailStart;
  const ExponentialZigguratTable& table = ExponentialZiggurat();
  double offset = 0.0;  // R for every pass through the tail
  for (;;) {
    if (layer == 0) {
      offset += kR;  // beyond R: R + a fresh exponential
    } else {
      // A wedge: accept when a uniform height between f(x[i]) and f(x[i+1]) lies
      // below f(x) = e^-x.
      const double x = u * table.x[layer];
      const double f0 = FastExp(-table.x[layer]);
      const double f1 = FastExp(-table.x[layer + 1]);
      if (f0 + rng.Uniform() * (f1 - f0) < FastExp(-x)) return offset + x;
    }
    const uint64_t bits = rng.Next();
    u = static_cast<double>(bits >> 11) * 0x1.0p-53;
    layer = static_cast<unsigned>(bits & 0xFF);
    if (u < table.ratio[layer]) return offset + u * table.x[layer];
  }
}

double StandardNormalSlowPath(Xoshiro256PlusPlus& rng, double u, unsigned layer) {
  const NormalZigguratTable& table = NormalZiggurat();
  for (;;) {
    if (layer == 0) {
      // The tail beyond R (Marsaglia 1964): x = -log(U1) / R, accepted when
      // -2 log(U2) >= x^2; returns R + x on the side of u.
      double x;
      double y;
      do {
        x = std::log(rng.OpenUniform()) / kNormalTailStart;
        y = std::log(rng.OpenUniform());
      } while (-2.0 * y < x * x);
      return u < 0.0 ? x - kNormalTailStart : kNormalTailStart - x;
    }
    // A wedge of layer i: x is uniform on the layer's width; accept when a uniform
    // height between f(x[i]) and f(x[i+1]) lies below f(x).
    const double x = u * table.x[layer];
    const double f0 = table.density[layer];
    if (f0 + rng.Uniform() * (table.density[layer + 1] - f0) < FastExp(-0.5 * x * x))
      return x;
    // Rejected: a fresh try, the rectangle test first, as in StandardNormal.
    const uint64_t bits = rng.Next();
    u = static_cast<double>(static_cast<int64_t>(bits) >> 11) * 0x1.0p-52;
    layer = static_cast<unsigned>(bits & 0xFF);
    if (std::fabs(u) < table.ratio[layer]) return u * table.x[layer];
  }
}

}  // namespace internal

GammaDistribution::GammaDistribution(double shape) : shape_(shape) {
  SELFASSESS_CHECK(shape > 0.0 && std::isfinite(shape));
  boosted_ = shape < 1.0;
  exponential_ = shape == 1.0;
  const double a = boosted_ ? shape + 1.0 : shape;
  d_ = a - 1.0 / 3.0;
  c_ = 1.0 / std::sqrt(9.0 * d_);
  inverse_shape_ = 1.0 / shape;
}

BetaDistribution::BetaDistribution(double a, double b) : x_(a), y_(b) {
  const auto small_integer = [](double shape) {
    return shape == std::floor(shape) && shape <= kMaxPowerFactors;
  };
  if (a == 1.0 && b == 1.0) {
    method_ = Method::kUniform;
  } else if (small_integer(b) && (!small_integer(a) || b <= a)) {
    method_ = Method::kPowers;  // Beta(a, n)
    factors_ = static_cast<int>(b);
    for (int k = 0; k < factors_; ++k) inverse_[k] = 1.0 / (a + k);
  } else if (small_integer(a)) {
    method_ = Method::kOneMinusPowers;  // 1 - Beta(b, n)
    factors_ = static_cast<int>(a);
    for (int k = 0; k < factors_; ++k) inverse_[k] = 1.0 / (b + k);
  } else if (a < 0.1 || b < 0.1) {
    method_ = Method::kLogDomain;
  }
}

double TruncatedStandardNormalAbove(Xoshiro256PlusPlus& rng, double z0) {
  SELFASSESS_CHECK(!std::isnan(z0));
  using IgnoreOverflow = boost::math::policies::policy<
      boost::math::policies::overflow_error<boost::math::policies::ignore_error>>;
  const double tail = 0.5 * std::erfc(z0 / std::sqrt(2.0));
  if (tail > 1e-300) {
    const double u = tail * rng.OpenUniform();  // in (0, Q(z0))
    return std::max(z0,
                    std::sqrt(2.0) * boost::math::erfc_inv(2.0 * u, IgnoreOverflow()));
  }
  // Robert (1995), "Simulation of truncated normal variables": z0 + Exp(alpha) proposals
  // with the optimal rate alpha, accepted with probability exp(-(z - alpha)^2 / 2).
  const double alpha = 0.5 * (z0 + std::sqrt(z0 * z0 + 4.0));
  for (;;) {
    const double z = z0 - std::log(rng.OpenUniform()) / alpha;
    if (std::log(rng.OpenUniform()) <= -0.5 * (z - alpha) * (z - alpha)) return z;
  }
}

double Gamma(Xoshiro256PlusPlus& rng, double shape) {
  return GammaDistribution(shape)(rng);
}

double Beta(Xoshiro256PlusPlus& rng, double a, double b) {
  return BetaDistribution(a, b)(rng);
}

}  // namespace selfassess
