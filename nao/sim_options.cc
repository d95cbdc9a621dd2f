#include "nao/sim_options.h"

#include <fmt/format.h>

#include <cmath>
#include <string_view>

#include "nao/joints.h"

namespace selfassess {
namespace {

Result<void> Bad(std::string_view field, double value, std::string_view expected) {
  return MakeError(ErrorCode::kInvalidArgument,
                   fmt::format("simulated Nao option {}: expected {}, got {}", field,
                               expected, value));
}

}  // namespace

Result<void> World::Validate() const {
  if (!(ball_visible_probability >= 0.0 && ball_visible_probability <= 1.0)) {
    return Bad("world.ball_visible_probability", ball_visible_probability,
               "a probability in [0, 1]");
  }
  if (!(std::isfinite(person_distance_m) && person_distance_m > 0.0)) {
    return Bad("world.person_distance_m", person_distance_m, "a positive distance");
  }
  if (!(std::isfinite(near_threshold_m) && near_threshold_m > 0.0)) {
    return Bad("world.near_threshold_m", near_threshold_m, "a positive distance");
  }
  if (!(std::isfinite(distance_log_sd) && distance_log_sd >= 0.0)) {
    return Bad("world.distance_log_sd", distance_log_sd, "a finite sd >= 0");
  }
  return Ok();
}

Result<void> PrimitiveTargets::Validate() const {
  const std::pair<std::string_view, double> fields[] = {
      {"targets.raised_shoulder_pitch_rad", raised_shoulder_pitch_rad},
      {"targets.lowered_shoulder_pitch_rad", lowered_shoulder_pitch_rad},
      {"targets.look_yaw_rad", look_yaw_rad},
      {"targets.look_up_pitch_rad", look_up_pitch_rad},
      {"targets.look_down_pitch_rad", look_down_pitch_rad},
  };
  for (const auto& [field, value] : fields) {
    if (!std::isfinite(value)) return Bad(field, value, "a finite angle");
  }
  for (Joint joint : {Joint::kLShoulderPitch, Joint::kRShoulderPitch}) {
    if (auto ok = CheckWithinLimits(joint, lowered_shoulder_pitch_rad); !ok) {
      return std::unexpected(ok.error().WithContext(
          "simulated Nao option targets.lowered_shoulder_pitch_rad "
          "(the start posture)"));
    }
  }
  return Ok();
}

Result<void> SimulatedNaoOptions::Validate() const {
  if (!(speed_fraction > 0.0 && speed_fraction <= 1.0)) {
    return Bad("speed_fraction", speed_fraction, "a fraction in (0, 1]");
  }
  if (!(std::isfinite(settle_s) && settle_s >= 0.0)) {
    return Bad("settle_s", settle_s, "a finite time >= 0");
  }
  if (!(std::isfinite(duration_log_sd) && duration_log_sd >= 0.0)) {
    return Bad("duration_log_sd", duration_log_sd, "a finite sd >= 0");
  }
  if (!(std::isfinite(detect_time_s) && detect_time_s > 0.0)) {
    return Bad("detect_time_s", detect_time_s, "a positive time");
  }
  if (!(std::isfinite(speech_time_s) && speech_time_s > 0.0)) {
    return Bad("speech_time_s", speech_time_s, "a positive time");
  }
  if (auto ok = targets.Validate(); !ok) return ok;
  return world.Validate();
}

}  // namespace selfassess
