// The manipulation primitives grasp(object) and release(object): their plans (the
// reach, the hand opening and closing on the object, the lift, the way back to rest),
// and the simulated Nao running them: effects on the hand joint, durations, failures
// that close on nothing, determinism, the fixed draws, and empirical success rates.
#include "nao/manipulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <stop_token>
#include <string>
#include <vector>

#include "nao/sim_nao.h"
#include "tests/nao/nao_test_support.h"

namespace selfassess {
namespace {

using nao_test_support::CallRecord;
using nao_test_support::CountDifferentDurations;
using nao_test_support::CountFailures;
using nao_test_support::Ctx;
using nao_test_support::Exact;
using nao_test_support::ExpectSameRecords;
using nao_test_support::ExpectSuccessRateMatchesTruth;
using nao_test_support::ExpectWithinLimitsThroughout;
using nao_test_support::NoiseOfCallAfter;
using nao_test_support::PlanOf;
using nao_test_support::RunMission;
using nao_test_support::Sig;
using nao_test_support::T;

constexpr double kArm = 0.3 * 8.26797;      // shoulder pitch at 0.3 of max
constexpr double kArmRoll = 0.3 * 7.19407;  // elbow roll, head pitch
constexpr double kHand = 0.3 * 8.33;        // hand opening per second

class ManipulationPlanTest : public testing::Test {
 protected:
  MotionPlan Plan(const char* text, const JointState& from) {
    return PlanOf(text, from, options_);
  }

  // The expected grasp duration from rest, closing the hand to `grip`.
  static double GraspFromRestS(double grip) {
    const double look = 0.45 / kArmRoll;
    const double reach = (1.45 - 0.30) / kArm;  // the shoulder paces the reach
    const double approach = (1.00 - 0.30) / kArmRoll;
    const double close = (1.0 - grip) / kHand;
    const double lift = 0.45 / kArmRoll;  // the head, back up, paces the lift
    return look + 1.0 + reach + approach + 0.2 + close + 0.2 + lift + 0.2;
  }

  SimulatedNaoOptions options_;
  JointState rest_ = RestPosture(options_.targets, true);
};

TEST_F(ManipulationPlanTest, HandsAreJointsClosedAtRest) {
  for (Joint hand : {Joint::kLHand, Joint::kRHand}) {
    EXPECT_DOUBLE_EQ(SpecOf(hand).min_rad, 0.0) << ToString(hand);
    EXPECT_DOUBLE_EQ(SpecOf(hand).max_rad, 1.0) << ToString(hand);
    EXPECT_NEAR(SpecOf(hand).max_speed_rad_s, 8.33, 1e-12) << ToString(hand);
    EXPECT_DOUBLE_EQ(rest_.angle(hand), kHandClosed) << ToString(hand);
  }
  EXPECT_EQ(*ParseJoint("RHand"), Joint::kRHand);
  EXPECT_EQ(ToString(Joint::kLHand), "LHand");
  JointState state;
  EXPECT_FALSE(state.Set(Joint::kRHand, 1.2));  // the opening is in [0, 1]
  EXPECT_FALSE(state.Set(Joint::kRHand, -0.1));
}

TEST_F(ManipulationPlanTest, ParsesGraspablesOnly) {
  for (const char* text : {"grasp(cup)", "grasp(ball)", "grasp(toy)"}) {
    auto primitive = ParsePrimitive(Sig(text));
    ASSERT_TRUE(primitive) << text;
    EXPECT_EQ(primitive->kind, PrimitiveKind::kGrasp);
  }
  EXPECT_EQ(ParsePrimitive(Sig("release(toy)"))->kind, PrimitiveKind::kRelease);
  EXPECT_EQ(ToString(PrimitiveKind::kGrasp), "grasp");
  EXPECT_EQ(ToString(PrimitiveKind::kRelease), "release");
  auto table = ParsePrimitive(Sig("grasp(table)"));
  ASSERT_FALSE(table);
  EXPECT_EQ(table.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(table.error().message.find("cup, ball, toy"), std::string::npos)
      << table.error().message;
  for (const char* bad : {"grasp", "grasp(cup,ball)", "release(person)", "release"}) {
    EXPECT_FALSE(ParsePrimitive(Sig(bad))) << bad;
  }
  EXPECT_FALSE(MovesNoJoint(PrimitiveKind::kGrasp));
  EXPECT_FALSE(NeedsStanding(PrimitiveKind::kGrasp));
  EXPECT_FALSE(NeedsStanding(PrimitiveKind::kRelease));
}

TEST_F(ManipulationPlanTest, GraspOpensTheHandOnTheReachAndClosesItOnTheObject) {
  const MotionPlan plan = Plan("grasp(cup)", rest_);
  ASSERT_EQ(plan.segments.size(), 6u);
  EXPECT_TRUE(plan.segments[1].targets.empty());  // the camera locates the cup
  EXPECT_DOUBLE_EQ(plan.segments[1].move_s, 1.0);
  EXPECT_NEAR(plan.DurationS(), GraspFromRestS(0.35), 1e-12);
  EXPECT_NEAR(plan.DurationS(), 3.07, 0.005);  // nao.yaml's figure, to 2 decimals

  // After look, locate and reach: the arm forward and the hand wide open.
  double reached_s = 0.0;
  for (int i = 0; i < 3; ++i) reached_s += plan.segments[i].move_s + plan.segments[i].settle_s;
  const JointState reaching = plan.StateAt(rest_, reached_s / plan.DurationS());
  EXPECT_NEAR(reaching.angle(Joint::kRHand), kHandOpen, 1e-9);
  EXPECT_NEAR(reaching.angle(Joint::kRShoulderPitch), kGraspReachShoulderPitchRad, 1e-9);
  EXPECT_NEAR(reaching.angle(Joint::kHeadPitch), 0.45, 1e-9);  // looking at the cup

  // At the end: the hand closed on the cup, the cup lifted, the head back.
  const JointState end = plan.StateAt(rest_, 1.0);
  EXPECT_DOUBLE_EQ(end.angle(Joint::kRHand), GripOpeningOf("cup"));
  EXPECT_DOUBLE_EQ(end.angle(Joint::kRHand), 0.35);
  EXPECT_DOUBLE_EQ(end.angle(Joint::kRShoulderPitch), kGraspLiftShoulderPitchRad);
  EXPECT_DOUBLE_EQ(end.angle(Joint::kRElbowRoll), kGraspReachElbowRollRad);
  EXPECT_DOUBLE_EQ(end.angle(Joint::kHeadPitch), 0.0);
  EXPECT_DOUBLE_EQ(end.angle(Joint::kHeadYaw), 0.0);
  // The left arm and hand, the legs and the rest of the right arm do not move.
  for (Joint joint : {Joint::kLShoulderPitch, Joint::kLHand, Joint::kRShoulderRoll,
                      Joint::kRElbowYaw, Joint::kRKneePitch}) {
    EXPECT_DOUBLE_EQ(end.angle(joint), rest_.angle(joint)) << ToString(joint);
  }
  ExpectWithinLimitsThroughout(plan, rest_);
}

TEST_F(ManipulationPlanTest, EachObjectHasItsGripAndDuration) {
  EXPECT_DOUBLE_EQ(GripOpeningOf("ball"), 0.45);
  EXPECT_DOUBLE_EQ(GripOpeningOf("toy"), 0.20);
  for (const char* object : {"cup", "ball", "toy"}) {
    const std::string text = std::string("grasp(") + object + ")";
    const MotionPlan plan = Plan(text.c_str(), rest_);
    EXPECT_NEAR(plan.DurationS(), GraspFromRestS(GripOpeningOf(object)), 1e-12) << object;
    EXPECT_DOUBLE_EQ(plan.StateAt(rest_, 1.0).angle(Joint::kRHand), GripOpeningOf(object));
  }
  // The figures nao/library/nao.yaml quotes, to two decimals: half a unit, 0.005.
  EXPECT_NEAR(Plan("grasp(ball)", rest_).DurationS(), 3.03, 0.005);
  EXPECT_NEAR(Plan("grasp(toy)", rest_).DurationS(), 3.13, 0.005);
}

TEST_F(ManipulationPlanTest, GraspReturnsTheHeadWhereItWas) {
  JointState looking_left = rest_;
  ASSERT_TRUE(looking_left.Set(Joint::kHeadYaw, 1.0));
  const MotionPlan plan = Plan("grasp(ball)", looking_left);
  const JointState end = plan.StateAt(looking_left, 1.0);
  EXPECT_DOUBLE_EQ(end.angle(Joint::kHeadYaw), 1.0);
  EXPECT_DOUBLE_EQ(end.angle(Joint::kHeadPitch), 0.0);
  // Looking at the ball in front first: the yaw back to 0 (1.0 rad) paces the look.
  EXPECT_NEAR(plan.segments[0].move_s, 1.0 / kArm, 1e-12);
}

TEST_F(ManipulationPlanTest, ReleasePutsTheObjectDownAndTheArmBackAtRest) {
  const JointState holding = Plan("grasp(cup)", rest_).StateAt(rest_, 1.0);
  const MotionPlan plan = Plan("release(cup)", holding);
  ASSERT_EQ(plan.segments.size(), 4u);
  const double expected = (0.30 - 0.10) / kArm + 0.2 + (1.0 - 0.35) / kHand +
                          (1.00 - 0.30) / kArmRoll + (1.45 - 0.30) / kArm + 0.2;
  EXPECT_NEAR(plan.DurationS(), expected, 1e-12);
  EXPECT_NEAR(plan.DurationS(), 1.53, 0.005);  // nao.yaml's figure, to 2 decimals
  // The hand is open once the cup is down, closed again at rest.
  const double opened_s = plan.segments[0].move_s + plan.segments[0].settle_s +
                          plan.segments[1].move_s;
  EXPECT_NEAR(plan.StateAt(holding, opened_s / plan.DurationS()).angle(Joint::kRHand),
              kHandOpen, 1e-9);
  EXPECT_EQ(plan.StateAt(holding, 1.0), rest_);
  ExpectWithinLimitsThroughout(plan, holding);
}

TEST_F(ManipulationPlanTest, MisconfiguredLookDownRejectsTheGrasp) {
  options_.targets.look_down_pitch_rad = 0.8;
  auto plan = PlanMotion(*ParsePrimitive(Sig("grasp(cup)")), rest_, options_);
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(plan.error().message.find("HeadPitch"), std::string::npos);
  EXPECT_TRUE(PlanMotion(*ParsePrimitive(Sig("release(cup)")), rest_, options_));
}

TEST(SimulatedNaoManipulation, CanExecuteGraspAndReleaseOfGraspablesOnly) {
  VirtualClock clock;
  SimulatedNao nao(clock);
  for (const char* good : {"grasp(cup)", "grasp(ball)", "grasp(toy)", "release(cup)",
                           "release(ball)", "release(toy)"}) {
    EXPECT_TRUE(nao.CanExecute(Sig(good))) << good;
  }
  for (const char* bad : {"grasp(table)", "grasp(person)", "grasp", "grasp(cup,ball)",
                          "release(table)", "release"}) {
    EXPECT_FALSE(nao.CanExecute(Sig(bad))) << bad;
  }
}

// A successful grasp leaves the hand closed on the cup; release puts it down and the
// whole body is back at rest. Without noise each takes its kinematic time.
TEST(SimulatedNaoManipulation, GraspHoldsTheObjectAndReleasePutsItDown) {
  VirtualClock clock;
  SimulatedNao nao(clock, Exact(41));
  const JointState rest = nao.joint_state();
  const GroundTruth& truth = nao.ground_truth();
  for (int attempt = 0; attempt < 20; ++attempt) {
    const double expected_s = truth.MedianDurationS(Sig("grasp(cup)"), {}, nao.joint_state());
    const double start_s = clock.NowS();
    const PrimitiveResult grasp = nao.Execute(Sig("grasp(cup)"), {});
    EXPECT_NEAR(grasp.duration_s, expected_s, 1e-12);
    EXPECT_NEAR(clock.NowS() - start_s, grasp.duration_s, 1e-9);
    if (grasp.outcome != Outcome::kSuccess) continue;  // p = 0.85
    EXPECT_TRUE(grasp.justification.empty());
    EXPECT_DOUBLE_EQ(nao.joint_state().angle(Joint::kRHand), 0.35);
    EXPECT_DOUBLE_EQ(nao.joint_state().angle(Joint::kRShoulderPitch),
                     kGraspLiftShoulderPitchRad);
    EXPECT_EQ(nao.Observe(T("looking(forward)")), true);
    EXPECT_EQ(nao.Observe(T("standing(self)")), true);
    EXPECT_EQ(nao.Observe(T("holding(cup)")), std::nullopt);  // not a body condition

    for (int put = 0; put < 20; ++put) {
      const double release_s =
          truth.MedianDurationS(Sig("release(cup)"), {}, nao.joint_state());
      const PrimitiveResult release = nao.Execute(Sig("release(cup)"), {});
      EXPECT_NEAR(release.duration_s, release_s, 1e-12);
      if (release.outcome != Outcome::kSuccess) continue;  // p = 0.99
      EXPECT_EQ(nao.joint_state(), rest);
      return;
    }
    FAIL() << "no successful release in 20 attempts at p = 0.99";
  }
  FAIL() << "no successful grasp in 20 attempts at p = 0.85";
}

// A failed grasp takes its full time and closes on nothing: the hand ends fully
// closed, the justification names the object and the context.
TEST(SimulatedNaoManipulation, FailedGraspClosesOnNothing) {
  VirtualClock clock;
  SimulatedNao nao(clock, Exact(42), Ctx({"clutter=high"}));  // p = 0.85 * 0.7
  const GroundTruth& truth = nao.ground_truth();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const JointState from = nao.joint_state();
    const PrimitiveResult result = nao.Execute(Sig("grasp(cup)"), {});
    if (result.outcome == Outcome::kSuccess) {
      ASSERT_TRUE(nao.SetContext({}));
      while (nao.Execute(Sig("release(cup)"), {}).outcome != Outcome::kSuccess) {
      }
      ASSERT_TRUE(nao.SetContext(Ctx({"clutter=high"})));
      continue;
    }
    ASSERT_EQ(result.outcome, Outcome::kFailure);
    EXPECT_EQ(result.justification,
              "grasp(cup): the hand closed on nothing: cup slipped (clutter=high)");
    EXPECT_NEAR(result.duration_s,
                truth.MedianDurationS(Sig("grasp(cup)"), nao.CurrentContext(), from),
                1e-12);
    const JointState end = nao.joint_state();
    EXPECT_DOUBLE_EQ(end.angle(Joint::kRHand), kHandClosed);
    EXPECT_DOUBLE_EQ(end.angle(Joint::kRShoulderPitch), kGraspLiftShoulderPitchRad);
    EXPECT_EQ(nao.Observe(T("looking(forward)")), true);
    return;
  }
  FAIL() << "no failed grasp in 100 attempts at p = 0.595";
}

TEST(SimulatedNaoManipulation, FailedReleaseSaysWhatWentWrong) {
  VirtualClock clock;
  SimulatedNao nao(clock, Exact(43), Ctx({"battery=0"}));  // p = 0.99 * 0.5
  for (int attempt = 0; attempt < 100; ++attempt) {
    const PrimitiveResult result = nao.Execute(Sig("release(ball)"), {});
    if (result.outcome == Outcome::kSuccess) continue;
    EXPECT_EQ(result.justification,
              "release(ball): the ball fell over as the hand let go (battery=0)");
    EXPECT_DOUBLE_EQ(nao.joint_state().angle(Joint::kRHand), kHandClosed);
    return;
  }
  FAIL() << "no failed release in 100 attempts at p = 0.495";
}

// Grasp and release take the same four draws as every other call: the call after
// them sees the same noise.
TEST(SimulatedNaoManipulation, GraspAndReleaseTakeTheSameDraws) {
  const char* middles[] = {"look(left)", "grasp(cup)", "grasp(toy)", "release(ball)",
                           "grasp(table)"};
  const Context context = Ctx({"clutter=high", "light=dark"});
  std::vector<double> noise;  // log(duration / median) of the call after the middle one
  for (const char* middle : middles) noise.push_back(NoiseOfCallAfter(middle, 51, context));
  for (std::size_t i = 1; i < noise.size(); ++i) {
    EXPECT_NEAR(noise[i], noise[0], 1e-12) << middles[i];
  }
}

// 320 calls of grasp and release among other primitives, without observations.
std::vector<CallRecord> Mission(std::uint64_t seed) {
  static constexpr const char* kPlan[] = {"grasp(cup)",  "release(cup)",  "look(left)",
                                          "grasp(ball)", "wave(leftarm)", "release(ball)",
                                          "grasp(toy)",  "release(toy)"};
  return RunMission(seed, Ctx({"battery=0.2", "clutter=medium", "light=dim"}), kPlan, {},
                    320);
}

TEST(SimulatedNaoManipulation, SameSeedReproducesEveryResultExactly) {
  const std::vector<CallRecord> first = Mission(61);
  ExpectSameRecords(first, Mission(61));
  EXPECT_GT(CountFailures(first), 20);  // grasps fail about 40 % of the time here
  EXPECT_GT(CountDifferentDurations(first, Mission(62)), 300);
}

TEST(SimulatedNaoManipulation, EmpiricalSuccessRatesMatchGroundTruth) {
  ExpectSuccessRateMatchesTruth("grasp(cup)", {}, 301);
  ExpectSuccessRateMatchesTruth("grasp(cup)", Ctx({"clutter=high", "light=dim"}), 302);
  ExpectSuccessRateMatchesTruth("grasp(ball)", Ctx({"light=dark"}), 303);
  ExpectSuccessRateMatchesTruth("grasp(toy)", Ctx({"battery=0.1", "clutter=medium"}),
                                304);
  ExpectSuccessRateMatchesTruth("release(cup)", {}, 305);
}

}  // namespace
}  // namespace selfassess
