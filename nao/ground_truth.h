// The simulated Nao's ground truth: the true success probability and duration
// distribution of every primitive in every context. The body draws its outcomes from
// this model, and tests read it to check that what the estimators learn converges to
// the truth (calibration tests need known true rates).
#ifndef SELFASSESS_NAO_GROUND_TRUTH_H_
#define SELFASSESS_NAO_GROUND_TRUTH_H_

#include <optional>
#include <string_view>

#include "model/context.h"
#include "model/error.h"
#include "model/signature.h"
#include "model/term.h"
#include "nao/joints.h"
#include "nao/motion.h"
#include "nao/sim_options.h"

namespace selfassess {

// The model. Primitives fall in nine groups: arm (raise, lower), head (look), legs
// (stand, sit), detect, locomotion (turn, walk), kick, gesture (wave), speech (speak)
// and manipulation (grasp, release). Context features it reads (any other feature is ignored):
//   floor   = carpet | tile | grass      (absent: carpet-like)
//   clutter = low | medium | high        (absent: low)
//   light   = bright | dim | dark        (absent: bright)
//   battery = number in [0, 1]           (absent: full)
//
// Success probability, one Bernoulli draw per execution:
//   p = base(group) * floor(group) * clutter(group) * light(group) * battery(group)
//   base:   arm 0.995, head 0.995, legs 0.98,
//           detect(ball) 0.95 * world.ball_visible_probability,
//           detect(person) 0.97 * range, range = 1 up to 4 m, then
//           max(0.1, 1 - 0.25 * (distance_m - 4)),
//           turn 0.97, walk 0.96, kick 0.92, wave 0.99, speak 0.998,
//           grasp(cup) 0.85, grasp(ball) 0.90, grasp(toy) 0.80, release 0.99
//   floor:  legs: tile 0.97, grass 0.85 (slipping, uneven ground);
//           turn, walk: tile 0.93, grass 0.80 (the feet slip or catch);
//           kick: tile 0.92 (the support foot slides), grass 0.70 (balancing on one
//           leg on uneven ground); detect(ball): grass 0.9 (the ball hides in grass);
//           others 1
//   clutter: arm: medium 0.985, high 0.93 (collisions); legs: medium 0.99, high 0.97;
//           walk: medium 0.97, high 0.88 (obstacles on the way); wave: medium 0.97,
//           high 0.85 (a wide gesture hits things); detect: medium 0.93, high 0.8
//           (occlusion, distractors); grasp: medium 0.9, high 0.7 (the object
//           slips: other things in the way of the fingers); head, turn, kick,
//           speak, release 1
//   light:  detect: dim 0.8, dark 0.25; walk(closer): dim 0.95, dark 0.75 (it
//           steers towards what it sees: the ball or person it walks up to);
//           kick through q_ball below; grasp: dim 0.9, dark 0.6 (it must see the
//           object to reach for it); other motions 1
//   battery b < 0.3: motions (arm, head, legs, turn, walk, wave, grasp, release)
//           1 - 0.5 * (0.3 - b) / 0.3 (0.5 at an empty battery); kick
//           1 - 0.8 * (0.3 - b) / 0.3 (one-leg balance needs full torque: 0.2 at an
//           empty battery); detect and speak 1
//   ball in view: kick(ball) aims at the ball it sees: * (0.3 + 0.7 * q_ball), with
//           q_ball = DetectionProbability("ball", context). So a kick fails more
//           often exactly where the ball is hard to detect (dark, clutter, grass),
//           which is where detect(ball) fails too: with probability
//           q_ball it sees the ball and hits as well as its balance allows; otherwise
//           it kicks blind and connects 30 % as often. Execute reads only the context,
//           never whether an earlier detect(ball) succeeded, so a kick's outcome
//           depends on its context alone, like every other primitive's.
// In the empty context (the demo) arm and head primitives succeed with probability
// 0.995 and stand/sit with 0.98; turn 0.97, walk 0.96, kick 0.92 * 0.8985 = 0.827,
// wave 0.99, speak 0.998, grasp(cup) 0.85, grasp(ball) 0.9, grasp(toy) 0.8, release
// 0.99. So grasp(cup) in clutter=high is 0.85 * 0.7 = 0.595, and in clutter=high,
// light=dark 0.357. The floor does not matter to grasp or release.
// A primitive whose target is outside a joint's limits (a misconfigured
// PrimitiveTargets) always fails: p = 0.
//
// Duration of a successful run, log-normal:
//   log D ~ Normal(log median, sd^2)
//   median = kinematic(from) * slowdown
//     kinematic: MotionPlan::DurationS() of nao/motion.h from the start state: per
//       segment, the largest joint distance / (speed_fraction * max speed) + settle_s
//       (turn 3.08 s, walk 4.97 s, kick 2.39 s, wave 2.17 s from the canonical start
//       at the defaults; nao/whole_body_motion.h; grasp(cup) 3.07 s, grasp(ball)
//       3.03 s, grasp(toy) 3.13 s, release(cup) 1.53 s; nao/manipulation.h); detect:
//       detect_time_s; speak: speech_time_s
//     slowdown: battery b < 0.3: motions * (1 + 1.5 * (0.3 - b) / 0.3);
//       grass: legs, turn, walk, kick * 1.3; tile: turn, walk * 1.1;
//       light dim: detect * 1.2, dark: detect * 1.5; speak 1
//   sd = duration_log_sd * (1 + (0.3 - b) / 0.3 when b < 0.3, motions only)
//        * (1.5 for legs, turn, walk and kick on grass)
// A failed arm, head, legs or wave motion stalls after a fraction U ~ Uniform(0.2,
// 0.9) of its drawn duration (the joints stay where they got to). A failed detect or
// speak takes its full duration; so does a failed turn, walk or kick, whose failure is
// in the world (the feet slipped and it fell short, the kick missed the ball): the
// walk engine finishes the step pattern and the body ends standing. So does a failed
// grasp or release: the grasp's hand closes on nothing (the object slipped) and ends
// fully closed, the released object falls over.
//
// Immutable after construction; thread-safe.
class GroundTruth {
 public:
  // REQUIRES: options.Validate() is ok.
  explicit GroundTruth(const SimulatedNaoOptions& options);

  // Ok when every feature the model reads has a value it knows: floor, clutter and
  // light categorical with the values above, battery numeric in [0, 1]. Otherwise
  // kInvalidArgument naming the feature and the accepted values. Other features pass.
  [[nodiscard]] static Result<void> ValidateContext(const Context& context);

  // The true success probability of `primitive` in `context`.
  // REQUIRES: ParsePrimitive(primitive) is ok.
  double SuccessProbability(const Signature& primitive, const Context& context) const;
  // The probability that detect(object) succeeds, and that Observe(detected(object))
  // says true. REQUIRES: object is one of kDetectableObjects.
  double DetectionProbability(std::string_view object, const Context& context) const;

  // The duration multiplier of the context (1 in the empty context).
  // REQUIRES: ParsePrimitive(primitive) is ok (for all duration methods).
  double SlowdownFactor(const Signature& primitive, const Context& context) const;
  // Median duration in seconds of a successful run starting from `from`; 0 when the
  // primitive is rejected outright (a target outside limits).
  double MedianDurationS(const Signature& primitive, const Context& context,
                         const JointState& from) const;
  // The same from CanonicalStart(primitive): the duration the library's
  // duration_prior describes.
  double MedianDurationS(const Signature& primitive, const Context& context) const;
  // Standard deviation of log duration.
  double DurationLogSd(const Signature& primitive, const Context& context) const;
  // The state a primitive is normally run from, standing: arms down for raise, the
  // part raised for lower, head forward for look (looking left for look(forward)),
  // sitting for stand, the rest posture standing for sit, detect, turn, walk, kick,
  // wave, speak and grasp, holding the object (where a successful grasp of it from
  // rest ends) for release.
  JointState CanonicalStart(const Signature& primitive) const;

  // The probability that Observe(condition) answers true for the world conditions:
  // detected(ball), detected(person) = DetectionProbability (so light=dark, clutter
  // and grass lower them as for detect), near(person) = P(measured distance <
  // near_threshold_m) = Phi((log threshold - log distance) / sd), sd =
  // distance_log_sd, doubled when light=dark (a noisier estimate), far(person) =
  // 1 - near(person). nullopt for any other condition. The world is static: walking
  // closer does not move the simulated person.
  std::optional<double> ObservationProbability(const Term& condition,
                                               const Context& context) const;

  const SimulatedNaoOptions& options() const { return options_; }

 private:
  SimulatedNaoOptions options_;
};

}  // namespace selfassess

#endif  // SELFASSESS_NAO_GROUND_TRUTH_H_
