// The simulated Nao's whole-body motions: the walking gait behind turn(side) and
// walk(heading), the one-leg balance and kick of kick(ball), and the shoulder and elbow
// motion of wave(arm). Each is a MotionPlan (nao/motion.h) of several segments whose
// joints move at options.speed_fraction of their maximum speeds; only the last segment
// settles (options.settle_s), and the kick also settles once it balances on one leg.
#ifndef SELFASSESS_NAO_WHOLE_BODY_MOTION_H_
#define SELFASSESS_NAO_WHOLE_BODY_MOTION_H_

#include <string_view>

#include "model/error.h"
#include "nao/joints.h"
#include "nao/motion.h"
#include "nao/sim_options.h"

namespace selfassess {

// One gait step, from the standing posture, swinging one leg (4 segments):
//   shift:  the weight onto the support leg: hip rolls to +/-kGaitShiftRollRad, ankle
//           rolls to the opposite sign (+ rolls lean left, onto the left leg)
//   lift:   the swing leg's hip, knee and ankle pitch to kGaitLiftLegs; in a turn
//           LHipYawPitch opens to kTurnHipYawPitchRad at the same time
//   place:  the swing leg back to the standing pitch (and LHipYawPitch back to 0)
//   centre: every roll back to 0
// At the default speed fraction 0.3 a walking step takes 2 * 0.10 / (0.3 * 4.16) +
// 2 * 0.50 / (0.3 * 6.40) = 0.681 s (the knee, which moves 0.5 rad, paces the lift
// and the placing); a turning step 2 * 0.10 / (0.3 * 4.16) + 2 * 0.35 / (0.3 * 4.16)
// = 0.721 s (the hip yaw-pitch paces them). So turn takes 4 * 0.721 + 0.2 = 3.08 s
// and walk 7 * 0.681 + 0.2 = 4.97 s.
inline constexpr double kGaitShiftRollRad = 0.10;
inline constexpr LegPosture kGaitLiftLegs = {-0.70, 1.20, -0.60};
inline constexpr double kTurnHipYawPitchRad = -0.35;
// A turn in place (about 90 degrees) is four steps; a walk is seven steps.
inline constexpr int kTurnSteps = 4;
inline constexpr int kWalkSteps = 7;

// The kick, balancing on the left leg and kicking with the right (5 segments):
//   shift:   hip rolls to +kKickShiftRollRad, ankle rolls to -kKickShiftRollRad, then
//            settle (options.settle_s) to balance on the left leg
//   chamber: the right leg's pitch joints to kKickChamberLegs (knee drawn up)
//   kick:    the right leg to kKickExtendLegs (the knee extends, the foot swings)
//   down:    the right leg back to the standing pitch
//   centre:  the rolls back to 0, then settle
// Defaults: about 2.39 s.
inline constexpr double kKickShiftRollRad = 0.25;
inline constexpr LegPosture kKickChamberLegs = {-0.80, 1.70, -0.80};
inline constexpr LegPosture kKickExtendLegs = {-1.20, 0.40, 0.20};

// The wave of one arm (4 segments), for the right arm (the left mirrors every roll and
// yaw): shoulder pitch to kWaveShoulderPitchRad (upper arm a little above horizontal),
// shoulder roll out to -kWaveShoulderRollRad, elbow yaw to kWaveElbowYawRad, elbow
// roll to kWaveElbowRollHighRad; then the forearm waves (elbow roll to
// kWaveElbowRollLowRad and back); then the four joints return to where they started.
// From the rest posture, at the defaults: about 2.17 s.
inline constexpr double kWaveShoulderPitchRad = -0.30;
inline constexpr double kWaveShoulderRollRad = 0.30;
inline constexpr double kWaveElbowYawRad = 1.50;
inline constexpr double kWaveElbowRollHighRad = 1.30;
inline constexpr double kWaveElbowRollLowRad = 0.70;

// The shift of the weight onto one leg: both hip rolls to +roll and both ankle rolls to
// -roll for the left leg (support_left), the opposite signs for the right.
std::vector<JointTarget> WeightShiftTargets(bool support_left, double roll_rad);

// turn(left|right): kTurnSteps gait steps with the hip yaw-pitch opening, swinging
// the leg on the turning side first and then alternating. Both sides take the same time.
// Errors (all four): kInvalidArgument from CheckWithinLimits, which the constant
// targets here never trigger from an in-limit start. They do not check the standing
// posture: PlanMotion does that before calling them.
// REQUIRES: side is one of kTurnSides; options.Validate() is ok (for all four).
[[nodiscard]] Result<MotionPlan> PlanTurn(std::string_view side, const JointState& from,
                                          const SimulatedNaoOptions& options);
// walk(forward|closer): kWalkSteps gait steps, left foot first. Both headings move the
// joints alike (closer steers towards what it sees; the joints do not show it).
[[nodiscard]] Result<MotionPlan> PlanWalk(std::string_view heading,
                                          const JointState& from,
                                          const SimulatedNaoOptions& options);
// kick(ball): the kick above.
[[nodiscard]] Result<MotionPlan> PlanKick(const JointState& from,
                                          const SimulatedNaoOptions& options);
// wave(leftarm|rightarm): the wave above; the arm ends where it started.
[[nodiscard]] Result<MotionPlan> PlanWave(std::string_view arm, const JointState& from,
                                          const SimulatedNaoOptions& options);

}  // namespace selfassess

#endif  // SELFASSESS_NAO_WHOLE_BODY_MOTION_H_
