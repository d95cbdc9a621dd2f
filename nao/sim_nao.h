// The simulated Nao: a Robot (goalmgr/robot.h) whose primitives move Nao's real joints
// at a fraction of their maximum speeds, take their time on a Clock, and succeed or
// fail as the seeded ground truth (nao/ground_truth.h) says, so simulated missions
// produce data whose true success rates are known.
#ifndef SELFASSESS_NAO_SIM_NAO_H_
#define SELFASSESS_NAO_SIM_NAO_H_

#include <cstddef>
#include <mutex>
#include <optional>
#include <stop_token>

#include "goalmgr/clock.h"
#include "goalmgr/robot.h"
#include "model/context.h"
#include "model/error.h"
#include "model/signature.h"
#include "model/term.h"
#include "nao/ground_truth.h"
#include "nao/joints.h"
#include "nao/sim_options.h"
#include "nao/sim_random.h"

namespace selfassess {

// Primitives (all arguments ground):
//   raise(arms|leftarm|rightarm), lower(arms|leftarm|rightarm): shoulder pitch to
//     targets.raised_shoulder_pitch_rad (-1.2) / lowered_shoulder_pitch_rad (1.45)
//   look(left|right|forward|up|down): HeadYaw/HeadPitch to +1.0/0, -1.0/0, 0/0,
//     0/-0.5, 0/0.45 rad
//   stand, sit: the leg pitch joints to the standing / sitting posture via the crouch
//     (and the hip yaw-pitch and rolls back to 0 when a canceled gait left them off)
//   detect(ball|person): camera processing only, no joint moves
//   turn(left|right): a walking turn in place (about 90 degrees): four gait steps with
//     the hip rolls shifting the weight, the swing leg's pitch joints lifting and
//     placing the foot and LHipYawPitch opening to -0.35 rad (about 3.1 s)
//   walk(forward|closer): seven gait steps (about 5.0 s); closer walks up to the ball
//     or person in view
//   kick(ball): weight onto the left leg (rolls 0.25 rad, then balance), the right leg
//     drawn up, extended in the kick, put down, weight centred (about 2.4 s)
//   wave(leftarm|rightarm): shoulder pitch, shoulder roll, elbow yaw and roll up into
//     the wave, the forearm waves (elbow roll), the arm returns where it started
//     (about 2.2 s)
//   speak(greeting|name): text-to-speech, no joint moves (speech_time_s, 1.5 s)
//   grasp(cup|ball|toy): the head looks down at the object, the camera locates it,
//     the right arm reaches (RShoulderPitch 0.3 rad, the elbow extending) while RHand
//     opens to 1, the hand closes on the object (RHand stops at its width: cup 0.35,
//     ball 0.45, toy 0.2), the arm lifts it (RShoulderPitch 0.1 rad) and the head
//     returns (about 3.1 s)
//   release(cup|ball|toy): the arm lowers the object to the table, RHand opens, the
//     hand withdraws and the arm returns to rest, hand closed (about 1.5 s)
// turn, walk and kick need the standing posture (they are rejected otherwise); their
// plans, durations and targets are in nao/whole_body_motion.h, those of grasp and
// release in nao/manipulation.h.
//
// One Execute() draws, in this fixed order and whatever the outcome: a normal variate
// for the duration noise, a uniform for success, a uniform for the stall point, a
// uniform for the stalling joint. One Observe() of a world condition draws one
// uniform. So the same seed and the same sequence of calls reproduce every result.
//
// Thread-safety: every method may be called from any thread. Execute() is meant to be
// called by one thread at a time (the executor's); it holds the internal mutex only
// while reading or writing state, never while the clock sleeps, so CurrentContext(),
// joint_state() and SetContext() answer while a motion runs.
class SimulatedNao final : public Robot {
 public:
  using Options = SimulatedNaoOptions;

  // `clock` is not owned and must outlive the robot. The body starts at rest (arms
  // down, head forward, standing unless options.start_standing is false).
  // REQUIRES: options.Validate() and GroundTruth::ValidateContext(context) are ok.
  SimulatedNao(Clock& clock, Options options = {}, Context context = {});

  // True for the primitives above with a valid argument; false for raise(tail),
  // look(sideways), stand(now), fly, turn(up), kick(person), wave(arms),
  // grasp(table), ... (true
  // whatever the posture: a walk while sitting is rejected by Execute).
  bool CanExecute(const Signature& primitive) const override;

  // Runs the primitive: the kinematic duration from the current joints (nao/motion.h),
  // times the context's slowdown, times a log-normal noise factor, slept on the clock.
  //   success:  the joints reach the targets; duration = the drawn duration.
  //   failure:  an arm, head, legs or wave motion stalls after a fraction
  //             U ~ Uniform(0.2, 0.9) of it, the joints stay where they got to:
  //             "LShoulderPitch stalled at 0.53 rad". A detect, speak, turn, walk,
  //             kick, grasp or release takes its full time and ends as on success
  //             (standing, for the motions), except that a failed grasp's hand ends
  //             fully closed (RHand 0); the failure is in the world: "no ball
  //             detected (light=dark)", "speak(name): text-to-speech failed",
  //             "turn(left): the feet slipped and the turn fell short (floor=grass)",
  //             "walk(closer): the feet slipped and the walk fell short", "kick(ball):
  //             missed the ball (floor=grass)", "grasp(cup): the hand closed on
  //             nothing: cup slipped (clutter=high)", "release(cup): the cup fell over
  //             as the hand let go".
  //   canceled: `stop` requested before the end: the motion ends at once, the joints
  //             stay proportionally where they got to; duration = time slept.
  //   rejected: a target outside a joint's limits, a turn, walk or kick when not
  //             standing, or a signature CanExecute() refuses: kFailure at once
  //             (duration 0), the justification naming the joint and the limit (or
  //             the posture, or the bad argument); the joints do not move. The four
  //             draws are taken all the same.
  PrimitiveResult Execute(const Signature& primitive, std::stop_token stop) override;

  // The configured context (floor, clutter, light, battery).
  Context CurrentContext() const override;
  // Replaces the context for later executions. Errors (from
  // GroundTruth::ValidateContext) change nothing.
  [[nodiscard]] Result<void> SetContext(Context context);

  // Body conditions from the joint angles (within 0.02 rad of a posture, no draw):
  //   standing(self), sitting(self), up(arms|leftarm|rightarm),
  //   down(arms|leftarm|rightarm), looking(left|right|forward|up|down).
  // World conditions by a seeded draw with GroundTruth::ObservationProbability (which
  // reads the current context: light=dark lowers detected(...) and blurs near/far):
  //   detected(ball), detected(person), near(person), far(person).
  // nullopt for anything else, holding(cup) included: the hand's opening does not
  // tell an object from none, so the beliefs (grasp's post) track what it holds.
  std::optional<bool> Observe(const Term& condition) override;

  // A copy of the current joint angles.
  JointState joint_state() const;
  // Number of Execute() calls so far (rejected ones included).
  std::size_t execution_count() const;
  // Immutable; the reference stays valid for the robot's lifetime.
  const GroundTruth& ground_truth() const { return ground_truth_; }
  const Options& options() const { return options_; }

 private:
  std::optional<bool> ObserveBody(const Term& condition, const JointState& joints) const;

  Clock& clock_;
  const Options options_;
  const GroundTruth ground_truth_;

  mutable std::mutex mutex_;
  Context context_;                  // guarded by mutex_
  JointState joints_;                // guarded by mutex_
  SimRandom random_;                 // guarded by mutex_
  std::size_t execution_count_ = 0;  // guarded by mutex_
};

}  // namespace selfassess

#endif  // SELFASSESS_NAO_SIM_NAO_H_
