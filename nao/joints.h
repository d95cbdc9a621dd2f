// The simulated Nao's joints: the real Nao V5/V6 joints the primitives move, with their
// position limits and maximum speeds, and JointState, the angle of every joint. Limits
// are enforced, never clamped: setting a joint outside its range is an error.
#ifndef SELFASSESS_NAO_JOINTS_H_
#define SELFASSESS_NAO_JOINTS_H_

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "model/error.h"

namespace selfassess {

// The joints this simulation moves (Aldebaran's names). RHipYawPitch is not
// simulated: on the real robot one motor drives both hip yaw-pitch joints, so
// LHipYawPitch stands for the pair. The joints after kRAnklePitch were added for the
// walking gait, the turn and the kick, and the hands for grasp and release; they are
// listed last so the order of the first eighteen stays as it was. The hands (LHand,
// RHand) hold an opening, not an angle: 0 closed, 1 open (as ALMotion reads them); their
// "rad" limits and speeds below are in those units.
enum class Joint {
  kHeadYaw,
  kHeadPitch,
  kLShoulderPitch,
  kLShoulderRoll,
  kLElbowYaw,
  kLElbowRoll,
  kLWristYaw,
  kRShoulderPitch,
  kRShoulderRoll,
  kRElbowYaw,
  kRElbowRoll,
  kRWristYaw,
  kLHipPitch,
  kLKneePitch,
  kLAnklePitch,
  kRHipPitch,
  kRKneePitch,
  kRAnklePitch,
  kLHipYawPitch,
  kLHipRoll,
  kLAnkleRoll,
  kRHipRoll,
  kRAnkleRoll,
  kLHand,
  kRHand,
};
inline constexpr std::size_t kJointCount = 25;

// A joint's fixed properties. Angles in radians, speeds in radians per second.
struct JointSpec {
  Joint joint;
  std::string_view name;  // "HeadYaw"
  double min_rad;
  double max_rad;
  double max_speed_rad_s;  // no-load maximum speed of the joint's motor and gearing
};

// Every joint's spec, in the order of the Joint enum. The table is static data.
std::span<const JointSpec> AllJoints();
const JointSpec& SpecOf(Joint joint);
// "HeadYaw".
std::string_view ToString(Joint joint);
// The joint with this exact name ("LShoulderPitch"); kNotFound names the text.
[[nodiscard]] Result<Joint> ParseJoint(std::string_view name);

// Ok when `angle_rad` is finite and within [min_rad, max_rad] of `joint`; otherwise
// kInvalidArgument naming the joint, the angle and the limit:
// "HeadPitch target -0.8 rad is outside its limits [-0.672, 0.5149] rad".
[[nodiscard]] Result<void> CheckWithinLimits(Joint joint, double angle_rad);

// The angle of every joint. Always within limits: the only mutator checks them.
// A value type; not thread-safe by itself (SimulatedNao guards its copy).
class JointState {
 public:
  // Every joint at 0 rad, or at the nearest limit for joints whose range excludes 0
  // (the elbow rolls at -/+0.0349); the hands at 0, closed. Use the postures in nao/motion.h for real starts.
  JointState();

  double angle(Joint joint) const { return angles_[static_cast<std::size_t>(joint)]; }
  // Sets one joint. Errors (from CheckWithinLimits) change nothing.
  [[nodiscard]] Result<void> Set(Joint joint, double angle_rad);

  // "HeadYaw=0.000 HeadPitch=0.000 ...": every joint, for logs and test messages.
  std::string ToString() const;

  friend bool operator==(const JointState&, const JointState&) = default;

 private:
  std::array<double, kJointCount> angles_{};
};

}  // namespace selfassess

#endif  // SELFASSESS_NAO_JOINTS_H_
