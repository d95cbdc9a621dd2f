// Random variates for the Monte Carlo engines: the xoshiro256++ generator (Blackman &
// Vigna 2021), independent per-block streams derived from one seed, and standard normal,
// exponential, gamma, beta and truncated normal variates (with the inline exp and log
// they use). The hot paths are inline so that a sampler loop in another translation
// unit keeps the generator state in registers.
#ifndef SELFASSESS_PLANS_RANDOM_H_
#define SELFASSESS_PLANS_RANDOM_H_

#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

// The hot paths must inline into the caller's loop, so that the generator state stays in
// registers: a generator whose address escapes to an out-of-line call lives in memory.
#define SELFASSESS_HOT_INLINE [[gnu::always_inline]] inline

// The tables below are computed with <cmath>, which GCC evaluates in constant
// expressions (an extension) and clang does not: with clang (the fuzzing build, make
// fuzz) they are computed once at start-up instead, by libm (which may differ from
// GCC's correctly rounded constants in the last bit).
#if defined(__clang__)
#define SELFASSESS_MATH_CONSTEXPR inline
#define SELFASSESS_MATH_CONSTANT inline const
#else
#define SELFASSESS_MATH_CONSTEXPR constexpr
#define SELFASSESS_MATH_CONSTANT inline constexpr
#endif

namespace selfassess {

// One step of splitmix64 (Steele, Lea & Flood 2014; Vigna's reference code): advances
// `state` by the golden-ratio increment 0x9e3779b97f4a7c15 and returns the mixed value.
// The mix is a bijection of the 64-bit state, so distinct states give distinct outputs.
inline uint64_t SplitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The state transition of the xoshiro256 generators (Blackman & Vigna), which every
// scrambler (++ here, ** in the simulated robot's nao/sim_random.h) shares: a linear
// engine of period 2^256 - 1 over the four words.
SELFASSESS_HOT_INLINE void XoshiroAdvance(std::array<uint64_t, 4>& state) {
  const uint64_t t = state[1] << 17;
  state[2] ^= state[0];
  state[3] ^= state[1];
  state[1] ^= state[2];
  state[0] ^= state[3];
  state[2] ^= t;
  state[3] = std::rotl(state[3], 45);
}

// xoshiro256++ 1.0 (https://prng.di.unimi.it/xoshiro256plusplus.c): 256 bits of state,
// period 2^256 - 1, passes BigCrush and PractRand; all 64 output bits are usable (the
// "++" scrambler has no weak low bits, unlike xoshiro256+). Meets the C++
// UniformRandomBitGenerator requirements, so it also works with <random> and <algorithm>.
// A value type: copy it to fork a stream, compare with ==. Not thread-safe; give each
// thread its own generator (see StreamFor).
class Xoshiro256PlusPlus {
 public:
  using result_type = uint64_t;

  // Seeds the four state words with four successive splitmix64 outputs from `seed`, as
  // the reference code recommends (never the all-zero state).
  explicit Xoshiro256PlusPlus(uint64_t seed = 1);
  // A generator with exactly this state, for tests against the reference code.
  // REQUIRES: not all four words are zero.
  static Xoshiro256PlusPlus FromState(const std::array<uint64_t, 4>& state);

  // The next 64 random bits.
  SELFASSESS_HOT_INLINE result_type Next() {
    const uint64_t result = std::rotl(state_[0] + state_[3], 23) + state_[0];
    XoshiroAdvance(state_);
    return result;
  }
  result_type operator()() { return Next(); }
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  // Uniform on [0, 1): the top 53 bits times 2^-53 (every value a multiple of 2^-53).
  SELFASSESS_HOT_INLINE double Uniform() {
    return static_cast<double>(Next() >> 11) * 0x1.0p-53;
  }
  // Uniform on (0, 1): (top 53 bits + 1/2) times 2^-53; safe to take the log of.
  SELFASSESS_HOT_INLINE double OpenUniform() {
    return (static_cast<double>(Next() >> 11) + 0.5) * 0x1.0p-53;
  }

  // Advances the state by 2^128 steps (the reference jump polynomial): 2^128
  // non-overlapping subsequences of length 2^128. Costs about 256 Next() calls.
  void Jump();
  // Advances the state by 2^192 steps: 2^64 starting points of 2^64 Jump()s each.
  void LongJump();

  const std::array<uint64_t, 4>& state() const { return state_; }
  friend bool operator==(const Xoshiro256PlusPlus&, const Xoshiro256PlusPlus&) = default;

 private:
  void ApplyJump(const std::array<uint64_t, 4>& polynomial);

  std::array<uint64_t, 4> state_;
};

// The generator of block `block` of a run seeded with `seed`; the Monte Carlo engine
// gives block b of samples StreamFor(seed, b), so its result does not depend on which
// thread ran the block. Construction is O(1) (five splitmix64 mixes).
//
// Derivation (splitmix64 in counter mode): with h = Mix(seed) (the splitmix64 output
// for state `seed`, a bijection of the seed) and g = 0x9e3779b97f4a7c15, the four state
// words of block b are the splitmix64 outputs at counters h + (4b + i) g, i = 1..4, that
// is, the words Xoshiro256PlusPlus(h + 4 b g) would be seeded with.
// Independence: for one seed, the counters of all blocks b < 2^62 are distinct and the
// mix is a bijection, so every state word of every block is distinct (no two blocks
// start alike, and no word is repeated). Two different seeds share a block state only
// if Mix(seed') - Mix(seed) = 4 g (b - b') mod 2^64, about one chance in 2^62 / B per
// pair of seeds with B blocks. Streams started from distinct, well-mixed 256-bit states
// overlap within L draws each with probability at most B^2 L / 2^256 (Vigna's argument
// for randomly seeded xoshiro256 streams): about 2^-156 for B = L = 2^50. Jump() would
// give provably disjoint streams but costs O(b) jumps to reach block b.
Xoshiro256PlusPlus StreamFor(uint64_t seed, uint64_t block);

namespace internal {

// The tables below are computed at compile time (GCC evaluates <cmath>'s functions in
// constant expressions), so the samplers read them with no initialisation guard: a
// guard is a possible call in the middle of a hot loop, and every floating-point value
// live across a call must be spilled to memory, since no xmm register survives one.

// The 256-layer ziggurat of the standard normal density f(x) = exp(-x^2 / 2) (Marsaglia
// & Tsang 2000, "The ziggurat method for generating random variables": R =
// 3.6541528853610088, layer area V = 4.92867323399e-3), laid out as in Doornik (2005),
// "An improved ziggurat method to generate normal random samples": x[0] = V / f(R) is
// the base layer's width (the tail beyond R folded in), x[1] = R, x[256] = 0;
// ratio[i] = x[i + 1] / x[i]; density[i] = f(x[i]).
inline constexpr int kZigguratLayers = 256;
inline constexpr double kNormalTailStart = 3.6541528853610088;  // R
struct NormalZigguratTable {
  std::array<double, 257> x;
  std::array<double, 256> ratio;
  std::array<double, 257> density;
};
SELFASSESS_MATH_CONSTEXPR NormalZigguratTable MakeNormalZigguratTable() {
  constexpr double kLayerArea = 4.92867323399e-3;  // V
  NormalZigguratTable table{};
  double f = std::exp(-0.5 * kNormalTailStart * kNormalTailStart);
  table.x[0] = kLayerArea / f;
  table.x[1] = kNormalTailStart;
  table.x[kZigguratLayers] = 0.0;
  for (int i = 2; i < kZigguratLayers; ++i) {
    table.x[i] = std::sqrt(-2.0 * std::log(kLayerArea / table.x[i - 1] + f));
    f = std::exp(-0.5 * table.x[i] * table.x[i]);
  }
  for (int i = 0; i < kZigguratLayers; ++i) table.ratio[i] = table.x[i + 1] / table.x[i];
  for (int i = 0; i <= kZigguratLayers; ++i)
    table.density[i] = std::exp(-0.5 * table.x[i] * table.x[i]);
  return table;
}
SELFASSESS_MATH_CONSTANT NormalZigguratTable kNormalZiggurat = MakeNormalZigguratTable();
inline const NormalZigguratTable& NormalZiggurat() { return kNormalZiggurat; }
// The rare paths of StandardNormal (the tail beyond R and the wedges), for layer `layer`
// and the signed uniform u of the rejected first try. Loops until it accepts.
double StandardNormalSlowPath(Xoshiro256PlusPlus& rng, double u, unsigned layer);

// The 256-layer ziggurat of the exponential density e^-x (Marsaglia & Tsang 2000, "The
// ziggurat method for generating random variables", with R = 7.697117470131487 and
// V = 3.949659822581572e-3): the same layout as the normal table.
inline constexpr double kExponentialTailStart = 7.697117470131487;  // R
struct ExponentialZigguratTable {
  std::array<double, 257> x;
  std::array<double, 256> ratio;
};
SELFASSESS_MATH_CONSTEXPR ExponentialZigguratTable MakeExponentialZigguratTable() {
  constexpr double kLayerArea = 3.949659822581572e-3;  // V
  ExponentialZigguratTable table{};
  table.x[0] = kLayerArea / std::exp(-kExponentialTailStart);
  table.x[1] = kExponentialTailStart;
  table.x[kZigguratLayers] = 0.0;
  for (int i = 2; i < kZigguratLayers; ++i) {
    table.x[i] = -std::log(kLayerArea / table.x[i - 1] + std::exp(-table.x[i - 1]));
  }
  for (int i = 0; i < kZigguratLayers; ++i) table.ratio[i] = table.x[i + 1] / table.x[i];
  return table;
}
SELFASSESS_MATH_CONSTANT ExponentialZigguratTable kExponentialZiggurat =
    MakeExponentialZigguratTable();
inline const ExponentialZigguratTable& ExponentialZiggurat() {
  return kExponentialZiggurat;
}
double StandardExponentialSlowPath(Xoshiro256PlusPlus& rng, double u, unsigned layer);

// Calls an out-of-line `slow(generator&)` on a copy of `rng` and copies the state back:
// only the copy's address escapes, so the caller's generator can stay in registers.
template <typename Slow>
SELFASSESS_HOT_INLINE double OnCopy(Xoshiro256PlusPlus& rng, Slow slow) {
  Xoshiro256PlusPlus copy = rng;
  const double value = slow(copy);
  rng = copy;
  return value;
}

// log(x) for the acceptance tests of the variates, inline: x = 2^e m with m in [1, 2),
// c the centre of m's 1/128-wide cell, log x = e ln 2 + log c + log1p(m / c - 1), with
// |m / c - 1| <= 1/256 and the degree-6 series of log1p (truncation below 2e-18). The
// absolute error is below 1e-15 (1 + |log x|) -- what a comparison with log u needs --
// for positive finite x (a subnormal x is first scaled by 2^54); -infinity for 0,
// +infinity for +infinity, NaN for negative or NaN x. No libm call (see the tables).
struct LogTable {
  std::array<double, 128> inverse_centre;  // 1 / (1 + (j + 1/2) / 128)
  std::array<double, 128> log_centre;      // log(1 + (j + 1/2) / 128)
};
SELFASSESS_MATH_CONSTEXPR LogTable MakeLogTable() {
  LogTable table{};
  for (int j = 0; j < 128; ++j) {
    const double centre = 1.0 + (j + 0.5) / 128.0;
    table.inverse_centre[j] = 1.0 / centre;
    table.log_centre[j] = std::log(centre);
  }
  return table;
}
SELFASSESS_MATH_CONSTANT LogTable kLogTable = MakeLogTable();
SELFASSESS_HOT_INLINE double FastLog(double x) {
  double twos = 0.0;                                     // x = the argument * 2^-twos
  if (!(x >= 0x1p-1022 && x < HUGE_VAL)) [[unlikely]] {  // no call: see the tables
    if (!(x > 0.0))
      return x == 0.0 ? -HUGE_VAL : std::numeric_limits<double>::quiet_NaN();
    if (x == HUGE_VAL) return HUGE_VAL;
    x *= 0x1p54;  // subnormal: scaled into the normal range
    twos = 54.0;
  }
  constexpr double kLn2High = 6.93147180369123816490e-01;  // 21 trailing zero bits
  constexpr double kLn2Low = 1.90821492927058770002e-10;
  const auto bits = std::bit_cast<uint64_t>(x);
  const double e = static_cast<double>(static_cast<int64_t>(bits >> 52) - 1023) - twos;
  const std::size_t cell = (bits >> 45) & 127;
  const uint64_t mantissa_bits = (bits & 0xFFFFFFFFFFFFFULL) | 0x3FF0000000000000ULL;
  const auto m = std::bit_cast<double>(mantissa_bits);
  const LogTable& table = kLogTable;
  const double r = m * table.inverse_centre[cell] - 1.0;
  const double r2 = r * r;
  const double series = r + r2 * (-0.5 + r * (1.0 / 3.0)) +
                        (r2 * r2) * (-0.25 + r * 0.2 + r2 * (-1.0 / 6.0));
  return (e * kLn2High + table.log_centre[cell]) + (e * kLn2Low + series);
}

// exp(x) to a few ulp, inline: exp(x) = 2^(k / 64) exp(r) with k = round(64 x / ln 2),
// r = x - k ln 2 / 64 by Cody & Waite's two-part ln 2 (|r| <= ln 2 / 128), the degree-5
// Taylor polynomial of exp(r) (truncation below 4e-17) and a table of 2^(j / 64).
// Beyond |x| = 700, exp(x -+ 700) e^+-700: +infinity above 709.8, 0 below -745.2,
// subnormal results rounded twice; NaN stays NaN. For the variates and the samplers'
// hot loops, where a libm call would make the generator's state spill to memory.
struct ExpTable {
  std::array<double, 64> powers;  // 2^(j / 64)
};
SELFASSESS_MATH_CONSTEXPR ExpTable MakeExpTable() {
  ExpTable table{};
  for (int j = 0; j < 64; ++j) table.powers[j] = std::exp2(j / 64.0);
  return table;
}
SELFASSESS_MATH_CONSTANT ExpTable kExpTable = MakeExpTable();
SELFASSESS_MATH_CONSTANT double kExp700 = std::exp(700.0);
SELFASSESS_MATH_CONSTANT double kExpMinus700 = std::exp(-700.0);
SELFASSESS_HOT_INLINE double FastExp(double x) {
  double factor = 1.0;                         // exp(the argument) = exp(x) * factor
  if (!(std::fabs(x) < 700.0)) [[unlikely]] {  // no call: see the tables
    if (std::isnan(x)) return x;
    if (x > 0.0) {
      if (x > 709.8) return HUGE_VAL;  // exp(709.79) overflows
      x -= 700.0;
      factor = kExp700;
    } else {
      if (x < -745.2) return 0.0;  // below half the smallest subnormal
      x += 700.0;
      factor = kExpMinus700;  // the product may be subnormal (rounded twice)
    }
  }
  constexpr double kScale = 64.0 / 0.69314718055994530942;        // 64 / ln 2
  constexpr double kLn2High = 6.93147180369123816490e-01 / 64.0;  // 21 trailing zero bits
  constexpr double kLn2Low = 1.90821492927058770002e-10 / 64.0;
  constexpr double kShifter = 0x1.8p52;  // adding it rounds 64 x / ln 2 to an integer k
  const double shifted = x * kScale + kShifter;
  const auto bits = std::bit_cast<uint64_t>(shifted);
  const double k = shifted - kShifter;
  const double r = (x - k * kLn2High) - k * kLn2Low;
  const double r2 = r * r;
  const double poly = (1.0 + r) + r2 * (0.5 + r * (1.0 / 6.0)) +
                      (r2 * r2) * (1.0 / 24.0 + r * (1.0 / 120.0));
  // The low 52 bits of `shifted` are 2^51 + k; 2^(k / 64) = 2^(k >> 6) table[k & 63].
  const auto n = static_cast<int64_t>(bits & 0xFFFFFFFFFFFFFULL) - (int64_t{1} << 51);
  const uint64_t exponent_bits = static_cast<uint64_t>((n >> 6) + 1023) << 52;
  const auto scale = std::bit_cast<double>(exponent_bits);
  return kExpTable.powers[static_cast<std::size_t>(n & 63)] * (poly * scale) * factor;
}

// 1 - exp(-s) = -expm1(-s) for s >= 0, inline, to a relative error below 2e-14: the
// Taylor series s - s^2/2! + ... - s^9/9! (truncation below 2e-17 relative) for
// s < 1/16, else 1 - FastExp(-s), whose absolute error of a few ulp of 1 is a relative
// error below 2e-14 of a result above 1 - e^-1/16 = 0.06.
SELFASSESS_HOT_INLINE double OneMinusExpNegative(double s) {
  if (!(s < 0.0625)) return 1.0 - FastExp(-s);  // NaN stays NaN; +infinity gives 1
  // Horner, innermost first: s (1 - s/2 (1 - s/3 (1 - ... (1 - s/9)))).
  constexpr std::array<double, 8> kInverses = {1.0 / 9, 1.0 / 8, 1.0 / 7, 1.0 / 6,
                                               1.0 / 5, 1.0 / 4, 1.0 / 3, 1.0 / 2};
  double factor = 1.0;
  for (double inverse : kInverses) factor = 1.0 - s * inverse * factor;
  return s * factor;
}

}  // namespace internal

// A standard normal variate by the ziggurat with 256 layers: one 64-bit draw per try
// (the top 53 bits, as a signed integer times 2^-52, give the uniform u on [-1, 1), the
// low 8 bits the layer, so the two are independent, which is Doornik's (2005) fix of
// the correlation in Marsaglia & Tsang's original). 98.5% of draws end at the first
// rectangle test; the tail beyond R uses Marsaglia's (1964) exponential rejection, the
// wedges compare the density.
SELFASSESS_HOT_INLINE double StandardNormal(Xoshiro256PlusPlus& rng) {
  const internal::NormalZigguratTable& table = internal::NormalZiggurat();
  const uint64_t bits = rng.Next();
  const double u = static_cast<double>(static_cast<int64_t>(bits) >> 11) * 0x1.0p-52;
  const unsigned layer = static_cast<unsigned>(bits & 0xFF);
  if (std::fabs(u) < table.ratio[layer]) return u * table.x[layer];
  return internal::OnCopy(rng, [u, layer](Xoshiro256PlusPlus& copy) {
    return internal::StandardNormalSlowPath(copy, u, layer);
  });
}

// A standard exponential variate (rate 1) by the ziggurat of Marsaglia & Tsang (2000)
// with 256 layers: one 64-bit draw per try (top 53 bits: the uniform, low 8 bits: the
// layer). About 99% of draws end at the first rectangle test, with no log; the tail
// beyond R is R plus a fresh exponential (memorylessness).
SELFASSESS_HOT_INLINE double StandardExponential(Xoshiro256PlusPlus& rng) {
  const internal::ExponentialZigguratTable& table = internal::ExponentialZiggurat();
  const uint64_t bits = rng.Next();
  const double u = static_cast<double>(bits >> 11) * 0x1.0p-53;
  const unsigned layer = static_cast<unsigned>(bits & 0xFF);
  if (u < table.ratio[layer]) return u * table.x[layer];
  return internal::OnCopy(rng, [u, layer](Xoshiro256PlusPlus& copy) {
    return internal::StandardExponentialSlowPath(copy, u, layer);
  });
}

// Gamma(shape, scale 1) by Marsaglia & Tsang (2000), "A simple method for generating
// gamma variables", ACM TOMS 26(3): with d = a - 1/3 and c = 1 / sqrt(9 d), draw
// x ~ N(0, 1) and v = (1 + c x)^3 until v > 0 and U < 1 - 0.0331 x^4 (the squeeze,
// which about 90% of tries pass) or log U < x^2 / 2 + d (1 - v + log v) (with FastLog);
// return d v. Acceptance is above 95% for every a >= 1. For a < 1 it draws Gamma(a + 1)
// and multiplies by U^(1/a) (their section 6), computed as exp(-E / a) with E = -log U
// an exponential variate; for tiny a that product may underflow to 0, which LogSample
// avoids. Shape 1 is the exponential itself. The constants are computed once per
// distribution: build it once and draw many times in a hot loop. An immutable value;
// thread-compatible.
class GammaDistribution {
 public:
  // REQUIRES: shape > 0 and finite.
  explicit GammaDistribution(double shape);

  double shape() const { return shape_; }

  // One Gamma(shape, 1) variate (>= 0; > 0 unless the shape < 1 boost underflows).
  SELFASSESS_HOT_INLINE double operator()(Xoshiro256PlusPlus& rng) const {
    if (exponential_) return StandardExponential(rng);
    const double draw = MarsagliaTsang(rng);
    if (!boosted_) return draw;
    return draw * internal::FastExp(-StandardExponential(rng) * inverse_shape_);
  }
  // The log of one Gamma(shape, 1) variate, finite for every shape (no underflow).
  SELFASSESS_HOT_INLINE double LogSample(Xoshiro256PlusPlus& rng) const {
    if (exponential_) return internal::FastLog(StandardExponential(rng));
    const double log_draw = internal::FastLog(MarsagliaTsang(rng));
    if (!boosted_) return log_draw;
    return log_draw - StandardExponential(rng) * inverse_shape_;
  }

 private:
  // Gamma(d + 1/3, 1) where d + 1/3 = max(shape, shape + 1 if boosted).
  SELFASSESS_HOT_INLINE double MarsagliaTsang(Xoshiro256PlusPlus& rng) const {
    for (;;) {
      double x;
      double v;
      do {
        x = StandardNormal(rng);
        v = 1.0 + c_ * x;
      } while (v <= 0.0);
      v = v * v * v;
      const double u = rng.Uniform();
      const double x2 = x * x;
      if (u < 1.0 - 0.0331 * x2 * x2) return d_ * v;
      if (internal::FastLog(u) < 0.5 * x2 + d_ * (1.0 - v + internal::FastLog(v)))
        return d_ * v;
    }
  }

  double shape_ = 1.0;
  double d_ = 2.0 / 3.0;
  double c_ = 0.0;
  double inverse_shape_ = 1.0;
  bool boosted_ = false;
  bool exponential_ = false;  // shape 1: the exponential ziggurat, cheaper than the loop
};

// Beta(a, b) as X / (X + Y) with X ~ Gamma(a), Y ~ Gamma(b) independent. A boosted
// gamma (shape s < 1) is G exp(-E / s), which underflows to 0 only when the exponential
// E exceeds about 708 s, a chance of e^-70 or less for s >= 0.1, so 0/0 (both
// underflowing) does not happen there. Below 0.1 it could (NaN): the draw is then made
// in the log domain, 1 / (1 + exp(log Y - log X)), exact and finite for every positive
// a and b (values within 2^-53 of 0 or 1 round to 0 or 1).
//
// A shape that is a small integer n <= kMaxPowerFactors (a posterior with few failures,
// or few successes, on a uniform prior: the common case for a robot's primitives) uses
// products of powers of uniforms instead, cheaper than two gamma draws: if X ~ Beta(a, b)
// and Y ~ Beta(a + b, c) are independent, X Y ~ Beta(a, b + c), and Beta(c, 1) is
// U^(1/c) = exp(-E / c) with E exponential, so Beta(a, n) = exp(-sum_{k<n} E_k / (a + k))
// (Beta(a, 1) is the inverse CDF) and Beta(n, b) = 1 - Beta(b, n). Beta(1, 1) is U.
// An immutable value.
class BetaDistribution {
 public:
  // REQUIRES: a > 0, b > 0, both finite.
  BetaDistribution(double a, double b);

  SELFASSESS_HOT_INLINE double operator()(Xoshiro256PlusPlus& rng) const {
    switch (method_) {
      case Method::kGammaRatio: {
        const double x = x_(rng);
        const double y = y_(rng);
        return x / (x + y);  // x, y > 0: see the class comment
      }
      case Method::kLogDomain: {
        const double log_x = x_.LogSample(rng);
        const double log_y = y_.LogSample(rng);
        return 1.0 / (1.0 + internal::FastExp(log_y - log_x));
      }
      case Method::kPowers:  // b = n: exp(-sum_k E_k / (a + k))
        return internal::FastExp(-PowerSum(rng));
      case Method::kOneMinusPowers:  // a = n: 1 - exp(-sum_k E_k / (b + k))
        return internal::OneMinusExpNegative(PowerSum(rng));
      case Method::kUniform:
        return rng.Uniform();
    }
    return 0.0;
  }

 private:
  enum class Method : uint8_t {
    kGammaRatio,
    kLogDomain,
    kPowers,
    kOneMinusPowers,
    kUniform
  };
  // sum_{k < factors_} E_k inverse_[k], the E_k standard exponentials.
  SELFASSESS_HOT_INLINE double PowerSum(Xoshiro256PlusPlus& rng) const {
    double sum = 0.0;
    for (int k = 0; k < factors_; ++k) sum += StandardExponential(rng) * inverse_[k];
    return sum;
  }

 public:
  // The largest integer shape drawn as a product of powers of uniforms: each factor
  // costs one exponential draw, and beyond three the two gamma draws are cheaper
  // (bench_plan_monte_carlo).
  static constexpr int kMaxPowerFactors = 3;

 private:
  GammaDistribution x_;
  GammaDistribution y_;
  Method method_ = Method::kGammaRatio;
  int factors_ = 0;  // kPowers, kOneMinusPowers: the integer shape n
  // 1 / (c + k), k < n, c the other shape.
  std::array<double, kMaxPowerFactors> inverse_ = {};
};

// Z ~ N(0, 1) conditional on Z > z0 (for the remaining time of a step in progress): the
// inverse CDF on the upper tail, Z = Q^-1(U Q(z0)) with Q(z) = erfc(z / sqrt 2) / 2 and
// U uniform on (0, 1) -- the same as inverting F on [F(z0), 1) but stable where F(z0)
// rounds to 1 -- by Boost.Math's erfc_inv; when Q(z0) underflows (z0 above about 37),
// Robert's (1995) exact exponential rejection sampler. REQUIRES: z0 is not NaN.
double TruncatedStandardNormalAbove(Xoshiro256PlusPlus& rng, double z0);

// One-off forms (they rebuild the distribution's constants each call).
// REQUIRES: shape > 0 (Gamma); a, b > 0 (Beta); all finite.
double Gamma(Xoshiro256PlusPlus& rng, double shape);
double Beta(Xoshiro256PlusPlus& rng, double a, double b);

}  // namespace selfassess

#endif  // SELFASSESS_PLANS_RANDOM_H_
