// Helpers shared by the nao/ tests: terms, signatures and contexts from text, noiseless
// simulator options, motion plans from text and their check against the joint limits,
// and the check of empirical success rates against the ground truth.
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
#include "nao/joints.h"
#include "nao/motion.h"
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

// The motion plan of primitive `text` from `from` (a test failure, and an empty plan,
// when it does not parse or plan).
inline MotionPlan PlanOf(const char* text, const JointState& from,
                         const SimulatedNaoOptions& options) {
  auto primitive = ParsePrimitive(Sig(text));
  EXPECT_TRUE(primitive) << text << ": " << primitive.error().message;
  if (!primitive) return {};
  auto plan = PlanMotion(*primitive, from, options);
  EXPECT_TRUE(plan) << text << ": " << plan.error().message;
  return plan ? *plan : MotionPlan{};
}

// Every state along the plan (at 200 fractions) is within every joint's limits.
inline void ExpectWithinLimitsThroughout(const MotionPlan& plan, const JointState& from) {
  for (int i = 0; i <= 200; ++i) {
    const JointState state = plan.StateAt(from, i / 200.0);
    for (const JointSpec& spec : AllJoints()) {
      ASSERT_TRUE(CheckWithinLimits(spec.joint, state.angle(spec.joint)))
          << spec.name << " at " << i / 200.0;
    }
  }
}

// log(duration / median) of speak(greeting) after raise(arms) and then `middle`, on a
// simulator seeded with `seed` in `context`: the same for every `middle` that takes the
// same random draws as any other call.
inline double NoiseOfCallAfter(const char* middle, std::uint64_t seed,
                               const Context& context = {}) {
  VirtualClock clock;
  SimulatedNao::Options options;
  options.seed = seed;
  SimulatedNao nao(clock, options, context);
  (void)nao.Execute(Sig("raise(arms)"), {});
  (void)nao.Execute(Sig(middle), {});
  const double median_s = nao.ground_truth().MedianDurationS(
      Sig("speak(greeting)"), nao.CurrentContext(), nao.joint_state());
  const PrimitiveResult last = nao.Execute(Sig("speak(greeting)"), {});
  return std::log(last.duration_s / median_s);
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
