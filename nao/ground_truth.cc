#include "nao/ground_truth.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "nao/manipulation.h"

namespace selfassess {
namespace {

enum class Group {
  kArm,
  kHead,
  kLegs,
  kDetect,
  kLocomotion,
  kKick,
  kGesture,
  kSpeech,
  kManipulation,
};

Group GroupOf(PrimitiveKind kind) {
  switch (kind) {
    case PrimitiveKind::kRaise:
    case PrimitiveKind::kLower:
      return Group::kArm;
    case PrimitiveKind::kLook:
      return Group::kHead;
    case PrimitiveKind::kStand:
    case PrimitiveKind::kSit:
      return Group::kLegs;
    case PrimitiveKind::kDetect:
      return Group::kDetect;
    case PrimitiveKind::kTurn:
    case PrimitiveKind::kWalk:
      return Group::kLocomotion;
    case PrimitiveKind::kKick:
      return Group::kKick;
    case PrimitiveKind::kWave:
      return Group::kGesture;
    case PrimitiveKind::kSpeak:
      return Group::kSpeech;
    case PrimitiveKind::kGrasp:
    case PrimitiveKind::kRelease:
      return Group::kManipulation;
  }
  return Group::kArm;
}

// The groups whose balance suffers on grass (slower, more variable).
bool StandsOnTheFloor(Group group) {
  return group == Group::kLegs || group == Group::kLocomotion || group == Group::kKick;
}

// The groups that move no joint: no battery slowdown or variability.
bool IsPerception(Group group) {
  return group == Group::kDetect || group == Group::kSpeech;
}

Primitive MustParse(const Signature& primitive) {
  auto parsed = ParsePrimitive(primitive);
  SELFASSESS_CHECK(parsed.has_value());
  return *parsed;
}

// The category of a categorical feature; "" when absent or numeric.
std::string CategoryOf(const Context& context, std::string_view name) {
  auto value = context.Get(name);
  if (!value || value->is_numeric()) return "";
  return value->category();
}

// The battery level, 1 (full) when absent.
double BatteryOf(const Context& context) {
  auto value = context.Get("battery");
  if (!value || !value->is_numeric()) return 1.0;
  return std::clamp(value->number(), 0.0, 1.0);
}

// How far below the 0.3 threshold the battery is, in [0, 1]; 0 at or above 0.3.
double BatteryDeficit(const Context& context) {
  constexpr double kThreshold = 0.3;
  const double battery = BatteryOf(context);
  return battery >= kThreshold ? 0.0 : (kThreshold - battery) / kThreshold;
}

struct FeatureVocabulary {
  std::string_view name;
  std::vector<std::string_view> values;
};

const FeatureVocabulary kCategorical[] = {
    {"floor", {"carpet", "tile", "grass"}},
    {"clutter", {"low", "medium", "high"}},
    {"light", {"bright", "dim", "dark"}},
};

double StandardNormalCdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

// grasp: a base by object, times clutter (the object slips), light (it must see the
// object) and battery; release: 0.99 times battery.
double ManipulationProbability(const Primitive& primitive, const Context& context) {
  double p = 0.99;
  if (primitive.kind == PrimitiveKind::kGrasp) {
    const std::string& object = primitive.argument;
    p = object == "ball" ? 0.90 : object == "toy" ? 0.80 : 0.85;  // else the cup
    const std::string clutter = CategoryOf(context, "clutter");
    if (clutter == "medium") p *= 0.9;
    if (clutter == "high") p *= 0.7;
    const std::string light = CategoryOf(context, "light");
    if (light == "dim") p *= 0.9;
    if (light == "dark") p *= 0.6;
  }
  return p * (1.0 - 0.5 * BatteryDeficit(context));
}

}  // namespace

GroundTruth::GroundTruth(const SimulatedNaoOptions& options) : options_(options) {
  SELFASSESS_CHECK(options_.Validate().has_value());
}

Result<void> GroundTruth::ValidateContext(const Context& context) {
  for (const FeatureVocabulary& feature : kCategorical) {
    auto value = context.Get(feature.name);
    if (!value) continue;
    const bool known =
        !value->is_numeric() &&
        std::ranges::find(feature.values, value->category()) != feature.values.end();
    if (!known) {
      return MakeError(ErrorCode::kInvalidArgument,
                       fmt::format("context feature {}={}: the simulated Nao knows {}={}",
                                   feature.name, value->ToString(), feature.name,
                                   fmt::join(feature.values, "|")));
    }
  }
  if (auto battery = context.Get("battery")) {
    if (!battery->is_numeric() || battery->number() < 0.0 || battery->number() > 1.0) {
      return MakeError(ErrorCode::kInvalidArgument,
                       fmt::format("context feature battery={}: expected a charge level "
                                   "between 0 and 1",
                                   battery->ToString()));
    }
  }
  return Ok();
}

double GroundTruth::DetectionProbability(std::string_view object,
                                         const Context& context) const {
  double p = 0.0;
  if (object == "ball") {
    p = 0.95 * options_.world.ball_visible_probability;
    if (CategoryOf(context, "floor") == "grass") p *= 0.9;
  } else if (object == "person") {
    const double distance_m = options_.world.person_distance_m;
    const double range =
        distance_m <= 4.0 ? 1.0 : std::max(0.1, 1.0 - 0.25 * (distance_m - 4.0));
    p = 0.97 * range;
  } else {
    SELFASSESS_CHECK(false && "not a detectable object");
  }
  const std::string clutter = CategoryOf(context, "clutter");
  if (clutter == "medium") p *= 0.93;
  if (clutter == "high") p *= 0.8;
  const std::string light = CategoryOf(context, "light");
  if (light == "dim") p *= 0.8;
  if (light == "dark") p *= 0.25;
  return std::clamp(p, 0.0, 1.0);
}

double GroundTruth::SuccessProbability(const Signature& primitive,
                                       const Context& context) const {
  const Primitive parsed = MustParse(primitive);
  if (!PlanMotion(parsed, CanonicalStart(primitive), options_)) return 0.0;
  const Group group = GroupOf(parsed.kind);
  if (group == Group::kDetect) return DetectionProbability(parsed.argument, context);
  if (group == Group::kSpeech) return 0.998;
  if (group == Group::kManipulation) {
    return std::clamp(ManipulationProbability(parsed, context), 0.0, 1.0);
  }

  const std::string floor = CategoryOf(context, "floor");
  const std::string clutter = CategoryOf(context, "clutter");
  const double deficit = BatteryDeficit(context);
  double p = 0.0;
  switch (group) {
    case Group::kLocomotion: {
      const bool turn = parsed.kind == PrimitiveKind::kTurn;
      p = turn ? 0.97 : 0.96;
      if (floor == "tile") p *= 0.93;
      if (floor == "grass") p *= 0.80;
      if (!turn && clutter == "medium") p *= 0.97;
      if (!turn && clutter == "high") p *= 0.88;
      if (parsed.argument == "closer") {
        const std::string light = CategoryOf(context, "light");
        if (light == "dim") p *= 0.95;
        if (light == "dark") p *= 0.75;
      }
      p *= 1.0 - 0.5 * deficit;
      break;
    }
    case Group::kKick:
      p = 0.92;
      if (floor == "tile") p *= 0.92;
      if (floor == "grass") p *= 0.70;
      p *= 1.0 - 0.8 * deficit;
      p *= 0.3 + 0.7 * DetectionProbability("ball", context);
      break;
    case Group::kGesture:
      p = 0.99;
      if (clutter == "medium") p *= 0.97;
      if (clutter == "high") p *= 0.85;
      p *= 1.0 - 0.5 * deficit;
      break;
    default:
      p = group == Group::kLegs ? 0.98 : 0.995;
      if (group == Group::kLegs && floor == "tile") p *= 0.97;
      if (group == Group::kLegs && floor == "grass") p *= 0.85;
      if (group == Group::kArm && clutter == "medium") p *= 0.985;
      if (group == Group::kArm && clutter == "high") p *= 0.93;
      if (group == Group::kLegs && clutter == "medium") p *= 0.99;
      if (group == Group::kLegs && clutter == "high") p *= 0.97;
      p *= 1.0 - 0.5 * deficit;
      break;
  }
  return std::clamp(p, 0.0, 1.0);
}

double GroundTruth::SlowdownFactor(const Signature& primitive,
                                   const Context& context) const {
  const Group group = GroupOf(MustParse(primitive).kind);
  if (group == Group::kDetect) {
    const std::string light = CategoryOf(context, "light");
    if (light == "dim") return 1.2;
    if (light == "dark") return 1.5;
    return 1.0;
  }
  if (group == Group::kSpeech) return 1.0;
  double factor = 1.0 + 1.5 * BatteryDeficit(context);
  const std::string floor = CategoryOf(context, "floor");
  if (StandsOnTheFloor(group) && floor == "grass") factor *= 1.3;
  if (group == Group::kLocomotion && floor == "tile") factor *= 1.1;
  return factor;
}

double GroundTruth::MedianDurationS(const Signature& primitive, const Context& context,
                                    const JointState& from) const {
  auto plan = PlanMotion(MustParse(primitive), from, options_);
  if (!plan) return 0.0;
  return plan->DurationS() * SlowdownFactor(primitive, context);
}

double GroundTruth::MedianDurationS(const Signature& primitive,
                                    const Context& context) const {
  return MedianDurationS(primitive, context, CanonicalStart(primitive));
}

double GroundTruth::DurationLogSd(const Signature& primitive,
                                  const Context& context) const {
  const Group group = GroupOf(MustParse(primitive).kind);
  double sd = options_.duration_log_sd;
  if (!IsPerception(group)) sd *= 1.0 + BatteryDeficit(context);
  if (StandsOnTheFloor(group) && CategoryOf(context, "floor") == "grass") sd *= 1.5;
  return sd;
}

JointState GroundTruth::CanonicalStart(const Signature& primitive) const {
  const Primitive parsed = MustParse(primitive);
  const PrimitiveTargets& targets = options_.targets;
  JointState state = RestPosture(targets, parsed.kind != PrimitiveKind::kStand);
  // Best effort: a misconfigured target outside limits leaves the joint at rest (the
  // plan from here is then rejected anyway).
  auto set = [&state](Joint joint, double angle) { (void)state.Set(joint, angle); };
  if (parsed.kind == PrimitiveKind::kLower) {
    if (parsed.argument != "rightarm")
      set(Joint::kLShoulderPitch, targets.raised_shoulder_pitch_rad);
    if (parsed.argument != "leftarm")
      set(Joint::kRShoulderPitch, targets.raised_shoulder_pitch_rad);
  }
  if (parsed.kind == PrimitiveKind::kLook && parsed.argument == "forward") {
    set(Joint::kHeadYaw, targets.look_yaw_rad);
  }
  if (parsed.kind == PrimitiveKind::kRelease) {
    // Holding the object: where a successful grasp of it ends.
    if (auto grasp = PlanGrasp(parsed.argument, state, options_)) {
      state = grasp->StateAt(state, 1.0);
    }
  }
  return state;
}

std::optional<double> GroundTruth::ObservationProbability(const Term& condition,
                                                          const Context& context) const {
  if (condition.kind() != Term::Kind::kCompound || condition.arity() != 1)
    return std::nullopt;
  const Term& argument = condition.args()[0];
  if (argument.kind() != Term::Kind::kConstant) return std::nullopt;
  if (condition.name() == "detected" &&
      std::ranges::find(kDetectableObjects, argument.name()) !=
          kDetectableObjects.end()) {
    return DetectionProbability(argument.name(), context);
  }
  if ((condition.name() == "near" || condition.name() == "far") &&
      argument.name() == "person") {
    const World& world = options_.world;
    // In the dark the camera's distance estimate is twice as noisy.
    const double sd =
        world.distance_log_sd * (CategoryOf(context, "light") == "dark" ? 2.0 : 1.0);
    double p_near = 0.0;
    if (sd == 0.0) {
      p_near = world.person_distance_m < world.near_threshold_m ? 1.0 : 0.0;
    } else {
      p_near = StandardNormalCdf(
          (std::log(world.near_threshold_m) - std::log(world.person_distance_m)) / sd);
    }
    return condition.name() == "near" ? p_near : 1.0 - p_near;
  }
  return std::nullopt;
}

}  // namespace selfassess
