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
//   detect(ball|person): camera processing only, no joint moves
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
  // look(sideways), stand(now), fly, ...
  bool CanExecute(const Signature& primitive) const override;

  // Runs the primitive: the kinematic duration from the current joints (nao/motion.h),
  // times the context's slowdown, times a log-normal noise factor, slept on the clock.
  //   success:  the joints reach the targets; duration = the drawn duration.
  //   failure:  a motion stalls after a fraction U ~ Uniform(0.2, 0.9) of it, the
  //             joints stay where they got to: "LShoulderPitch stalled at 0.53 rad";
  //             a detect takes its full time: "no ball detected (light=dark)".
  //   canceled: `stop` requested before the end: the motion ends at once, the joints
  //             stay proportionally where they got to; duration = time slept.
  //   rejected: a target outside a joint's limits, or a signature CanExecute()
  //             refuses: kFailure at once (duration 0), the justification naming the
  //             joint and the limit (or the bad argument); the joints do not move.
  PrimitiveResult Execute(const Signature& primitive, std::stop_token stop) override;

  // The configured context (floor, clutter, light, battery).
  Context CurrentContext() const override;
  // Replaces the context for later executions. Errors (from
  // GroundTruth::ValidateContext) change nothing.
  [[nodiscard]] Result<void> SetContext(Context context);

  // Body conditions from the joint angles (within 0.02 rad of a posture, no draw):
  //   standing(self), sitting(self), up(arms|leftarm|rightarm),
  //   down(arms|leftarm|rightarm), looking(left|right|forward|up|down).
  // World conditions by a seeded draw with GroundTruth::ObservationProbability:
  //   detected(ball), detected(person), near(person), far(person).
  // nullopt for anything else.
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
