// The simulated Nao's primitives and their kinematics: which primitive names and
// arguments the body accepts, which joints each moves to which targets, and how long
// the motion takes at a fraction of the joints' maximum speeds (as ALMotion's
// angleInterpolationWithSpeed does: all joints of a segment start and arrive together,
// paced by the slowest).
#ifndef SELFASSESS_NAO_MOTION_H_
#define SELFASSESS_NAO_MOTION_H_

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "model/error.h"
#include "model/signature.h"
#include "nao/joints.h"
#include "nao/sim_options.h"

namespace selfassess {

// The kinds of primitive the simulated body runs.
enum class PrimitiveKind { kRaise, kLower, kLook, kStand, kSit, kDetect };
// "raise", "lower", "look", "stand", "sit", "detect".
std::string_view ToString(PrimitiveKind kind);

// The accepted arguments: raise/lower(bodypart), look(direction), detect(object).
inline constexpr std::array<std::string_view, 3> kBodyParts = {"arms", "leftarm",
                                                               "rightarm"};
inline constexpr std::array<std::string_view, 5> kDirections = {"left", "right",
                                                                "forward", "up", "down"};
inline constexpr std::array<std::string_view, 2> kDetectableObjects = {"ball", "person"};

// A primitive call whose name, arity and argument value are valid.
struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kStand;
  std::string argument;  // the bodypart, direction or object; empty for stand and sit
};

// Parses raise(arms), look(left), stand, detect(ball), ... Errors: kNotFound for an
// unknown action name, kInvalidArgument for a wrong arity or an argument outside the
// vocabulary, naming the signature and the accepted values.
[[nodiscard]] Result<Primitive> ParsePrimitive(const Signature& signature);

// The shoulder pitch joints a bodypart names: both for arms, one for leftarm/rightarm.
// REQUIRES: part is one of kBodyParts.
std::vector<Joint> ShoulderPitchJoints(std::string_view part);

// HeadYaw and HeadPitch of look(direction): left +look_yaw/0, right -look_yaw/0,
// forward 0/0, up 0/look_up_pitch, down 0/look_down_pitch.
// REQUIRES: direction is one of kDirections.
struct HeadAngles {
  double yaw_rad;
  double pitch_rad;
};
HeadAngles HeadTargetsOf(std::string_view direction, const PrimitiveTargets& targets);

// Leg pitch angles of a posture, the same on both sides.
struct LegPosture {
  double hip_pitch_rad;
  double knee_pitch_rad;
  double ankle_pitch_rad;
};
// Standing (close to ALRobotPosture's StandInit), the crouch a stand/sit transition
// passes through, and sitting on the floor with the legs forward.
inline constexpr LegPosture kStandingLegs = {-0.45, 0.70, -0.35};
inline constexpr LegPosture kCrouchLegs = {-0.87, 2.05, -1.15};
inline constexpr LegPosture kSittingLegs = {-1.45, 0.30, 0.50};

// The whole body at rest: arms down along the body (shoulder pitch at
// targets.lowered_shoulder_pitch_rad), head forward, legs standing or sitting.
// REQUIRES: targets.lowered_shoulder_pitch_rad within the shoulder pitch limits
// (SimulatedNaoOptions::Validate checks it).
JointState RestPosture(const PrimitiveTargets& targets, bool standing);

// True when every leg pitch joint is within `tolerance_rad` of `legs`.
bool LegsAt(const JointState& state, const LegPosture& legs, double tolerance_rad = 0.02);

struct JointTarget {
  Joint joint;
  double angle_rad;
};

// One segment of a motion: the targets are reached after move_s (every listed joint
// moving linearly and arriving together), then held for settle_s. A segment without
// targets just takes its time (detect's camera processing).
struct MotionSegment {
  std::vector<JointTarget> targets;
  double move_s = 0.0;
  double settle_s = 0.0;
};

struct MotionPlan {
  std::vector<MotionSegment> segments;

  // Nominal duration: the sum of every segment's move_s + settle_s.
  double DurationS() const;
  // The joint state after `fraction` of the plan's duration, starting from `from`:
  // 0 gives `from`, 1 the final state. Every angle lies on a segment between two
  // in-limit angles, so it is within limits too. REQUIRES: 0 <= fraction <= 1.
  JointState StateAt(const JointState& from, double fraction) const;
  // The joints moving at `fraction`: those of the segment active then whose target
  // differs from their angle at the segment's start. Empty when nothing moves.
  std::vector<Joint> MovingJointsAt(const JointState& from, double fraction) const;
};

// The motion of `primitive` from `from` with the speeds and targets of `options`.
// Errors: kInvalidArgument (from CheckWithinLimits) when a target is outside its
// joint's limits, naming the joint and the limit; nothing is clamped.
// REQUIRES: options.Validate() is ok.
[[nodiscard]] Result<MotionPlan> PlanMotion(const Primitive& primitive,
                                            const JointState& from,
                                            const SimulatedNaoOptions& options);

}  // namespace selfassess

#endif  // SELFASSESS_NAO_MOTION_H_
