// Configuration of the simulated Nao: the seed, how fast it moves, where its primitives
// aim the joints, and the small simulated world its perception primitives look at.
// Shared by the body (nao/sim_nao.h) and its ground truth (nao/ground_truth.h).
#ifndef SELFASSESS_NAO_SIM_OPTIONS_H_
#define SELFASSESS_NAO_SIM_OPTIONS_H_

#include <cstdint>

#include "model/error.h"

namespace selfassess {

// What detect() and Observe() look at.
struct World {
  // Probability that the ball is in view when the robot looks for it. Default 0.9.
  double ball_visible_probability = 0.9;
  // True distance from the robot to the person, metres. Default 2.0 (a conversation
  // partner across a table); person detection degrades beyond 4 m.
  double person_distance_m = 2.0;
  // near(person) holds when the *measured* distance is below this, far(person)
  // otherwise. Default 1.5 m.
  double near_threshold_m = 1.5;
  // Standard deviation of log(measured / true distance). Default 0.1 (about 10 %).
  double distance_log_sd = 0.1;

  // kInvalidArgument naming the field: a probability outside [0, 1], a non-positive or
  // non-finite distance or threshold, a negative sd.
  [[nodiscard]] Result<void> Validate() const;
};

// Where the arm and head primitives aim. Validate() checks that they are finite and
// that the lowered shoulder pitch (the start posture's) is within limits; any other
// target outside its joint's limits is deliberately allowed and makes the primitive
// fail when it runs, with a justification naming the joint and the limit.
struct PrimitiveTargets {
  double raised_shoulder_pitch_rad = -1.2;   // raise(...): arm forward and up
  double lowered_shoulder_pitch_rad = 1.45;  // lower(...): arm down along the body
  double look_yaw_rad = 1.0;                 // look(left) = +yaw, look(right) = -yaw
  double look_up_pitch_rad = -0.5;           // look(up); Nao's pitch is negative upwards
  double look_down_pitch_rad = 0.45;         // look(down)

  [[nodiscard]] Result<void> Validate() const;
};

struct SimulatedNaoOptions {
  // Seeds the one generator behind every random draw (durations, outcomes,
  // observations). The same seed and the same calls reproduce a run exactly.
  std::uint64_t seed = 1;
  // Fraction of each joint's maximum speed the motions use, like ALMotion's
  // fractionMaxSpeed. Default 0.3: smooth, demo-like motions. In (0, 1].
  double speed_fraction = 0.3;
  // Time to settle after each motion segment (servo convergence, stability), seconds.
  // Default 0.2. Must be >= 0.
  double settle_s = 0.2;
  // Standard deviation of the log of the duration noise factor (log-normal around the
  // kinematic duration). Default 0.1; 0 makes durations exactly kinematic.
  double duration_log_sd = 0.1;
  // Time one detect() takes to grab and process camera frames, seconds. Default 1.0.
  double detect_time_s = 1.0;
  // Time one speak() takes: text-to-speech of a short sentence ("Hello!", "I am
  // Dempster.") at Nao's default speaking rate, seconds. Default 1.5. Must be > 0.
  double speech_time_s = 1.5;
  // Start standing (true, the demo: Table 1's operating condition) or sitting.
  bool start_standing = true;
  PrimitiveTargets targets;
  World world;

  // kInvalidArgument naming the first bad field.
  [[nodiscard]] Result<void> Validate() const;
};

}  // namespace selfassess

#endif  // SELFASSESS_NAO_SIM_OPTIONS_H_
