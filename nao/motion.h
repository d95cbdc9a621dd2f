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

// The kinds of primitive the simulated body runs. The whole-body ones (turn, walk,
// kick, wave) are planned in nao/whole_body_motion.h, grasp and release in
// nao/manipulation.h.
enum class PrimitiveKind {
  kRaise,
  kLower,
  kLook,
  kStand,
  kSit,
  kDetect,
  kTurn,
  kWalk,
  kKick,
  kWave,
  kSpeak,
  kGrasp,
  kRelease,
};
// "raise", "lower", "look", "stand", "sit", "detect", "turn", "walk", "kick", "wave",
// "speak", "grasp", "release".
std::string_view ToString(PrimitiveKind kind);

// The accepted arguments: raise/lower(bodypart), look(direction), detect(object),
// turn(side), walk(heading), kick(kickable), wave(arm), speak(utterance),
// grasp(graspable), release(graspable).
inline constexpr std::array<std::string_view, 3> kBodyParts = {"arms", "leftarm",
                                                               "rightarm"};
inline constexpr std::array<std::string_view, 5> kDirections = {"left", "right",
                                                                "forward", "up", "down"};
inline constexpr std::array<std::string_view, 2> kDetectableObjects = {"ball", "person"};
inline constexpr std::array<std::string_view, 2> kTurnSides = {"left", "right"};
// walk(forward): straight ahead; walk(closer): up to the ball or person in view.
inline constexpr std::array<std::string_view, 2> kWalkHeadings = {"forward", "closer"};
inline constexpr std::array<std::string_view, 1> kKickables = {"ball"};
inline constexpr std::array<std::string_view, 2> kArms = {"leftarm", "rightarm"};
// speak(greeting): "Hello!"; speak(name): the robot says its name.
inline constexpr std::array<std::string_view, 2> kUtterances = {"greeting", "name"};
// What the right hand picks up (grasp) and puts down (release), from a table in front.
inline constexpr std::array<std::string_view, 3> kGraspables = {"cup", "ball", "toy"};

// A primitive call whose name, arity and argument value are valid.
struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kStand;
  std::string argument;  // the argument's constant; empty for stand and sit
};

// True for the primitives that move no joint (detect, speak): their plan is one
// segment without targets.
bool MovesNoJoint(PrimitiveKind kind);
// True for the primitives that need the standing posture (turn, walk, kick).
bool NeedsStanding(PrimitiveKind kind);

// Parses raise(arms), look(left), stand, detect(ball), turn(left), walk(closer),
// kick(ball), wave(rightarm), speak(greeting), grasp(cup), release(cup), ... Errors: kNotFound for an unknown
// action name, kInvalidArgument for a wrong arity or an argument outside the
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

// Leg pitch angles of a posture, the same on both sides. In every posture the hip
// yaw-pitch and the hip and ankle rolls are at 0 (feet parallel, weight centred).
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
// targets.lowered_shoulder_pitch_rad), head forward, hands closed, legs standing or
// sitting.
// REQUIRES: targets.lowered_shoulder_pitch_rad within the shoulder pitch limits
// (SimulatedNaoOptions::Validate checks it).
JointState RestPosture(const PrimitiveTargets& targets, bool standing);

// True when every leg joint is within `tolerance_rad` of `legs`: the pitch joints at
// the posture's angles, the hip yaw-pitch and the rolls at 0.
bool LegsAt(const JointState& state, const LegPosture& legs, double tolerance_rad = 0.02);

struct JointTarget {
  Joint joint;
  double angle_rad;
};

// The targets of a leg posture on both sides: hip, knee and ankle pitch of the left
// leg, then of the right, then LHipYawPitch and the four rolls at 0.
std::vector<JointTarget> LegTargets(const LegPosture& legs);
// The pitch targets of one leg (`left` true: the left leg).
std::vector<JointTarget> OneLegTargets(const LegPosture& legs, bool left);
// Sets every target in `state`. REQUIRES: every target within its joint's limits.
void ApplyTargets(const std::vector<JointTarget>& targets, JointState& state);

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

// A segment moving `targets` from `start` at options.speed_fraction of each joint's
// maximum speed, paced by the slowest joint (its distance / speed), then held for
// `settle_s`. Errors: kInvalidArgument (from CheckWithinLimits) for a target outside
// its joint's limits.
[[nodiscard]] Result<MotionSegment> MakeSegment(std::vector<JointTarget> targets,
                                                const JointState& start,
                                                const SimulatedNaoOptions& options,
                                                double settle_s);

// Builds a MotionPlan segment by segment, tracking the joint state each one starts
// from (the planners of nao/whole_body_motion.h and nao/manipulation.h).
class MotionPlanBuilder {
 public:
  // `options` must outlive the builder.
  MotionPlanBuilder(const JointState& from, const SimulatedNaoOptions& options)
      : state_(from), options_(options) {}

  // Appends a segment moving `targets` from the current state, held `settle_s`.
  // Errors as MakeSegment.
  [[nodiscard]] Result<void> Move(std::vector<JointTarget> targets, double settle_s = 0.0);
  // Appends a segment in which no joint moves, lasting `duration_s`.
  void Wait(double duration_s);
  // The plan, its last segment settling for options.settle_s.
  MotionPlan Finish();

  const JointState& state() const { return state_; }

 private:
  JointState state_;
  const SimulatedNaoOptions& options_;
  MotionPlan plan_;
};

// The motion of `primitive` from `from` with the speeds and targets of `options`.
// Errors: kInvalidArgument (from CheckWithinLimits) when a target is outside its
// joint's limits, naming the joint and the limit; nothing is clamped.
// kFailedPrecondition for turn, walk and kick when the legs are not in the standing
// posture (LegsAt(from, kStandingLegs)): Nao walks and kicks only from standing.
// REQUIRES: options.Validate() is ok.
[[nodiscard]] Result<MotionPlan> PlanMotion(const Primitive& primitive,
                                            const JointState& from,
                                            const SimulatedNaoOptions& options);

}  // namespace selfassess

#endif  // SELFASSESS_NAO_MOTION_H_
