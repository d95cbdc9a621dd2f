// Helpers shared by the nao/ tests: terms, signatures and contexts from text, noiseless
// simulator options, a ground-truth fixture, motion plans from text and their check
// against the joint limits, seeded missions and their records, and the checks of
// empirical success rates and durations against the ground truth.
#ifndef SELFASSESS_TESTS_NAO_NAO_TEST_SUPPORT_H_
#define SELFASSESS_TESTS_NAO_NAO_TEST_SUPPORT_H_

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "model/context.h"
#include "model/signature.h"
#include "model/term.h"
#include "nao/ground_truth.h"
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

// A simulator with the default options but `seed`, in `context`, on a virtual clock of
// its own.
struct SeededNao {
  SeededNao(std::uint64_t seed, const Context& context)
      : nao(clock, WithSeed(seed), context) {}
  static SimulatedNao::Options WithSeed(std::uint64_t seed) {
    SimulatedNao::Options options;
    options.seed = seed;
    return options;
  }

  VirtualClock clock;
  SimulatedNao nao;
};

// The ground truth of the default simulator options; P(primitive, context) is its
// success probability.
class GroundTruthTest : public testing::Test {
 protected:
  double P(const char* primitive, std::vector<std::string> context = {}) const {
    return truth_.SuccessProbability(Sig(primitive), Ctx(std::move(context)));
  }

  GroundTruth truth_{SimulatedNaoOptions{}};
};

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
  SeededNao seeded(seed, context);
  SimulatedNao& nao = seeded.nao;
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
  SeededNao seeded(seed, context);
  SimulatedNao& nao = seeded.nao;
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

// What one call of a mission returned, and the robot after it.
struct CallRecord {
  Outcome outcome;
  double duration_s;
  std::string justification;
  std::optional<bool> observed;  // the observation made after the call, if any
  JointState joints;
  friend bool operator==(const CallRecord&, const CallRecord&) = default;
};

// `calls` calls cycling through `plan` on a simulator seeded with `seed` in `context`;
// after call i, Observe(observations[i % size]) unless `observations` is empty.
inline std::vector<CallRecord> RunMission(std::uint64_t seed, const Context& context,
                                          std::span<const char* const> plan,
                                          std::span<const char* const> observations,
                                          int calls) {
  SeededNao seeded(seed, context);
  SimulatedNao& nao = seeded.nao;
  std::vector<CallRecord> runs;
  for (int i = 0; i < calls; ++i) {
    const PrimitiveResult result = nao.Execute(Sig(plan[i % plan.size()]), {});
    std::optional<bool> observed;
    if (!observations.empty())
      observed = nao.Observe(T(observations[i % observations.size()]));
    runs.push_back({result.outcome, result.duration_s, result.justification, observed,
                    nao.joint_state()});
  }
  return runs;
}

// Two runs of the same mission: the same records, call by call.
inline void ExpectSameRecords(const std::vector<CallRecord>& first,
                              const std::vector<CallRecord>& second) {
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i], second[i]) << "call " << i;
  }
}

inline int CountFailures(const std::vector<CallRecord>& runs) {
  int failures = 0;
  for (const CallRecord& run : runs) failures += run.outcome == Outcome::kFailure;
  return failures;
}

// The calls (of two missions of the same length) whose durations differ.
inline int CountDifferentDurations(const std::vector<CallRecord>& a,
                                   const std::vector<CallRecord>& b) {
  EXPECT_EQ(a.size(), b.size());
  int different = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    different += a[i].duration_s != b[i].duration_s;
  return different;
}

// Successful durations are log-normal around the ground truth's median from the start
// state: z = (log d - log median) / sd is standard normal. `calls` calls cycling
// through `plan` on a simulator seeded with `seed` in `context` must give more than
// `min_successes` successes; with n of them the mean of z has standard error
// 1/sqrt(n) and its variance about sqrt(2/n): 4 of each allowed.
inline void ExpectDurationsFollowTruthLogNormal(std::span<const char* const> plan,
                                                const Context& context,
                                                std::uint64_t seed, int calls,
                                                int min_successes) {
  SeededNao seeded(seed, context);
  SimulatedNao& nao = seeded.nao;
  const GroundTruth& truth = nao.ground_truth();
  double sum = 0.0;
  double squares = 0.0;
  int n = 0;
  for (int i = 0; i < calls; ++i) {
    const Signature signature = Sig(plan[i % plan.size()]);
    const double median_s = truth.MedianDurationS(signature, context, nao.joint_state());
    const double sd = truth.DurationLogSd(signature, context);
    const PrimitiveResult result = nao.Execute(signature, {});
    if (result.outcome != Outcome::kSuccess) continue;
    const double z = (std::log(result.duration_s) - std::log(median_s)) / sd;
    sum += z;
    squares += z * z;
    ++n;
  }
  ASSERT_GT(n, min_successes);
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(squares / n - mean * mean, 1.0, 4.0 * std::sqrt(2.0 / n));
}

}  // namespace selfassess::nao_test_support

#endif  // SELFASSESS_TESTS_NAO_NAO_TEST_SUPPORT_H_
