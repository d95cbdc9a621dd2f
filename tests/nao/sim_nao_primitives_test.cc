// The simulated Nao running its whole-body and speech primitives (turn, walk, kick,
// wave, speak): effects on the joints, durations, failures in the world, the standing
// posture they need, determinism, and empirical rates against the ground truth.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "nao/sim_nao.h"
#include "nao/whole_body_motion.h"
#include "tests/nao/nao_test_support.h"

namespace selfassess {
namespace {

using nao_test_support::NoiseOfCallAfter;
using nao_test_support::Sig;
using nao_test_support::T;
using nao_test_support::Ctx;
using nao_test_support::Exact;
using nao_test_support::ExpectSuccessRateMatchesTruth;

constexpr const char* kNewPrimitives[] = {
    "turn(left)",    "turn(right)",    "walk(forward)",   "walk(closer)", "kick(ball)",
    "wave(leftarm)", "wave(rightarm)", "speak(greeting)", "speak(name)"};

TEST(SimulatedNaoPrimitives, CanExecuteTheNewPrimitivesOnly) {
  VirtualClock clock;
  SimulatedNao nao(clock);
  for (const char* good : kNewPrimitives) EXPECT_TRUE(nao.CanExecute(Sig(good))) << good;
  for (const char* bad :
       {"turn(up)", "turn(left,right)", "walk", "walk(backward)", "kick(person)",
        "kick(ball,hard)", "wave(arms)", "wave", "speak(poem)", "speak(\"hello\")"}) {
    EXPECT_FALSE(nao.CanExecute(Sig(bad))) << bad;
  }
}

// Turn, walk, kick and speak run their full kinematic time whatever the outcome (a
// failure is in the world) and leave the body standing, arms and head at rest.
TEST(SimulatedNaoPrimitives, LocomotionKickAndSpeechTakeTheirFullTimeAndEndStanding) {
  VirtualClock clock;
  SimulatedNao nao(clock, Exact(4), Ctx({"floor=grass"}));
  const GroundTruth& truth = nao.ground_truth();
  const JointState rest = nao.joint_state();
  for (int round = 0; round < 5; ++round) {
    for (const char* text : {"turn(left)", "turn(right)", "walk(forward)", "walk(closer)",
                             "kick(ball)", "speak(greeting)", "speak(name)"}) {
      const Signature signature = Sig(text);
      const double expected_s =
          truth.MedianDurationS(signature, nao.CurrentContext(), nao.joint_state());
      const double start_s = clock.NowS();
      const PrimitiveResult result = nao.Execute(signature, {});
      ASSERT_NE(result.outcome, Outcome::kCanceled) << text;
      EXPECT_NEAR(result.duration_s, expected_s, 1e-12) << text;
      EXPECT_NEAR(clock.NowS() - start_s, result.duration_s, 1e-9) << text;
      EXPECT_EQ(nao.joint_state(), rest) << text;
      EXPECT_EQ(nao.Observe(T("standing(self)")), true) << text;
      EXPECT_EQ(result.justification.empty(), result.outcome == Outcome::kSuccess)
          << text << ": " << result.justification;
    }
  }
  // On grass the gait is slower: 1.3 times the carpet kinematics.
  EXPECT_NEAR(truth.MedianDurationS(Sig("walk(forward)"), nao.CurrentContext()),
              1.3 * truth.MedianDurationS(Sig("walk(forward)"), {}), 1e-12);
}

TEST(SimulatedNaoPrimitives, WaveReturnsTheArmWhereItWas) {
  VirtualClock clock;
  SimulatedNao nao(clock, Exact(8));
  ASSERT_EQ(nao.Execute(Sig("raise(leftarm)"), {}).outcome, Outcome::kSuccess);
  const JointState before = nao.joint_state();
  for (int attempt = 0; attempt < 20; ++attempt) {
    const double expected_s =
        nao.ground_truth().MedianDurationS(Sig("wave(leftarm)"), {}, nao.joint_state());
    const PrimitiveResult result = nao.Execute(Sig("wave(leftarm)"), {});
    if (result.outcome != Outcome::kSuccess) continue;  // p = 0.99: rare
    EXPECT_NEAR(result.duration_s, expected_s, 1e-12);
    EXPECT_EQ(nao.joint_state(), before);
    EXPECT_EQ(nao.Observe(T("up(leftarm)")), true);
    EXPECT_EQ(nao.Observe(T("down(rightarm)")), true);
    return;
  }
  FAIL() << "no successful wave in 20 attempts at p = 0.99";
}

TEST(SimulatedNaoPrimitives, FailedWaveStallsPartWay) {
  VirtualClock clock;
  // p(wave) = 0.99 * 0.85 * 0.5 = 0.42 here.
  SimulatedNao nao(clock, Exact(9), Ctx({"battery=0", "clutter=high"}));
  const double full_s =
      nao.ground_truth().MedianDurationS(Sig("wave(rightarm)"), nao.CurrentContext());
  for (int attempt = 0; attempt < 100; ++attempt) {
    const JointState before = nao.joint_state();
    const PrimitiveResult result = nao.Execute(Sig("wave(rightarm)"), {});
    if (result.outcome == Outcome::kSuccess) continue;
    EXPECT_NE(result.justification.find(" stalled at "), std::string::npos)
        << result.justification;
    EXPECT_EQ(result.justification[0], 'R') << result.justification;  // a right-arm joint
    EXPECT_GE(result.duration_s, 0.2 * full_s - 1e-9);
    EXPECT_LE(result.duration_s, 0.9 * full_s + 1e-9);
    EXPECT_NE(nao.joint_state(), before);
    return;
  }
  FAIL() << "no failed wave in 100 attempts at p = 0.42";
}

// Each failure names what went wrong in the world and the context it happened in.
TEST(SimulatedNaoPrimitives, FailuresSayWhatWentWrong) {
  struct Case {
    const char* primitive;
    std::vector<std::string> context;
    const char* justification;
  };
  const Case cases[] = {
      {"kick(ball)", {"light=dark"}, "kick(ball): missed the ball (light=dark)"},
      {"turn(left)",
       {"battery=0", "floor=grass"},
       "turn(left): the feet slipped and the turn fell short (battery=0,floor=grass)"},
      {"walk(closer)",
       {"floor=grass", "light=dark"},
       "walk(closer): the feet slipped and the walk fell short (floor=grass,light=dark)"},
      {"speak(name)", {}, "speak(name): text-to-speech failed"},
  };
  for (const Case& c : cases) {
    VirtualClock clock;
    SimulatedNao nao(clock, Exact(12), Ctx(c.context));
    bool failed = false;
    for (int attempt = 0; attempt < 20000 && !failed; ++attempt) {
      const PrimitiveResult result = nao.Execute(Sig(c.primitive), {});
      if (result.outcome == Outcome::kSuccess) continue;
      failed = true;
      EXPECT_EQ(result.justification, c.justification);
      EXPECT_NEAR(
          result.duration_s,
          nao.ground_truth().MedianDurationS(Sig(c.primitive), nao.CurrentContext()),
          1e-12)
          << c.primitive;
    }
    EXPECT_TRUE(failed) << c.primitive;
  }
}

TEST(SimulatedNaoPrimitives, WalkingWhileSittingIsRejectedAtOnce) {
  VirtualClock clock;
  SimulatedNao::Options options = Exact();
  options.start_standing = false;
  SimulatedNao nao(clock, options);
  const JointState before = nao.joint_state();
  for (const char* text : {"turn(left)", "walk(forward)", "kick(ball)"}) {
    const PrimitiveResult result = nao.Execute(Sig(text), {});
    EXPECT_EQ(result.outcome, Outcome::kFailure) << text;
    EXPECT_DOUBLE_EQ(result.duration_s, 0.0) << text;
    EXPECT_NE(result.justification.find("standing"), std::string::npos)
        << result.justification;
    EXPECT_NE(result.justification.find(text), std::string::npos) << result.justification;
  }
  EXPECT_DOUBLE_EQ(clock.NowS(), 0.0);
  EXPECT_EQ(nao.joint_state(), before);
  EXPECT_EQ(nao.execution_count(), 3u);
  // Waving and speaking work sitting; after standing up the walk runs.
  EXPECT_GT(nao.Execute(Sig("speak(greeting)"), {}).duration_s, 0.0);
  ASSERT_EQ(nao.Execute(Sig("stand"), {}).outcome, Outcome::kSuccess);
  EXPECT_GT(nao.Execute(Sig("walk(forward)"), {}).duration_s, 4.0);
}

// Every Execute() takes the same four draws, so a new primitive in a sequence shifts
// the later results exactly as an old one does: the call after it sees the same
// noise. (And a rejected call draws too.)
TEST(SimulatedNaoPrimitives, EveryCallTakesTheSameDraws) {
  const char* middles[] = {"look(left)", "turn(left)",    "walk(closer)",
                           "kick(ball)", "wave(leftarm)", "speak(name)"};
  std::vector<double> noise;  // log(duration / median) of the call after the middle one
  for (const char* middle : middles) noise.push_back(NoiseOfCallAfter(middle, 21));
  for (std::size_t i = 1; i < noise.size(); ++i) {
    EXPECT_NEAR(noise[i], noise[0], 1e-12) << middles[i];
  }
}

struct CallRecord {
  Outcome outcome;
  double duration_s;
  std::string justification;
  std::optional<bool> observed;
  friend bool operator==(const CallRecord&, const CallRecord&) = default;
};

std::vector<CallRecord> Mission(std::uint64_t seed, const Context& context) {
  VirtualClock clock;
  SimulatedNao::Options options;
  options.seed = seed;
  SimulatedNao nao(clock, options, context);
  const char* plan[] = {"detect(ball)",
                        "turn(left)",
                        "walk(closer)",
                        "kick(ball)",
                        "detect(person)",
                        "wave(rightarm)",
                        "speak(greeting)",
                        "speak(name)",
                        "turn(right)",
                        "walk(forward)",
                        "sit",
                        "stand"};
  const char* observations[] = {"detected(ball)", "far(person)", "near(person)",
                                "detected(person)"};
  std::vector<CallRecord> runs;
  for (int i = 0; i < 480; ++i) {
    const PrimitiveResult result = nao.Execute(Sig(plan[i % std::size(plan)]), {});
    runs.push_back({result.outcome, result.duration_s, result.justification,
                    nao.Observe(T(observations[i % std::size(observations)]))});
  }
  return runs;
}

TEST(SimulatedNaoPrimitives, SameSeedReproducesEveryResultExactly) {
  const Context context =
      Ctx({"battery=0.2", "clutter=high", "floor=grass", "light=dark"});
  const std::vector<CallRecord> first = Mission(31, context);
  const std::vector<CallRecord> second = Mission(31, context);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(first[i], second[i]) << i;
  int failures = 0;
  for (const CallRecord& run : first) failures += run.outcome == Outcome::kFailure;
  EXPECT_GT(failures, 50);
  const std::vector<CallRecord> other = Mission(32, context);
  int different = 0;
  for (std::size_t i = 0; i < first.size(); ++i)
    different += first[i].duration_s != other[i].duration_s;
  EXPECT_GT(different, 400);
}

TEST(SimulatedNaoPrimitives, EmpiricalSuccessRatesMatchGroundTruth) {
  ExpectSuccessRateMatchesTruth("turn(left)", {}, 201);
  ExpectSuccessRateMatchesTruth("turn(right)", Ctx({"floor=grass", "battery=0.1"}), 202);
  ExpectSuccessRateMatchesTruth("walk(forward)", Ctx({"floor=tile", "clutter=high"}),
                                203);
  ExpectSuccessRateMatchesTruth("walk(closer)", Ctx({"light=dark"}), 204);
  ExpectSuccessRateMatchesTruth("kick(ball)", {}, 205);
  ExpectSuccessRateMatchesTruth("kick(ball)", Ctx({"floor=grass", "light=dim"}), 206);
  ExpectSuccessRateMatchesTruth("kick(ball)", Ctx({"battery=0.05"}), 207);
  ExpectSuccessRateMatchesTruth("wave(rightarm)", Ctx({"clutter=high"}), 208);
  ExpectSuccessRateMatchesTruth("speak(greeting)", Ctx({"battery=0"}), 209);
}

// Successful durations are log-normal around the ground truth's median from the start
// state: z = (log d - log median) / sd has mean 0 (standard error 1/sqrt(n)) and
// variance 1 (standard error about sqrt(2/n)); 4 of each allowed.
TEST(SimulatedNaoPrimitives, DurationsFollowTheGroundTruthLogNormal) {
  const Context context = Ctx({"battery=0.2", "floor=grass"});
  VirtualClock clock;
  SimulatedNao::Options options;
  options.seed = 17;
  SimulatedNao nao(clock, options, context);
  const GroundTruth& truth = nao.ground_truth();
  const char* plan[] = {"turn(left)", "walk(closer)", "kick(ball)", "wave(leftarm)",
                        "speak(name)"};
  double sum = 0.0;
  double squares = 0.0;
  int n = 0;
  for (int i = 0; i < 10000; ++i) {
    const Signature signature = Sig(plan[i % std::size(plan)]);
    const double median_s = truth.MedianDurationS(signature, context, nao.joint_state());
    const double sd = truth.DurationLogSd(signature, context);
    const PrimitiveResult result = nao.Execute(signature, {});
    if (result.outcome != Outcome::kSuccess) continue;
    const double z = (std::log(result.duration_s) - std::log(median_s)) / sd;
    sum += z;
    squares += z * z;
    ++n;
  }
  ASSERT_GT(n, 6000);
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(squares / n - mean * mean, 1.0, 4.0 * std::sqrt(2.0 / n));
}

TEST(SimulatedNaoPrimitives, ObservationsFollowTheContext) {
  constexpr int kDraws = 20000;
  for (const char* condition : {"far(person)", "detected(ball)", "detected(person)"}) {
    VirtualClock clock;
    SimulatedNao nao(clock, SimulatedNao::Options{}, Ctx({"light=dark"}));
    const double p =
        *nao.ground_truth().ObservationProbability(T(condition), nao.CurrentContext());
    int seen = 0;
    for (int i = 0; i < kDraws; ++i) seen += nao.Observe(T(condition)).value();
    EXPECT_NEAR(static_cast<double>(seen) / kDraws, p,
                4 * std::sqrt(p * (1 - p) / kDraws))
        << condition;
  }
  // Switching the light on changes what the same robot sees.
  VirtualClock clock;
  SimulatedNao nao(clock, SimulatedNao::Options{}, Ctx({"light=dark"}));
  int dark = 0;
  for (int i = 0; i < 2000; ++i) dark += nao.Observe(T("detected(ball)")).value();
  ASSERT_TRUE(nao.SetContext(Ctx({"light=bright"})));
  int bright = 0;
  for (int i = 0; i < 2000; ++i) bright += nao.Observe(T("detected(ball)")).value();
  EXPECT_LT(dark, 700);     // p = 0.214
  EXPECT_GT(bright, 1600);  // p = 0.855
}

// On a real clock a walk stopped after about 0.1 s ends canceled mid-step: the legs
// are not in the standing posture until stand brings them (and the rolls) back.
TEST(SimulatedNaoPrimitives, CanceledWalkStopsMidStepAndStandRecovers) {
  RealClock clock;
  SimulatedNao nao(clock);
  std::stop_source source;
  std::jthread stopper([&source] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    source.request_stop();
  });
  const PrimitiveResult result = nao.Execute(Sig("walk(forward)"), source.get_token());
  EXPECT_EQ(result.outcome, Outcome::kCanceled) << result.justification;
  EXPECT_LT(result.duration_s, 1.0);
  EXPECT_EQ(nao.Observe(T("standing(self)")), false);
  EXPECT_NE(nao.joint_state().angle(Joint::kLHipRoll), 0.0);
  stopper.join();

  auto stand = PlanMotion(*ParsePrimitive(Sig("stand")), nao.joint_state(), Exact());
  ASSERT_TRUE(stand);
  EXPECT_TRUE(LegsAt(stand->StateAt(nao.joint_state(), 1.0), kStandingLegs, 0.0));
}

}  // namespace
}  // namespace selfassess
