// Helpers shared by the nao/ tests: terms, signatures and contexts from text, noiseless
// simulator options, and the check of empirical success rates against the ground truth.
#ifndef SELFASSESS_TESTS_NAO_NAO_TEST_SUPPORT_H_
#define SELFASSESS_TESTS_NAO_NAO_TEST_SUPPORT_H_

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "model/context.h"
#include "model/signature.h"
#include "model/term.h"
#include "nao/sim_nao.h"

namespace selfassess::nao_test_support {

inline Signature Sig(const char* text) {
  auto signature = Signature::Parse(text);
  EXPECT_TRUE(signature) << text;
  return *signature;
}

inline Term T(const char* text) { return *Term::Parse(text); }

inline Context Ctx(std::vector<std::string> features) {
  auto context = Context::Parse(features);
  EXPECT_TRUE(context);
  return *context;
}

// Durations exactly kinematic: no noise.
inline SimulatedNao::Options Exact(std::uint64_t seed = 1) {
  SimulatedNao::Options options;
  options.seed = seed;
  options.duration_log_sd = 0.0;
  return options;
}

// 20,000 seeded executions; the empirical rate must lie within 4 binomial standard
// deviations of the ground truth (a false alarm about 6e-5 per call).
inline void ExpectSuccessRateMatchesTruth(const char* primitive, const Context& context,
                                          std::uint64_t seed) {
  VirtualClock clock;
  SimulatedNao::Options options;
  options.seed = seed;
  SimulatedNao nao(clock, options, context);
  const Signature signature = Sig(primitive);
  const double p = nao.ground_truth().SuccessProbability(signature, context);
  constexpr int kRuns = 20000;
  int successes = 0;
  for (int i = 0; i < kRuns; ++i) {
    successes += nao.Execute(signature, {}).outcome == Outcome::kSuccess;
  }
  const double sd = std::sqrt(p * (1 - p) / kRuns);
  EXPECT_NEAR(static_cast<double>(successes) / kRuns, p, 4 * sd)
      << primitive << " in " << context.ToString() << ": p = " << p;
}

}  // namespace selfassess::nao_test_support

#endif  // SELFASSESS_TESTS_NAO_NAO_TEST_SUPPORT_H_
