#include "nao/joints.h"

#include <fmt/format.h>

#include <cmath>

#include "model/number_format.h"

namespace selfassess {
namespace {

// Limits and speeds as Aldebaran documents them for Nao V5/V6 (the joint tables of
// the NAO documentation and the values ALMotionProxy::getLimits reports), rounded and
// quoted from memory: treat them as approximate. Speeds group by motor and gearing:
// about 8.27 rad/s (head yaw, shoulder pitch, elbow yaw), 7.19 rad/s (head pitch,
// shoulder roll, elbow roll), 24.6 rad/s (the light wrist yaw), 6.40 rad/s (the
// strongly geared leg pitch joints) and 4.16 rad/s (hip yaw-pitch, hip and ankle
// rolls). The hands open from 0 (closed) to 1 (open) at up to 8.33 per second, the
// limit ALMotion reports and the generated Nao V5 URDF lists (ros-naoqi/nao_robot,
// nao_description/urdf/naoV50_generated_urdf/nao_arms.xacro: LHand and RHand, lower 0,
// upper 1, velocity 8.33); at the default speed fraction 0.3 a full opening takes 0.4 s.
constexpr std::array<JointSpec, kJointCount> kJoints = {{
    {Joint::kHeadYaw, "HeadYaw", -2.0857, 2.0857, 8.26797},
    {Joint::kHeadPitch, "HeadPitch", -0.6720, 0.5149, 7.19407},
    {Joint::kLShoulderPitch, "LShoulderPitch", -2.0857, 2.0857, 8.26797},
    {Joint::kLShoulderRoll, "LShoulderRoll", -0.3142, 1.3265, 7.19407},
    {Joint::kLElbowYaw, "LElbowYaw", -2.0857, 2.0857, 8.26797},
    {Joint::kLElbowRoll, "LElbowRoll", -1.5446, -0.0349, 7.19407},
    {Joint::kLWristYaw, "LWristYaw", -1.8238, 1.8238, 24.6229},
    {Joint::kRShoulderPitch, "RShoulderPitch", -2.0857, 2.0857, 8.26797},
    {Joint::kRShoulderRoll, "RShoulderRoll", -1.3265, 0.3142, 7.19407},
    {Joint::kRElbowYaw, "RElbowYaw", -2.0857, 2.0857, 8.26797},
    {Joint::kRElbowRoll, "RElbowRoll", 0.0349, 1.5446, 7.19407},
    {Joint::kRWristYaw, "RWristYaw", -1.8238, 1.8238, 24.6229},
    {Joint::kLHipPitch, "LHipPitch", -1.5359, 0.4841, 6.40239},
    {Joint::kLKneePitch, "LKneePitch", -0.0923, 2.1125, 6.40239},
    {Joint::kLAnklePitch, "LAnklePitch", -1.1894, 0.9226, 6.40239},
    {Joint::kRHipPitch, "RHipPitch", -1.5359, 0.4841, 6.40239},
    {Joint::kRKneePitch, "RKneePitch", -0.1031, 2.1202, 6.40239},
    {Joint::kRAnklePitch, "RAnklePitch", -1.1863, 0.9320, 6.40239},
    {Joint::kLHipYawPitch, "LHipYawPitch", -1.1453, 0.7408, 4.16174},
    {Joint::kLHipRoll, "LHipRoll", -0.3795, 0.7905, 4.16174},
    {Joint::kLAnkleRoll, "LAnkleRoll", -0.3979, 0.7690, 4.16174},
    {Joint::kRHipRoll, "RHipRoll", -0.7905, 0.3795, 4.16174},
    {Joint::kRAnkleRoll, "RAnkleRoll", -0.7690, 0.3979, 4.16174},
    {Joint::kLHand, "LHand", 0.0, 1.0, 8.33},
    {Joint::kRHand, "RHand", 0.0, 1.0, 8.33},
}};

constexpr bool TableIsInEnumOrder() {
  for (std::size_t i = 0; i < kJoints.size(); ++i) {
    if (static_cast<std::size_t>(kJoints[i].joint) != i) return false;
    if (!(kJoints[i].min_rad < kJoints[i].max_rad)) return false;
  }
  return true;
}
static_assert(TableIsInEnumOrder(), "kJoints must list every Joint in enum order");

}  // namespace

std::span<const JointSpec> AllJoints() { return kJoints; }

const JointSpec& SpecOf(Joint joint) { return kJoints[static_cast<std::size_t>(joint)]; }

std::string_view ToString(Joint joint) { return SpecOf(joint).name; }

Result<Joint> ParseJoint(std::string_view name) {
  for (const JointSpec& spec : kJoints) {
    if (spec.name == name) return spec.joint;
  }
  return MakeError(ErrorCode::kNotFound, fmt::format("unknown Nao joint '{}'", name));
}

Result<void> CheckWithinLimits(Joint joint, double angle_rad) {
  const JointSpec& spec = SpecOf(joint);
  if (!std::isfinite(angle_rad) || angle_rad < spec.min_rad || angle_rad > spec.max_rad) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("{} target {} rad is outside its limits [{}, {}] rad", spec.name,
                    WrittenNumber(angle_rad), WrittenNumber(spec.min_rad),
                    WrittenNumber(spec.max_rad)));
  }
  return Ok();
}

JointState::JointState() {
  for (const JointSpec& spec : kJoints) {
    double angle = 0.0;
    if (angle < spec.min_rad) angle = spec.min_rad;
    if (angle > spec.max_rad) angle = spec.max_rad;
    angles_[static_cast<std::size_t>(spec.joint)] = angle;
  }
}

Result<void> JointState::Set(Joint joint, double angle_rad) {
  if (auto ok = CheckWithinLimits(joint, angle_rad); !ok) return ok;
  angles_[static_cast<std::size_t>(joint)] = angle_rad;
  return Ok();
}

std::string JointState::ToString() const {
  std::string text;
  for (const JointSpec& spec : kJoints) {
    if (!text.empty()) text += ' ';
    text += fmt::format("{}={}", spec.name,
                        FormatNumber(angle(spec.joint),
                                     {.decimals = 3, .keep_trailing_zeros = true}));
  }
  return text;
}

}  // namespace selfassess
