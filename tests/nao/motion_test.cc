#include "nao/motion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/nao/nao_test_support.h"

namespace selfassess {
namespace {

using nao_test_support::Sig;

Primitive Parse(const char* text) {
  auto primitive = ParsePrimitive(Sig(text));
  EXPECT_TRUE(primitive) << text << ": " << primitive.error().message;
  return *primitive;
}

TEST(Motion, ParsesEveryPrimitive) {
  EXPECT_EQ(Parse("raise(arms)").kind, PrimitiveKind::kRaise);
  EXPECT_EQ(Parse("raise(leftarm)").argument, "leftarm");
  EXPECT_EQ(Parse("lower(rightarm)").kind, PrimitiveKind::kLower);
  for (const char* text :
       {"look(left)", "look(right)", "look(forward)", "look(up)", "look(down)"}) {
    EXPECT_EQ(Parse(text).kind, PrimitiveKind::kLook) << text;
  }
  EXPECT_EQ(Parse("stand").kind, PrimitiveKind::kStand);
  EXPECT_EQ(Parse("sit").kind, PrimitiveKind::kSit);
  EXPECT_EQ(Parse("detect(ball)").argument, "ball");
  EXPECT_EQ(Parse("detect(person)").kind, PrimitiveKind::kDetect);
  EXPECT_EQ(ToString(PrimitiveKind::kLook), "look");
}

TEST(Motion, RejectsUnknownNamesAritiesAndArguments) {
  auto unknown = ParsePrimitive(Sig("fly(away)"));
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().code, ErrorCode::kNotFound);
  EXPECT_NE(unknown.error().message.find("fly"), std::string::npos);

  auto tail = ParsePrimitive(Sig("raise(tail)"));
  ASSERT_FALSE(tail);
  EXPECT_EQ(tail.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(tail.error().message.find("tail"), std::string::npos);
  EXPECT_NE(tail.error().message.find("arms, leftarm, rightarm"), std::string::npos);

  for (const char* bad :
       {"look(sideways)", "look", "look(left,right)", "stand(now)", "sit(1)",
        "detect(unicorn)", "raise(\"arms\")", "raise(arms(x))"}) {
    EXPECT_FALSE(ParsePrimitive(Sig(bad))) << bad;
  }
}

TEST(Motion, RestPostureIsTheDemoStart) {
  const JointState rest = RestPosture(PrimitiveTargets{}, /*standing=*/true);
  EXPECT_DOUBLE_EQ(rest.angle(Joint::kLShoulderPitch), 1.45);
  EXPECT_DOUBLE_EQ(rest.angle(Joint::kRShoulderPitch), 1.45);
  EXPECT_DOUBLE_EQ(rest.angle(Joint::kHeadYaw), 0.0);
  EXPECT_DOUBLE_EQ(rest.angle(Joint::kHeadPitch), 0.0);
  EXPECT_TRUE(LegsAt(rest, kStandingLegs));
  EXPECT_FALSE(LegsAt(rest, kSittingLegs));
  EXPECT_TRUE(LegsAt(RestPosture(PrimitiveTargets{}, false), kSittingLegs));
}

TEST(Motion, RaiseArmsIsPacedByTheShoulderSpeed) {
  SimulatedNaoOptions options;
  const JointState rest = RestPosture(options.targets, true);
  auto plan = PlanMotion(Parse("raise(arms)"), rest, options);
  ASSERT_TRUE(plan) << plan.error().message;
  ASSERT_EQ(plan->segments.size(), 1u);
  EXPECT_EQ(plan->segments[0].targets.size(), 2u);
  const double expected = (1.45 + 1.2) / (0.3 * 8.26797) + 0.2;
  EXPECT_NEAR(plan->DurationS(), expected, 1e-12);

  const JointState end = plan->StateAt(rest, 1.0);
  EXPECT_DOUBLE_EQ(end.angle(Joint::kLShoulderPitch), -1.2);
  EXPECT_DOUBLE_EQ(end.angle(Joint::kRShoulderPitch), -1.2);
  EXPECT_DOUBLE_EQ(end.angle(Joint::kHeadYaw), 0.0);  // untouched
  EXPECT_EQ(plan->StateAt(rest, 0.0), rest);

  // Halfway through the move (not the settle) the shoulders are halfway.
  const double half_move = 0.5 * plan->segments[0].move_s / plan->DurationS();
  EXPECT_NEAR(plan->StateAt(rest, half_move).angle(Joint::kLShoulderPitch), 0.125, 1e-9);
  EXPECT_EQ(plan->MovingJointsAt(rest, half_move).size(), 2u);
}

TEST(Motion, RaisingOneArmMovesOnlyItsShoulder) {
  SimulatedNaoOptions options;
  const JointState rest = RestPosture(options.targets, true);
  auto plan = PlanMotion(Parse("raise(leftarm)"), rest, options);
  ASSERT_TRUE(plan);
  const JointState end = plan->StateAt(rest, 1.0);
  EXPECT_DOUBLE_EQ(end.angle(Joint::kLShoulderPitch), -1.2);
  EXPECT_DOUBLE_EQ(end.angle(Joint::kRShoulderPitch), 1.45);
}

TEST(Motion, LookTargetsAndDurations) {
  SimulatedNaoOptions options;
  const JointState rest = RestPosture(options.targets, true);
  struct Case {
    const char* text;
    double yaw;
    double pitch;
  };
  for (Case c : {Case{"look(left)", 1.0, 0.0}, Case{"look(right)", -1.0, 0.0},
                 Case{"look(forward)", 0.0, 0.0}, Case{"look(up)", 0.0, -0.5},
                 Case{"look(down)", 0.0, 0.45}}) {
    auto plan = PlanMotion(Parse(c.text), rest, options);
    ASSERT_TRUE(plan) << c.text;
    const JointState end = plan->StateAt(rest, 1.0);
    EXPECT_DOUBLE_EQ(end.angle(Joint::kHeadYaw), c.yaw) << c.text;
    EXPECT_DOUBLE_EQ(end.angle(Joint::kHeadPitch), c.pitch) << c.text;
    const double expected =
        std::max(std::abs(c.yaw) / (0.3 * 8.26797), std::abs(c.pitch) / (0.3 * 7.19407)) +
        0.2;
    EXPECT_NEAR(plan->DurationS(), expected, 1e-12) << c.text;
  }
}

TEST(Motion, StandAndSitGoThroughTheCrouch) {
  SimulatedNaoOptions options;
  const JointState sitting = RestPosture(options.targets, false);
  auto stand = PlanMotion(Parse("stand"), sitting, options);
  ASSERT_TRUE(stand);
  ASSERT_EQ(stand->segments.size(), 2u);
  EXPECT_TRUE(LegsAt(stand->StateAt(sitting, 1.0), kStandingLegs, 0.0));
  const double speed = 0.3 * 6.40239;
  const double expected = (2.05 - 0.30) / speed + 0.2 + (2.05 - 0.70) / speed + 0.2;
  EXPECT_NEAR(stand->DurationS(), expected, 1e-12);
  EXPECT_GT(stand->DurationS(), 1.8);
  EXPECT_LT(stand->DurationS(), 4.0);
  // At the end of the first segment the legs are in the crouch.
  const double first =
      (stand->segments[0].move_s + stand->segments[0].settle_s) / stand->DurationS();
  EXPECT_TRUE(LegsAt(stand->StateAt(sitting, first), kCrouchLegs, 1e-9));

  const JointState standing = RestPosture(options.targets, true);
  auto sit = PlanMotion(Parse("sit"), standing, options);
  ASSERT_TRUE(sit);
  EXPECT_TRUE(LegsAt(sit->StateAt(standing, 1.0), kSittingLegs, 0.0));
  EXPECT_NEAR(sit->DurationS(), expected, 1e-12);

  // Standing up when already standing only settles.
  auto again = PlanMotion(Parse("stand"), standing, options);
  ASSERT_TRUE(again);
  EXPECT_DOUBLE_EQ(again->DurationS(), 0.2);
  EXPECT_TRUE(again->MovingJointsAt(standing, 0.5).empty());
}

TEST(Motion, DetectTakesItsProcessingTimeAndMovesNothing) {
  SimulatedNaoOptions options;
  options.detect_time_s = 0.7;
  const JointState rest = RestPosture(options.targets, true);
  auto plan = PlanMotion(Parse("detect(ball)"), rest, options);
  ASSERT_TRUE(plan);
  EXPECT_DOUBLE_EQ(plan->DurationS(), 0.7);
  EXPECT_EQ(plan->StateAt(rest, 1.0), rest);
}

TEST(Motion, SpeedFractionScalesTheMove) {
  SimulatedNaoOptions slow;
  slow.speed_fraction = 0.1;
  slow.settle_s = 0.0;
  SimulatedNaoOptions fast = slow;
  fast.speed_fraction = 0.5;
  const JointState rest = RestPosture(slow.targets, true);
  auto slow_plan = PlanMotion(Parse("look(left)"), rest, slow);
  auto fast_plan = PlanMotion(Parse("look(left)"), rest, fast);
  ASSERT_TRUE(slow_plan && fast_plan);
  EXPECT_NEAR(slow_plan->DurationS() / fast_plan->DurationS(), 5.0, 1e-12);
}

TEST(Motion, TargetOutsideLimitsIsAnErrorNotClamped) {
  SimulatedNaoOptions options;
  options.targets.look_up_pitch_rad = -0.8;  // HeadPitch goes only to -0.672
  const JointState rest = RestPosture(options.targets, true);
  auto plan = PlanMotion(Parse("look(up)"), rest, options);
  ASSERT_FALSE(plan);
  EXPECT_EQ(plan.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(plan.error().message.find("HeadPitch"), std::string::npos);
  EXPECT_NE(plan.error().message.find("-0.672"), std::string::npos);
  EXPECT_TRUE(PlanMotion(Parse("look(down)"), rest, options));
}

}  // namespace
}  // namespace selfassess
