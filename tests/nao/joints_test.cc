#include "nao/joints.h"

#include <gtest/gtest.h>

#include <limits>

namespace selfassess {
namespace {

TEST(Joints, DocumentedLimitsAndSpeeds) {
  EXPECT_DOUBLE_EQ(SpecOf(Joint::kHeadYaw).min_rad, -2.0857);
  EXPECT_DOUBLE_EQ(SpecOf(Joint::kHeadYaw).max_rad, 2.0857);
  EXPECT_DOUBLE_EQ(SpecOf(Joint::kHeadPitch).min_rad, -0.6720);
  EXPECT_DOUBLE_EQ(SpecOf(Joint::kHeadPitch).max_rad, 0.5149);
  EXPECT_DOUBLE_EQ(SpecOf(Joint::kLShoulderRoll).min_rad, -0.3142);
  EXPECT_DOUBLE_EQ(SpecOf(Joint::kLShoulderRoll).max_rad, 1.3265);
  EXPECT_DOUBLE_EQ(SpecOf(Joint::kRShoulderRoll).min_rad, -1.3265);
  EXPECT_DOUBLE_EQ(SpecOf(Joint::kRShoulderRoll).max_rad, 0.3142);
  EXPECT_DOUBLE_EQ(SpecOf(Joint::kLElbowRoll).max_rad, -0.0349);
  EXPECT_DOUBLE_EQ(SpecOf(Joint::kRElbowRoll).min_rad, 0.0349);
  EXPECT_DOUBLE_EQ(SpecOf(Joint::kLWristYaw).max_rad, 1.8238);
  // The speeds nao/library/nao.yaml quotes, to two decimals: half a unit, 0.005.
  EXPECT_NEAR(SpecOf(Joint::kHeadYaw).max_speed_rad_s, 8.27, 0.005);
  EXPECT_NEAR(SpecOf(Joint::kHeadPitch).max_speed_rad_s, 7.19, 0.005);
  for (const JointSpec& spec : AllJoints()) {
    EXPECT_LT(spec.min_rad, spec.max_rad) << spec.name;
    EXPECT_GT(spec.max_speed_rad_s, 1.0) << spec.name;
    EXPECT_LT(spec.max_speed_rad_s, 30.0) << spec.name;
  }
}

TEST(Joints, NamesRoundTrip) {
  EXPECT_EQ(AllJoints().size(), kJointCount);
  for (const JointSpec& spec : AllJoints()) {
    auto joint = ParseJoint(spec.name);
    ASSERT_TRUE(joint) << spec.name;
    EXPECT_EQ(*joint, spec.joint);
    EXPECT_EQ(ToString(spec.joint), spec.name);
  }
  auto unknown = ParseJoint("LTail");
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().code, ErrorCode::kNotFound);
  EXPECT_NE(unknown.error().message.find("LTail"), std::string::npos);
}

TEST(Joints, DefaultStateIsWithinLimits) {
  JointState state;
  for (const JointSpec& spec : AllJoints()) {
    EXPECT_TRUE(CheckWithinLimits(spec.joint, state.angle(spec.joint))) << spec.name;
  }
  EXPECT_DOUBLE_EQ(state.angle(Joint::kLElbowRoll), -0.0349);
  EXPECT_DOUBLE_EQ(state.angle(Joint::kRElbowRoll), 0.0349);
  EXPECT_DOUBLE_EQ(state.angle(Joint::kHeadYaw), 0.0);
}

TEST(Joints, SetAcceptsTheLimitsThemselves) {
  JointState state;
  EXPECT_TRUE(state.Set(Joint::kHeadPitch, -0.6720));
  EXPECT_TRUE(state.Set(Joint::kHeadPitch, 0.5149));
  EXPECT_DOUBLE_EQ(state.angle(Joint::kHeadPitch), 0.5149);
}

TEST(Joints, OutOfLimitsIsAnErrorNamingJointAndLimitAndChangesNothing) {
  JointState state;
  ASSERT_TRUE(state.Set(Joint::kHeadPitch, 0.2));
  auto result = state.Set(Joint::kHeadPitch, -0.8);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(result.error().message.find("HeadPitch"), std::string::npos);
  EXPECT_NE(result.error().message.find("-0.672"), std::string::npos);
  EXPECT_NE(result.error().message.find("-0.8"), std::string::npos);
  EXPECT_DOUBLE_EQ(state.angle(Joint::kHeadPitch), 0.2);  // not clamped

  EXPECT_FALSE(state.Set(Joint::kRElbowRoll, 0.0));  // its range excludes 0
  EXPECT_FALSE(state.Set(Joint::kHeadYaw, 2.1));
  EXPECT_FALSE(state.Set(Joint::kHeadYaw, std::numeric_limits<double>::quiet_NaN()));
}

TEST(Joints, ToStringListsEveryJoint) {
  const std::string text = JointState().ToString();
  for (const JointSpec& spec : AllJoints()) {
    EXPECT_NE(text.find(std::string(spec.name) + "="), std::string::npos) << spec.name;
  }
}

}  // namespace
}  // namespace selfassess
