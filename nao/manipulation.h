// The simulated Nao's manipulation primitives: grasp(object) and release(object) with
// the right arm and hand. Each is a MotionPlan (nao/motion.h) whose joints move at
// options.speed_fraction of their maximum speeds, like the whole-body motions of
// nao/whole_body_motion.h.
#ifndef SELFASSESS_NAO_MANIPULATION_H_
#define SELFASSESS_NAO_MANIPULATION_H_

#include <string_view>

#include "model/error.h"
#include "nao/joints.h"
#include "nao/motion.h"
#include "nao/sim_options.h"

namespace selfassess {

// The hand joints (LHand, RHand) hold the opening of the hand, not an angle: 0 closed,
// 1 open. At rest both hands are closed.
inline constexpr double kHandClosed = 0.0;
inline constexpr double kHandOpen = 1.0;

// Where the closing right hand stops on each graspable object (kGraspables): the
// object's width as a hand opening. A grasp that closes on nothing ends at kHandClosed.
// REQUIRES: object is one of kGraspables.
double GripOpeningOf(std::string_view object);

// grasp(object), the right arm picking up an object in front of the robot, at table
// height (6 segments):
//   look:     the head to the object: HeadYaw 0, HeadPitch targets.look_down_pitch_rad
//   locate:   the camera finds the object (no joint moves, options.detect_time_s)
//   reach:    RShoulderPitch to kGraspReachShoulderPitchRad (the arm forward, a little
//             below horizontal), RElbowRoll to kGraspBentElbowRollRad (the hand above
//             the object) while RHand opens to kHandOpen
//   approach: RElbowRoll to kGraspReachElbowRollRad (the forearm extends around the
//             object), then settle (options.settle_s) before closing
//   close:    RHand to GripOpeningOf(object), then settle while the grip firms
//   lift:     RShoulderPitch to kGraspLiftShoulderPitchRad (the object off the table),
//             the head back where it started, then settle
// From the rest posture at the defaults: 0.21 + 1.00 + 0.46 + 0.32 + 0.2 + 0.26 + 0.2
// + 0.21 + 0.2 = 3.07 s for the cup (the shoulder paces the reach, the elbow the
// approach, the head the lift; the hand, at 0.3 * 8.33 /s, closes 0.65 in 0.26 s);
// 3.03 s for the ball, 3.13 s for the toy.
inline constexpr double kGraspReachShoulderPitchRad = 0.30;
inline constexpr double kGraspBentElbowRollRad = 1.00;
inline constexpr double kGraspReachElbowRollRad = 0.30;
inline constexpr double kGraspLiftShoulderPitchRad = 0.10;

// release(object), putting the held object down and the arm back at rest (4 segments):
//   lower:    RShoulderPitch to kGraspReachShoulderPitchRad (the object on the
//             table), then settle
//   open:     RHand to kHandOpen
//   withdraw: RElbowRoll to kGraspBentElbowRollRad (the hand back from the object)
//   rest:     RShoulderPitch and RElbowRoll to the rest posture's angles, RHand to
//             kHandClosed, then settle
// From the end of grasp(cup) at the defaults: 0.08 + 0.2 + 0.26 + 0.32 + 0.46 + 0.2 =
// 1.53 s. The arm ends at rest whatever it started from; the shoulder roll and elbow
// yaw, which neither primitive moves, stay where they were.

// Both: errors kInvalidArgument from CheckWithinLimits (only a misconfigured
// targets.look_down_pitch_rad triggers it from an in-limit start). Neither needs the
// standing posture.
// REQUIRES: object is one of kGraspables; options.Validate() is ok.
[[nodiscard]] Result<MotionPlan> PlanGrasp(std::string_view object, const JointState& from,
                                           const SimulatedNaoOptions& options);
[[nodiscard]] Result<MotionPlan> PlanRelease(std::string_view object,
                                             const JointState& from,
                                             const SimulatedNaoOptions& options);

// The joint state a failed grasp ends in: `reached` (its plan's end) with the right
// hand fully closed, since it closed on nothing.
JointState ClosedOnNothing(JointState reached);

}  // namespace selfassess

#endif  // SELFASSESS_NAO_MANIPULATION_H_
