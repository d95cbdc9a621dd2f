#include "nao/sim_nao.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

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
using nao_test_support::RunMission;
using nao_test_support::Sig;
using nao_test_support::T;

TEST(SimulatedNao, StartsAtRestAsTheDanceNeeds) {
  VirtualClock clock;
  SimulatedNao nao(clock);
  const JointState joints = nao.joint_state();
  EXPECT_DOUBLE_EQ(joints.angle(Joint::kLShoulderPitch), 1.45);
  EXPECT_DOUBLE_EQ(joints.angle(Joint::kRShoulderPitch), 1.45);
  EXPECT_DOUBLE_EQ(joints.angle(Joint::kHeadYaw), 0.0);
  EXPECT_EQ(nao.Observe(T("standing(self)")), true);
  EXPECT_EQ(nao.Observe(T("sitting(self)")), false);
  EXPECT_EQ(nao.Observe(T("down(arms)")), true);
  EXPECT_EQ(nao.Observe(T("down(leftarm)")), true);
  EXPECT_EQ(nao.Observe(T("up(arms)")), false);
  EXPECT_EQ(nao.Observe(T("looking(forward)")), true);
  EXPECT_EQ(nao.Observe(T("looking(left)")), false);
  EXPECT_TRUE(nao.CurrentContext().empty());
  EXPECT_EQ(nao.execution_count(), 0u);
}

TEST(SimulatedNao, CanExecuteChecksNamesAritiesAndArguments) {
  VirtualClock clock;
  SimulatedNao nao(clock);
  for (const char* good :
       {"raise(arms)", "raise(leftarm)", "raise(rightarm)", "lower(arms)", "look(left)",
        "look(right)", "look(forward)", "look(up)", "look(down)", "stand", "sit",
        "detect(ball)", "detect(person)"}) {
    EXPECT_TRUE(nao.CanExecute(Sig(good))) << good;
  }
  for (const char* bad : {"raise(tail)", "look(sideways)", "raise", "look(left,right)",
                          "stand(now)", "dance", "fly(away)", "detect(unicorn)"}) {
    EXPECT_FALSE(nao.CanExecute(Sig(bad))) << bad;
  }
}

// Each primitive moves its joints to their targets and the virtual clock advances by
// exactly the returned duration, which (without noise) is the kinematic duration from
// the state the primitive started in.
TEST(SimulatedNao, EachPrimitiveMovesItsJointsAndTakesItsKinematicTime) {
  VirtualClock clock;
  SimulatedNao nao(clock, Exact(3));
  const GroundTruth& truth = nao.ground_truth();
  struct Step {
    const char* primitive;
    Joint joint;
    double angle;
    const char* holds;
  };
  const Step steps[] = {
      {"raise(arms)", Joint::kLShoulderPitch, -1.2, "up(arms)"},
      {"lower(arms)", Joint::kRShoulderPitch, 1.45, "down(arms)"},
      {"raise(leftarm)", Joint::kLShoulderPitch, -1.2, "up(leftarm)"},
      {"lower(leftarm)", Joint::kLShoulderPitch, 1.45, "down(leftarm)"},
      {"raise(rightarm)", Joint::kRShoulderPitch, -1.2, "up(rightarm)"},
      {"lower(rightarm)", Joint::kRShoulderPitch, 1.45, "down(rightarm)"},
      {"look(left)", Joint::kHeadYaw, 1.0, "looking(left)"},
      {"look(right)", Joint::kHeadYaw, -1.0, "looking(right)"},
      {"look(forward)", Joint::kHeadYaw, 0.0, "looking(forward)"},
      {"look(up)", Joint::kHeadPitch, -0.5, "looking(up)"},
      {"look(down)", Joint::kHeadPitch, 0.45, "looking(down)"},
      {"sit", Joint::kLKneePitch, kSittingLegs.knee_pitch_rad, "sitting(self)"},
      {"stand", Joint::kRHipPitch, kStandingLegs.hip_pitch_rad, "standing(self)"},
  };
  for (const Step& step : steps) {
    const Signature signature = Sig(step.primitive);
    const JointState before = nao.joint_state();
    const double expected_s = truth.MedianDurationS(signature, {}, before);
    const double start_s = clock.NowS();
    const PrimitiveResult result = nao.Execute(signature, {});
    ASSERT_EQ(result.outcome, Outcome::kSuccess)
        << step.primitive << ": " << result.justification;
    EXPECT_TRUE(result.justification.empty());
    EXPECT_NEAR(result.duration_s, expected_s, 1e-12) << step.primitive;
    EXPECT_NEAR(clock.NowS() - start_s, result.duration_s, 1e-9) << step.primitive;
    EXPECT_DOUBLE_EQ(nao.joint_state().angle(step.joint), step.angle) << step.primitive;
    EXPECT_EQ(nao.Observe(T(step.holds)), true) << step.primitive;
  }
  EXPECT_EQ(nao.execution_count(), std::size(steps));
  // The dance's raise(arms) from rest takes (1.45 + 1.2) / (0.3 * 8.26797) + 0.2 s =
  // 1.26838 s: 1.2684 to four decimals, half a unit 5e-5.
  EXPECT_NEAR(truth.MedianDurationS(Sig("raise(arms)"), {}), 1.2684, 5e-5);
}

// The demo (nao/demo.script) relies on this: with the default options the seven
// primitives of the dance all succeed, so the a posteriori answer is 0.91667. Other
// Observe() calls of body conditions in between draw nothing and change nothing.
TEST(SimulatedNao, TheDemoDanceSucceedsWithTheDefaultSeed) {
  VirtualClock clock;
  SimulatedNao nao(clock);
  for (const char* step : {"raise(arms)", "lower(arms)", "look(left)", "look(right)",
                           "look(forward)", "raise(arms)", "lower(arms)"}) {
    EXPECT_EQ(nao.Observe(T("standing(self)")), true) << step;
    const PrimitiveResult result = nao.Execute(Sig(step), {});
    EXPECT_EQ(result.outcome, Outcome::kSuccess) << step << ": " << result.justification;
  }
  EXPECT_EQ(nao.Observe(T("down(arms)")), true);
  EXPECT_EQ(nao.Observe(T("looking(forward)")), true);
  // The seven kinematic medians add to 7.28 s and the noise (sd 0.1 in log seconds per
  // step) moves the total by about 0.3 s: (5 s, 10 s) only says the clock ran for about
  // one dance (that each step ran and succeeded is checked above).
  EXPECT_GT(clock.NowS(), 5.0);
  EXPECT_LT(clock.NowS(), 10.0);
}

TEST(SimulatedNao, DetectTakesItsTimeAndMovesNothing) {
  VirtualClock clock;
  SimulatedNao nao(clock, Exact(2));
  const JointState before = nao.joint_state();
  const PrimitiveResult result = nao.Execute(Sig("detect(person)"), {});
  EXPECT_EQ(result.outcome, Outcome::kSuccess) << result.justification;
  EXPECT_DOUBLE_EQ(result.duration_s, 1.0);
  EXPECT_DOUBLE_EQ(clock.NowS(), 1.0);
  EXPECT_EQ(nao.joint_state(), before);
}

// 400 calls of the arm, head and posture primitives, each followed by an observation.
std::vector<CallRecord> Mission(std::uint64_t seed, const Context& context) {
  static constexpr const char* kPlan[] = {"raise(arms)", "lower(arms)",   "look(left)",
                                          "look(right)", "look(forward)", "detect(ball)",
                                          "sit",         "stand"};
  static constexpr const char* kObservations[] = {"detected(ball)", "far(person)"};
  return RunMission(seed, context, kPlan, kObservations, 400);
}

TEST(SimulatedNao, SameSeedReproducesEveryResultExactly) {
  const Context context = Ctx({"battery=0.2", "clutter=high", "light=dim"});
  const std::vector<CallRecord> first = Mission(11, context);
  ExpectSameRecords(first, Mission(11, context));
  // The context is bad enough that failures are reproduced too.
  EXPECT_GT(CountFailures(first), 0);
}

TEST(SimulatedNao, DifferentSeedsGiveDifferentDurations) {
  // Continuous noise: every duration differs.
  EXPECT_GT(CountDifferentDurations(Mission(1, {}), Mission(2, {})), 390);
}

TEST(SimulatedNao, EmpiricalSuccessRateMatchesGroundTruth) {
  ExpectSuccessRateMatchesTruth("raise(arms)", {}, 101);
  ExpectSuccessRateMatchesTruth("raise(arms)", Ctx({"battery=0.15", "clutter=high"}),
                                102);
  ExpectSuccessRateMatchesTruth("stand", Ctx({"floor=grass"}), 103);
  ExpectSuccessRateMatchesTruth("detect(ball)", Ctx({"light=dim"}), 104);
  ExpectSuccessRateMatchesTruth("look(left)", Ctx({"battery=0.05"}), 105);
}

// Successful durations of the arm, head and posture primitives are log-normal around
// the ground truth (ExpectDurationsFollowTruthLogNormal states the tolerance).
TEST(SimulatedNao, DurationsFollowTheGroundTruthLogNormal) {
  static constexpr const char* kPlan[] = {"raise(arms)",   "lower(arms)", "look(left)",
                                          "look(forward)", "sit",         "stand"};
  ExpectDurationsFollowTruthLogNormal(kPlan, Ctx({"battery=0.2", "floor=grass"}), 7,
                                      12000, 9000);
}

TEST(SimulatedNao, FailedMotionStallsPartWayWithAJustification) {
  VirtualClock clock;
  // p(raise(arms)) = 0.995 * 0.93 * 0.5 = 0.46 here: failures come quickly.
  SimulatedNao nao(clock, Exact(5), Ctx({"battery=0", "clutter=high"}));
  const double full_s =
      nao.ground_truth().MedianDurationS(Sig("raise(arms)"), nao.CurrentContext());
  for (int attempt = 0; attempt < 100; ++attempt) {
    const PrimitiveResult result = nao.Execute(Sig("raise(arms)"), {});
    if (result.outcome == Outcome::kSuccess) {
      ASSERT_EQ(nao.Execute(Sig("lower(arms)"), {}).outcome, Outcome::kSuccess);
      continue;
    }
    ASSERT_EQ(result.outcome, Outcome::kFailure);
    EXPECT_NE(result.justification.find("ShoulderPitch stalled at "), std::string::npos)
        << result.justification;
    EXPECT_NE(result.justification.find(" rad"), std::string::npos);
    EXPECT_GE(result.duration_s, 0.2 * full_s - 1e-9);
    EXPECT_LE(result.duration_s, 0.9 * full_s + 1e-9);
    const double pitch = nao.joint_state().angle(Joint::kLShoulderPitch);
    EXPECT_LT(pitch, 1.45);
    EXPECT_GT(pitch, -1.2);
    EXPECT_EQ(nao.Observe(T("down(arms)")), false);
    EXPECT_EQ(nao.Observe(T("up(arms)")), false);
    return;
  }
  FAIL() << "no failure in 100 attempts at p = 0.46";
}

TEST(SimulatedNao, FailedDetectionSaysWhatWasNotFound) {
  VirtualClock clock;
  SimulatedNao nao(clock, Exact(6), Ctx({"light=dark"}));
  const JointState before = nao.joint_state();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const PrimitiveResult result = nao.Execute(Sig("detect(ball)"), {});
    if (result.outcome == Outcome::kSuccess) continue;
    EXPECT_EQ(result.justification, "no ball detected (light=dark)");
    EXPECT_DOUBLE_EQ(result.duration_s, 1.5);  // the full scan, slowed by the dark
    EXPECT_EQ(nao.joint_state(), before);
    return;
  }
  FAIL() << "no failed detection in the dark in 100 attempts";
}

TEST(SimulatedNao, TargetOutsideLimitsFailsAtOnceNamingJointAndLimit) {
  VirtualClock clock;
  SimulatedNao::Options options = Exact();
  options.targets.look_up_pitch_rad = -0.8;
  SimulatedNao nao(clock, options);
  const JointState before = nao.joint_state();
  const PrimitiveResult result = nao.Execute(Sig("look(up)"), {});
  EXPECT_EQ(result.outcome, Outcome::kFailure);
  EXPECT_DOUBLE_EQ(result.duration_s, 0.0);
  EXPECT_NE(result.justification.find("HeadPitch"), std::string::npos)
      << result.justification;
  EXPECT_NE(result.justification.find("-0.672"), std::string::npos)
      << result.justification;
  EXPECT_DOUBLE_EQ(clock.NowS(), 0.0);
  EXPECT_EQ(nao.joint_state(), before);
}

TEST(SimulatedNao, UnknownPrimitiveFailsWithoutMoving) {
  VirtualClock clock;
  SimulatedNao nao(clock);
  const PrimitiveResult result = nao.Execute(Sig("raise(tail)"), {});
  EXPECT_EQ(result.outcome, Outcome::kFailure);
  EXPECT_NE(result.justification.find("tail"), std::string::npos);
  EXPECT_DOUBLE_EQ(clock.NowS(), 0.0);
}

TEST(SimulatedNao, StopAlreadyRequestedCancelsAtOnceOnAVirtualClock) {
  for (const char* primitive : {"raise(arms)", "grasp(toy)"}) {  // a grasp, too
    VirtualClock clock;
    SimulatedNao nao(clock, Exact());
    std::stop_source source;
    source.request_stop();
    const JointState before = nao.joint_state();
    const PrimitiveResult result = nao.Execute(Sig(primitive), source.get_token());
    EXPECT_EQ(result.outcome, Outcome::kCanceled) << primitive;
    EXPECT_DOUBLE_EQ(result.duration_s, 0.0) << primitive;
    EXPECT_EQ(nao.joint_state(), before) << primitive;
  }
}

// On a real clock a long motion (raise(arms) at 5 % of full speed, about 6.6 s) is
// stopped after about 0.1 s: it ends early, canceled, with the arms part-way up.
// Meanwhile other threads can read the state: the mutex is not held while sleeping.
TEST(SimulatedNao, StopRequestEndsALongMotionEarlyOnARealClock) {
  RealClock clock;
  SimulatedNao::Options options;
  options.speed_fraction = 0.05;
  SimulatedNao nao(clock, options, Ctx({"floor=carpet"}));
  std::stop_source source;
  std::jthread stopper([&source] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    source.request_stop();
  });
  std::atomic<bool> done = false;
  std::atomic<int> reads = 0;
  std::jthread reader([&] {
    while (!done) {
      EXPECT_EQ(nao.CurrentContext().ToString(), "floor=carpet");
      (void)nao.joint_state();
      ++reads;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  const double start_s = clock.NowS();
  const PrimitiveResult result = nao.Execute(Sig("raise(arms)"), source.get_token());
  const double elapsed_s = clock.NowS() - start_s;
  done = true;
  EXPECT_EQ(result.outcome, Outcome::kCanceled) << result.justification;
  EXPECT_GE(result.duration_s, 0.09);
  // Bounds that hold on a loaded machine (this one is shared): the stop lands after
  // 0.1 s, usually within milliseconds of it, and "early" means well before the 6.6 s
  // the motion takes unstopped: at most half of it.
  EXPECT_LT(result.duration_s, 3.3);
  EXPECT_LT(elapsed_s, 3.3);
  EXPECT_NE(result.justification.find("canceled"), std::string::npos);
  const double pitch = nao.joint_state().angle(Joint::kLShoulderPitch);
  EXPECT_LT(pitch, 1.45);  // moved a little ...
  // ... but less than half of the way from 1.45 rad (down) to -1.2 rad (raised).
  EXPECT_GT(pitch, (1.45 + -1.2) / 2.0);
  reader.join();
  EXPECT_GE(reads.load(), 1) << "the state was read while the motion ran";
}

TEST(SimulatedNao, ObservesTheWorldWithSeededDraws) {
  VirtualClock clock;
  SimulatedNao nao(clock, SimulatedNao::Options{}, Ctx({"light=dim"}));
  const double p = *nao.ground_truth().ObservationProbability(T("detected(ball)"),
                                                              nao.CurrentContext());
  constexpr int kDraws = 20000;
  int seen = 0;
  for (int i = 0; i < kDraws; ++i) seen += nao.Observe(T("detected(ball)")).value();
  // 4 binomial standard deviations, as for the success rates.
  EXPECT_NEAR(static_cast<double>(seen) / kDraws, p, 4 * std::sqrt(p * (1 - p) / kDraws));

  // The person stands 2 m away; the near/far threshold is 1.5 m: p(far) = 0.998, and
  // 1,000 draws lie within 4 binomial standard deviations (+-0.0057) of it.
  const double p_far =
      *nao.ground_truth().ObservationProbability(T("far(person)"), nao.CurrentContext());
  EXPECT_GT(p_far, 0.99);
  int far = 0;
  for (int i = 0; i < 1000; ++i) far += nao.Observe(T("far(person)")).value();
  EXPECT_GT(far, 980);
  EXPECT_NEAR(far / 1000.0, p_far, 4 * std::sqrt(p_far * (1 - p_far) / 1000));
  EXPECT_FALSE(nao.Observe(T("raining")));
  EXPECT_FALSE(nao.Observe(T("detected(unicorn)")));
  EXPECT_FALSE(nao.Observe(T("standing(someone_else)")));
  EXPECT_FALSE(nao.Observe(T("near(?who)")));
}

TEST(SimulatedNao, SetContextValidatesAndReplaces) {
  VirtualClock clock;
  SimulatedNao nao(clock, SimulatedNao::Options{}, Ctx({"light=dim"}));
  auto bad = nao.SetContext(Ctx({"floor=ice"}));
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("floor"), std::string::npos);
  EXPECT_EQ(nao.CurrentContext().ToString(), "light=dim");
  ASSERT_TRUE(nao.SetContext(Ctx({"battery=0.4", "floor=tile"})));
  EXPECT_EQ(nao.CurrentContext().ToString(), "battery=0.4,floor=tile");
}

TEST(SimulatedNao, StartsSittingWhenAsked) {
  VirtualClock clock;
  SimulatedNao::Options options;
  options.start_standing = false;
  SimulatedNao nao(clock, options);
  EXPECT_EQ(nao.Observe(T("sitting(self)")), true);
  EXPECT_EQ(nao.Observe(T("standing(self)")), false);
}

TEST(SimulatedNaoOptions, ValidateNamesTheBadField) {
  EXPECT_TRUE(SimulatedNao::Options{}.Validate());
  struct Case {
    const char* field;
    void (*spoil)(SimulatedNao::Options&);
  };
  const Case cases[] = {
      {"speed_fraction", [](SimulatedNao::Options& o) { o.speed_fraction = 0.0; }},
      {"speed_fraction", [](SimulatedNao::Options& o) { o.speed_fraction = 1.5; }},
      {"settle_s", [](SimulatedNao::Options& o) { o.settle_s = -0.1; }},
      {"duration_log_sd", [](SimulatedNao::Options& o) { o.duration_log_sd = NAN; }},
      {"detect_time_s", [](SimulatedNao::Options& o) { o.detect_time_s = 0.0; }},
      {"lowered_shoulder_pitch_rad",
       [](SimulatedNao::Options& o) { o.targets.lowered_shoulder_pitch_rad = 2.5; }},
      {"look_yaw_rad",
       [](SimulatedNao::Options& o) { o.targets.look_yaw_rad = INFINITY; }},
      {"ball_visible_probability",
       [](SimulatedNao::Options& o) { o.world.ball_visible_probability = 1.2; }},
      {"person_distance_m",
       [](SimulatedNao::Options& o) { o.world.person_distance_m = 0.0; }},
  };
  for (const Case& c : cases) {
    SimulatedNao::Options options;
    c.spoil(options);
    auto result = options.Validate();
    ASSERT_FALSE(result) << c.field;
    EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(result.error().message.find(c.field), std::string::npos)
        << result.error().message;
  }
}

// Other threads read while the executor's thread runs primitives (run under the
// sanitizer build to check for races).
TEST(SimulatedNao, ConcurrentReadsWhileExecuting) {
  VirtualClock clock;
  SimulatedNao nao(clock);
  std::atomic<bool> done = false;
  std::jthread reader([&] {
    while (!done) {
      (void)nao.CurrentContext();
      (void)nao.joint_state();
      (void)nao.execution_count();
    }
  });
  for (int i = 0; i < 2000; ++i) {
    (void)nao.Execute(Sig(i % 2 == 0 ? "look(left)" : "look(right)"), {});
  }
  done = true;
  EXPECT_EQ(nao.execution_count(), 2000u);
}

}  // namespace
}  // namespace selfassess
