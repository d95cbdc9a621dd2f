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

using nao_test_support::CallRecord;
using nao_test_support::CountDifferentDurations;
using nao_test_support::CountFailures;
using nao_test_support::Ctx;
using nao_test_support::Exact;
using nao_test_support::ExpectDurationsFollowTruthLogNormal;
using nao_test_support::ExpectSameRecords;
using nao_test_support::ExpectSuccessRateMatchesTruth;
using nao_test_support::NoiseOfCallAfter;
using nao_test_support::RunMission;
using nao_test_support::Sig;
using nao_test_support::T;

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

// 480 calls of every new primitive and the posture changes, each followed by an
// observation of the world.
std::vector<CallRecord> Mission(std::uint64_t seed, const Context& context) {
  static constexpr const char* kPlan[] = {"detect(ball)",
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
  static constexpr const char* kObservations[] = {"detected(ball)", "far(person)",
                                                  "near(person)", "detected(person)"};
  return RunMission(seed, context, kPlan, kObservations, 480);
}

TEST(SimulatedNaoPrimitives, SameSeedReproducesEveryResultExactly) {
  const Context context =
      Ctx({"battery=0.2", "clutter=high", "floor=grass", "light=dark"});
  const std::vector<CallRecord> first = Mission(31, context);
  ExpectSameRecords(first, Mission(31, context));
  EXPECT_GT(CountFailures(first), 50);
  EXPECT_GT(CountDifferentDurations(first, Mission(32, context)), 400);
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

// Successful durations of the new primitives are log-normal around the ground truth
// (ExpectDurationsFollowTruthLogNormal states the tolerance).
TEST(SimulatedNaoPrimitives, DurationsFollowTheGroundTruthLogNormal) {
  static constexpr const char* kPlan[] = {"turn(left)", "walk(closer)", "kick(ball)",
                                          "wave(leftarm)", "speak(name)"};
  ExpectDurationsFollowTruthLogNormal(kPlan, Ctx({"battery=0.2", "floor=grass"}), 17,
                                      10000, 6000);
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
    // 4 binomial standard deviations, as for the success rates.
    EXPECT_NEAR(static_cast<double>(seen) / kDraws, p,
                4 * std::sqrt(p * (1 - p) / kDraws))
        << condition;
  }
  // Switching the light on changes what the same robot sees: each rate of 2,000 draws
  // within 4 binomial standard deviations of its own context's probability (p = 0.214
  // dark, 0.855 bright: +-0.037 and +-0.031), bands 0.57 apart.
  VirtualClock clock;
  SimulatedNao nao(clock, SimulatedNao::Options{}, Ctx({"light=dark"}));
  constexpr int kSwitchDraws = 2000;
  const auto rate_in_context = [&nao] {
    const double p = *nao.ground_truth().ObservationProbability(T("detected(ball)"),
                                                                nao.CurrentContext());
    int seen = 0;
    for (int i = 0; i < kSwitchDraws; ++i)
      seen += nao.Observe(T("detected(ball)")).value();
    EXPECT_NEAR(static_cast<double>(seen) / kSwitchDraws, p,
                4 * std::sqrt(p * (1 - p) / kSwitchDraws))
        << nao.CurrentContext().ToString();
    return seen;
  };
  const int dark = rate_in_context();
  ASSERT_TRUE(nao.SetContext(Ctx({"light=bright"})));
  const int bright = rate_in_context();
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
