// The whole-body primitives' kinematics: turn and walk (the gait), kick and wave plans,
// speak's speech time, and the standing posture turn, walk and kick need.
#include "nao/whole_body_motion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/nao/nao_test_support.h"

namespace selfassess {
namespace {

using nao_test_support::ExpectWithinLimitsThroughout;
using nao_test_support::PlanOf;

Primitive Parse(const char* text) {
  auto signature = Signature::Parse(text);
  EXPECT_TRUE(signature) << text;
  auto primitive = ParsePrimitive(*signature);
  EXPECT_TRUE(primitive) << text << ": " << primitive.error().message;
  return *primitive;
}

constexpr double kRoll = 0.3 * 4.16174;   // hip yaw-pitch and rolls at 0.3 of max
constexpr double kPitch = 0.3 * 6.40239;  // leg pitch joints
constexpr double kArm = 0.3 * 8.26797;    // shoulder pitch, elbow yaw
constexpr double kArmRoll = 0.3 * 7.19407;

class WholeBodyMotionTest : public testing::Test {
 protected:
  MotionPlan Plan(const char* text, const JointState& from) {
    return PlanOf(text, from, options_);
  }

  SimulatedNaoOptions options_;
  JointState standing_ = RestPosture(options_.targets, true);
  JointState sitting_ = RestPosture(options_.targets, false);
};

TEST_F(WholeBodyMotionTest, ParsesTheNewPrimitivesAndRejectsWrongArguments) {
  EXPECT_EQ(Parse("turn(left)").kind, PrimitiveKind::kTurn);
  EXPECT_EQ(Parse("turn(right)").argument, "right");
  EXPECT_EQ(Parse("walk(forward)").kind, PrimitiveKind::kWalk);
  EXPECT_EQ(Parse("walk(closer)").argument, "closer");
  EXPECT_EQ(Parse("kick(ball)").kind, PrimitiveKind::kKick);
  EXPECT_EQ(Parse("wave(leftarm)").kind, PrimitiveKind::kWave);
  EXPECT_EQ(Parse("wave(rightarm)").argument, "rightarm");
  EXPECT_EQ(Parse("speak(greeting)").kind, PrimitiveKind::kSpeak);
  EXPECT_EQ(Parse("speak(name)").argument, "name");
  EXPECT_EQ(ToString(PrimitiveKind::kKick), "kick");
  EXPECT_EQ(ToString(PrimitiveKind::kSpeak), "speak");
  for (const char* bad : {"turn(up)", "turn", "walk(backward)", "kick(person)", "kick",
                          "wave(arms)", "wave(tail)", "speak(poem)", "speak"}) {
    auto signature = Signature::Parse(bad);
    ASSERT_TRUE(signature) << bad;
    auto parsed = ParsePrimitive(*signature);
    ASSERT_FALSE(parsed) << bad;
    EXPECT_EQ(parsed.error().code, ErrorCode::kInvalidArgument) << bad;
  }
  auto kick = ParsePrimitive(*Signature::Parse("kick(person)"));
  EXPECT_NE(kick.error().message.find("ball"), std::string::npos);
  EXPECT_TRUE(NeedsStanding(PrimitiveKind::kWalk));
  EXPECT_FALSE(NeedsStanding(PrimitiveKind::kWave));
  EXPECT_TRUE(MovesNoJoint(PrimitiveKind::kSpeak));
  EXPECT_FALSE(MovesNoJoint(PrimitiveKind::kTurn));
}

TEST_F(WholeBodyMotionTest, TurnIsFourGaitStepsPacedByTheHipYawPitch) {
  for (const char* text : {"turn(left)", "turn(right)"}) {
    const MotionPlan plan = Plan(text, standing_);
    ASSERT_EQ(plan.segments.size(), 4u * kTurnSteps) << text;
    const double step = 2 * kGaitShiftRollRad / kRoll + 2 * 0.35 / kRoll;
    EXPECT_NEAR(plan.DurationS(), kTurnSteps * step + 0.2, 1e-12) << text;
    EXPECT_NEAR(plan.DurationS(), 3.08, 0.005) << text;  // nao.yaml's figure, 2 decimals
    // The body ends standing, feet together, and it passed through a lifted leg.
    EXPECT_TRUE(LegsAt(plan.StateAt(standing_, 1.0), kStandingLegs, 0.0)) << text;
    ExpectWithinLimitsThroughout(plan, standing_);
    const double lifted_at = (plan.segments[0].move_s + plan.segments[1].move_s) /
                             plan.DurationS();  // end of the first lift
    const JointState lifted = plan.StateAt(standing_, lifted_at);
    EXPECT_NEAR(lifted.angle(Joint::kLHipYawPitch), kTurnHipYawPitchRad, 1e-9) << text;
    const Joint swing_knee =
        std::string(text) == "turn(left)" ? Joint::kLKneePitch : Joint::kRKneePitch;
    EXPECT_NEAR(lifted.angle(swing_knee), kGaitLiftLegs.knee_pitch_rad, 1e-9) << text;
  }
}

TEST_F(WholeBodyMotionTest, WalkIsSevenGaitStepsPacedByTheKnee) {
  const MotionPlan forward = Plan("walk(forward)", standing_);
  const MotionPlan closer = Plan("walk(closer)", standing_);
  ASSERT_EQ(forward.segments.size(), 4u * kWalkSteps);
  const double step = 2 * kGaitShiftRollRad / kRoll + 2 * 0.5 / kPitch;
  EXPECT_NEAR(forward.DurationS(), kWalkSteps * step + 0.2, 1e-12);
  EXPECT_NEAR(forward.DurationS(), 4.97, 0.005);  // nao.yaml's figure, to 2 decimals
  EXPECT_DOUBLE_EQ(closer.DurationS(), forward.DurationS());
  EXPECT_TRUE(LegsAt(forward.StateAt(standing_, 1.0), kStandingLegs, 0.0));
  ExpectWithinLimitsThroughout(forward, standing_);
  // The first segment shifts the weight onto the right leg (the left swings first).
  EXPECT_DOUBLE_EQ(forward.segments[0].targets[0].angle_rad, -kGaitShiftRollRad);
  // Mid-step the legs are not in the standing posture.
  EXPECT_FALSE(LegsAt(forward.StateAt(standing_, 0.05), kStandingLegs));
  EXPECT_FALSE(forward.MovingJointsAt(standing_, 0.05).empty());
}

TEST_F(WholeBodyMotionTest, KickBalancesOnTheLeftLegAndKicksWithTheRight) {
  const MotionPlan plan = Plan("kick(ball)", standing_);
  ASSERT_EQ(plan.segments.size(), 5u);
  const double expected = kKickShiftRollRad / kRoll + 0.2 + 1.0 / kPitch + 1.3 / kPitch +
                          0.75 / kPitch + kKickShiftRollRad / kRoll + 0.2;
  EXPECT_NEAR(plan.DurationS(), expected, 1e-12);
  EXPECT_NEAR(plan.DurationS(), 2.39, 0.005);  // nao.yaml's figure, to 2 decimals
  ExpectWithinLimitsThroughout(plan, standing_);
  // After the chamber and the kick: right leg extended, left leg still standing.
  const double kicked_at = (plan.segments[0].move_s + plan.segments[0].settle_s +
                            plan.segments[1].move_s + plan.segments[2].move_s) /
                           plan.DurationS();
  const JointState kicked = plan.StateAt(standing_, kicked_at);
  EXPECT_NEAR(kicked.angle(Joint::kRKneePitch), kKickExtendLegs.knee_pitch_rad, 1e-9);
  EXPECT_NEAR(kicked.angle(Joint::kRHipPitch), kKickExtendLegs.hip_pitch_rad, 1e-9);
  EXPECT_DOUBLE_EQ(kicked.angle(Joint::kLKneePitch), kStandingLegs.knee_pitch_rad);
  EXPECT_NEAR(kicked.angle(Joint::kLHipRoll), kKickShiftRollRad, 1e-9);
  EXPECT_TRUE(LegsAt(plan.StateAt(standing_, 1.0), kStandingLegs, 0.0));
}

TEST_F(WholeBodyMotionTest, WaveMovesShoulderAndElbowAndReturnsTheArm) {
  const MotionPlan right = Plan("wave(rightarm)", standing_);
  ASSERT_EQ(right.segments.size(), 4u);
  const double up = (1.45 - kWaveShoulderPitchRad) / kArm;  // the shoulder paces it
  const double stroke = (kWaveElbowRollHighRad - kWaveElbowRollLowRad) / kArmRoll;
  EXPECT_NEAR(right.DurationS(), 2 * up + 2 * stroke + 0.2, 1e-12);
  EXPECT_NEAR(right.DurationS(), 2.17, 0.005);  // nao.yaml's figure, to 2 decimals
  ExpectWithinLimitsThroughout(right, standing_);
  const double raised_at = right.segments[0].move_s / right.DurationS();
  const JointState raised = right.StateAt(standing_, raised_at);
  EXPECT_NEAR(raised.angle(Joint::kRShoulderPitch), kWaveShoulderPitchRad, 1e-9);
  EXPECT_NEAR(raised.angle(Joint::kRShoulderRoll), -kWaveShoulderRollRad, 1e-9);
  EXPECT_NEAR(raised.angle(Joint::kRElbowRoll), kWaveElbowRollHighRad, 1e-9);
  EXPECT_DOUBLE_EQ(raised.angle(Joint::kLShoulderPitch), 1.45);  // the other arm rests
  EXPECT_EQ(right.StateAt(standing_, 1.0), standing_);           // back where it was

  const MotionPlan left = Plan("wave(leftarm)", standing_);
  EXPECT_NEAR(left.DurationS(), right.DurationS(), 1e-12);
  ExpectWithinLimitsThroughout(left, standing_);
  EXPECT_NEAR(left.StateAt(standing_, raised_at).angle(Joint::kLElbowRoll),
              -kWaveElbowRollHighRad, 1e-9);

  // From a raised arm the wave ends with the arm raised again.
  JointState arm_up = standing_;
  ASSERT_TRUE(arm_up.Set(Joint::kRShoulderPitch, -1.2));
  const MotionPlan from_up = Plan("wave(rightarm)", arm_up);
  EXPECT_DOUBLE_EQ(from_up.StateAt(arm_up, 1.0).angle(Joint::kRShoulderPitch), -1.2);
  EXPECT_LT(from_up.DurationS(), right.DurationS());  // a shorter way up and back
}

TEST_F(WholeBodyMotionTest, SpeakTakesTheSpeechTimeAndMovesNothing) {
  options_.speech_time_s = 1.25;
  const MotionPlan plan = Plan("speak(greeting)", standing_);
  EXPECT_DOUBLE_EQ(plan.DurationS(), 1.25);
  EXPECT_EQ(plan.StateAt(standing_, 1.0), standing_);
  EXPECT_TRUE(plan.MovingJointsAt(standing_, 0.5).empty());
  EXPECT_TRUE(PlanMotion(Parse("speak(name)"), sitting_, options_));  // any posture
}

TEST_F(WholeBodyMotionTest, TurnWalkAndKickNeedTheStandingPosture) {
  for (const char* text : {"turn(left)", "walk(forward)", "walk(closer)", "kick(ball)"}) {
    auto plan = PlanMotion(Parse(text), sitting_, options_);
    ASSERT_FALSE(plan) << text;
    EXPECT_EQ(plan.error().code, ErrorCode::kFailedPrecondition) << text;
    EXPECT_NE(plan.error().message.find("standing"), std::string::npos)
        << plan.error().message;
  }
  // A wave works sitting.
  EXPECT_TRUE(PlanMotion(Parse("wave(leftarm)"), sitting_, options_));
}

// The rolls the gait moves are part of the posture: a body stopped mid-shift is not
// standing, and stand brings the rolls back (at the same time as nothing else moves).
TEST_F(WholeBodyMotionTest, StandBringsTheRollsBack) {
  JointState shifted = standing_;
  for (const JointTarget& target : WeightShiftTargets(true, kGaitShiftRollRad))
    ASSERT_TRUE(shifted.Set(target.joint, target.angle_rad));
  EXPECT_FALSE(LegsAt(shifted, kStandingLegs));
  auto stand = PlanMotion(Parse("stand"), shifted, options_);
  ASSERT_TRUE(stand);
  EXPECT_TRUE(LegsAt(stand->StateAt(shifted, 1.0), kStandingLegs, 0.0));
  EXPECT_DOUBLE_EQ(stand->StateAt(shifted, 1.0).angle(Joint::kLHipRoll), 0.0);
  // From the usual postures stand and sit move the six pitch joints only.
  auto sit = PlanMotion(Parse("sit"), standing_, options_);
  ASSERT_TRUE(sit);
  EXPECT_EQ(sit->segments[0].targets.size(), 6u);
}

TEST_F(WholeBodyMotionTest, SpeedFractionScalesTheGait) {
  SimulatedNaoOptions fast = options_;
  fast.speed_fraction = 0.6;
  fast.settle_s = 0.0;
  options_.settle_s = 0.0;
  auto slow_plan = PlanMotion(Parse("walk(forward)"), standing_, options_);
  auto fast_plan = PlanMotion(Parse("walk(forward)"), standing_, fast);
  ASSERT_TRUE(slow_plan && fast_plan);
  EXPECT_NEAR(slow_plan->DurationS() / fast_plan->DurationS(), 2.0, 1e-12);
}

}  // namespace
}  // namespace selfassess
