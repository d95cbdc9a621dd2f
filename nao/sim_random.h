// The simulation's random number generator: xoshiro256** seeded through splitmix64,
// with uniform, Bernoulli and normal draws written out here (not std:: distributions,
// whose output differs between standard libraries), so a seed reproduces a run exactly
// on every platform.
#ifndef SELFASSESS_NAO_SIM_RANDOM_H_
#define SELFASSESS_NAO_SIM_RANDOM_H_

#include <array>
#include <cstdint>

namespace selfassess {

// Not thread-safe: the owner serialises access (SimulatedNao holds it under its mutex).
class SimRandom {
 public:
  // The four state words are filled by splitmix64 from `seed` (Vigna's recommended
  // seeding), so any seed, 0 included, gives a well-mixed state.
  explicit SimRandom(std::uint64_t seed);

  // The next 64 random bits (xoshiro256**, Blackman & Vigna 2018).
  std::uint64_t Next();
  // Uniform on [0, 1), from the top 53 bits of Next().
  double Uniform();
  // True with probability p: Uniform() < p. Always consumes exactly one Uniform().
  // REQUIRES: 0 <= p <= 1.
  bool Bernoulli(double p);
  // Standard normal by Box-Muller from two fresh Uniform() draws (the second variate
  // is discarded, so every call consumes exactly two draws and carries no cache).
  double Normal();

 private:
  std::array<std::uint64_t, 4> state_;
};

}  // namespace selfassess

#endif  // SELFASSESS_NAO_SIM_RANDOM_H_
