#include "nao/motion.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <span>

#include "nao/manipulation.h"
#include "nao/whole_body_motion.h"

namespace selfassess {
namespace {

struct PrimitiveName {
  std::string_view name;
  PrimitiveKind kind;
  std::span<const std::string_view> vocabulary;  // empty: the primitive takes no argument
};

const PrimitiveName kPrimitives[] = {
    {"raise", PrimitiveKind::kRaise, kBodyParts},
    {"lower", PrimitiveKind::kLower, kBodyParts},
    {"look", PrimitiveKind::kLook, kDirections},
    {"stand", PrimitiveKind::kStand, {}},
    {"sit", PrimitiveKind::kSit, {}},
    {"detect", PrimitiveKind::kDetect, kDetectableObjects},
    {"turn", PrimitiveKind::kTurn, kTurnSides},
    {"walk", PrimitiveKind::kWalk, kWalkHeadings},
    {"kick", PrimitiveKind::kKick, kKickables},
    {"wave", PrimitiveKind::kWave, kArms},
    {"speak", PrimitiveKind::kSpeak, kUtterances},
    {"grasp", PrimitiveKind::kGrasp, kGraspables},
    {"release", PrimitiveKind::kRelease, kGraspables},
};

std::string JoinVocabulary(std::span<const std::string_view> vocabulary) {
  std::string text;
  for (std::string_view word : vocabulary) {
    if (!text.empty()) text += ", ";
    text += word;
  }
  return text;
}

constexpr Joint kLegJoints[2][3] = {
    {Joint::kLHipPitch, Joint::kLKneePitch, Joint::kLAnklePitch},
    {Joint::kRHipPitch, Joint::kRKneePitch, Joint::kRAnklePitch},
};

// Zero in every posture: feet parallel, weight centred.
constexpr Joint kLegYawAndRolls[] = {Joint::kLHipYawPitch, Joint::kLHipRoll,
                                     Joint::kLAnkleRoll, Joint::kRHipRoll,
                                     Joint::kRAnkleRoll};

// LegTargets(legs) without the hip yaw-pitch and roll targets that `start` already
// holds at 0: from the usual postures stand and sit move (and may stall) the six
// pitch joints only, as before the rolls were simulated; after a canceled gait they
// also bring the rolls back.
std::vector<JointTarget> PostureTargets(const LegPosture& legs, const JointState& start) {
  std::vector<JointTarget> targets;
  for (const JointTarget& target : LegTargets(legs)) {
    const bool idle =
        std::ranges::find(kLegYawAndRolls, target.joint) != std::end(kLegYawAndRolls) &&
        start.angle(target.joint) == target.angle_rad;
    if (!idle) targets.push_back(target);
  }
  return targets;
}

}  // namespace

std::vector<JointTarget> OneLegTargets(const LegPosture& legs, bool left) {
  const auto& side = kLegJoints[left ? 0 : 1];
  return {{side[0], legs.hip_pitch_rad},
          {side[1], legs.knee_pitch_rad},
          {side[2], legs.ankle_pitch_rad}};
}

std::vector<JointTarget> LegTargets(const LegPosture& legs) {
  std::vector<JointTarget> targets = OneLegTargets(legs, true);
  for (const JointTarget& target : OneLegTargets(legs, false)) targets.push_back(target);
  for (Joint joint : kLegYawAndRolls) targets.push_back({joint, 0.0});
  return targets;
}

void ApplyTargets(const std::vector<JointTarget>& targets, JointState& state) {
  for (const JointTarget& target : targets) {
    SELFASSESS_CHECK(state.Set(target.joint, target.angle_rad).has_value());
  }
}

Result<void> MotionPlanBuilder::Move(std::vector<JointTarget> targets, double settle_s) {
  auto segment = MakeSegment(std::move(targets), state_, options_, settle_s);
  if (!segment) return std::unexpected(segment.error());
  ApplyTargets(segment->targets, state_);
  plan_.segments.push_back(std::move(*segment));
  return Ok();
}

void MotionPlanBuilder::Wait(double duration_s) {
  plan_.segments.push_back(MotionSegment{{}, duration_s, 0.0});
}

MotionPlan MotionPlanBuilder::Finish() {
  if (!plan_.segments.empty()) {
    plan_.segments.back().settle_s = options_.settle_s;
  }
  return std::move(plan_);
}

Result<MotionSegment> MakeSegment(std::vector<JointTarget> targets,
                                  const JointState& start,
                                  const SimulatedNaoOptions& options, double settle_s) {
  double move_s = 0.0;
  for (const JointTarget& target : targets) {
    if (auto ok = CheckWithinLimits(target.joint, target.angle_rad); !ok) {
      return std::unexpected(ok.error());
    }
    const double distance = std::abs(target.angle_rad - start.angle(target.joint));
    const double speed = options.speed_fraction * SpecOf(target.joint).max_speed_rad_s;
    move_s = std::max(move_s, distance / speed);
  }
  return MotionSegment{std::move(targets), move_s, settle_s};
}

bool MovesNoJoint(PrimitiveKind kind) {
  return kind == PrimitiveKind::kDetect || kind == PrimitiveKind::kSpeak;
}

bool NeedsStanding(PrimitiveKind kind) {
  return kind == PrimitiveKind::kTurn || kind == PrimitiveKind::kWalk ||
         kind == PrimitiveKind::kKick;
}

std::vector<Joint> ShoulderPitchJoints(std::string_view part) {
  if (part == "leftarm") return {Joint::kLShoulderPitch};
  if (part == "rightarm") return {Joint::kRShoulderPitch};
  return {Joint::kLShoulderPitch, Joint::kRShoulderPitch};
}

HeadAngles HeadTargetsOf(std::string_view direction, const PrimitiveTargets& targets) {
  if (direction == "left") return {targets.look_yaw_rad, 0.0};
  if (direction == "right") return {-targets.look_yaw_rad, 0.0};
  if (direction == "up") return {0.0, targets.look_up_pitch_rad};
  if (direction == "down") return {0.0, targets.look_down_pitch_rad};
  return {0.0, 0.0};  // forward
}

std::string_view ToString(PrimitiveKind kind) {
  for (const PrimitiveName& primitive : kPrimitives) {
    if (primitive.kind == kind) return primitive.name;
  }
  return "unknown";
}

Result<Primitive> ParsePrimitive(const Signature& signature) {
  for (const PrimitiveName& primitive : kPrimitives) {
    if (primitive.name != signature.action()) continue;
    const std::size_t arity = primitive.vocabulary.empty() ? 0 : 1;
    if (signature.arity() != arity) {
      return MakeError(
          ErrorCode::kInvalidArgument,
          fmt::format("{}: the Nao primitive {} takes {} argument{}", signature.key(),
                      primitive.name, arity, arity == 1 ? "" : "s"));
    }
    if (arity == 0) return Primitive{primitive.kind, ""};
    const Term& argument = signature.term().args()[0];
    const bool known = argument.kind() == Term::Kind::kConstant &&
                       std::ranges::find(primitive.vocabulary, argument.name()) !=
                           primitive.vocabulary.end();
    if (!known) {
      return MakeError(
          ErrorCode::kInvalidArgument,
          fmt::format("{}: {} takes one of {}; got '{}'", signature.key(), primitive.name,
                      JoinVocabulary(primitive.vocabulary), argument.ToString()));
    }
    return Primitive{primitive.kind, argument.name()};
  }
  return MakeError(ErrorCode::kNotFound,
                   fmt::format("{}: the simulated Nao has no primitive '{}'",
                               signature.key(), signature.action()));
}

JointState RestPosture(const PrimitiveTargets& targets, bool standing) {
  JointState state;
  const std::pair<Joint, double> arms[] = {
      {Joint::kLShoulderPitch, targets.lowered_shoulder_pitch_rad},
      {Joint::kRShoulderPitch, targets.lowered_shoulder_pitch_rad},
      {Joint::kLShoulderRoll, 0.15},
      {Joint::kRShoulderRoll, -0.15},
      {Joint::kLElbowYaw, -1.2},
      {Joint::kRElbowYaw, 1.2},
      {Joint::kLElbowRoll, -0.5},
      {Joint::kRElbowRoll, 0.5},
  };
  for (const auto& [joint, angle] : arms)
    SELFASSESS_CHECK(state.Set(joint, angle).has_value());
  ApplyTargets(LegTargets(standing ? kStandingLegs : kSittingLegs), state);
  return state;
}

bool LegsAt(const JointState& state, const LegPosture& legs, double tolerance_rad) {
  for (const JointTarget& target : LegTargets(legs)) {
    if (std::abs(state.angle(target.joint) - target.angle_rad) > tolerance_rad)
      return false;
  }
  return true;
}

double MotionPlan::DurationS() const {
  double total = 0.0;
  for (const MotionSegment& segment : segments)
    total += segment.move_s + segment.settle_s;
  return total;
}

JointState MotionPlan::StateAt(const JointState& from, double fraction) const {
  SELFASSESS_CHECK(fraction >= 0.0 && fraction <= 1.0);
  JointState state = from;
  double remaining_s = fraction * DurationS();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const MotionSegment& segment = segments[i];
    // At fraction 1 every segment is applied whole, whatever the rounding of the sums.
    if (remaining_s >= segment.move_s + segment.settle_s || fraction >= 1.0) {
      ApplyTargets(segment.targets, state);
      remaining_s -= segment.move_s + segment.settle_s;
      continue;
    }
    const double alpha =
        segment.move_s > 0 ? std::min(1.0, remaining_s / segment.move_s) : 1.0;
    for (const JointTarget& target : segment.targets) {
      const double start = state.angle(target.joint);
      double angle = start + alpha * (target.angle_rad - start);
      // Guard the last bit of rounding: stay between start and target.
      angle = std::clamp(angle, std::min(start, target.angle_rad),
                         std::max(start, target.angle_rad));
      SELFASSESS_CHECK(state.Set(target.joint, angle).has_value());
    }
    break;
  }
  return state;
}

std::vector<Joint> MotionPlan::MovingJointsAt(const JointState& from,
                                              double fraction) const {
  SELFASSESS_CHECK(fraction >= 0.0 && fraction <= 1.0);
  JointState start = from;
  double remaining_s = fraction * DurationS();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const MotionSegment& segment = segments[i];
    const double length_s = segment.move_s + segment.settle_s;
    if (remaining_s < length_s || i + 1 == segments.size()) {
      std::vector<Joint> moving;
      for (const JointTarget& target : segment.targets) {
        if (target.angle_rad != start.angle(target.joint)) moving.push_back(target.joint);
      }
      return moving;
    }
    ApplyTargets(segment.targets, start);
    remaining_s -= length_s;
  }
  return {};
}

Result<MotionPlan> PlanMotion(const Primitive& primitive, const JointState& from,
                              const SimulatedNaoOptions& options) {
  if (NeedsStanding(primitive.kind) && !LegsAt(from, kStandingLegs)) {
    return MakeError(ErrorCode::kFailedPrecondition,
                     fmt::format("{}({}) needs the standing posture; the legs are not in "
                                 "it (stand up first)",
                                 ToString(primitive.kind), primitive.argument));
  }
  MotionPlan plan;
  auto add = [&](std::vector<JointTarget> targets,
                 const JointState& start) -> Result<void> {
    auto segment = MakeSegment(std::move(targets), start, options, options.settle_s);
    if (!segment) return std::unexpected(segment.error());
    plan.segments.push_back(std::move(*segment));
    return Ok();
  };
  switch (primitive.kind) {
    case PrimitiveKind::kRaise:
    case PrimitiveKind::kLower: {
      const double pitch = primitive.kind == PrimitiveKind::kRaise
                               ? options.targets.raised_shoulder_pitch_rad
                               : options.targets.lowered_shoulder_pitch_rad;
      std::vector<JointTarget> targets;
      for (Joint joint : ShoulderPitchJoints(primitive.argument))
        targets.push_back({joint, pitch});
      if (auto ok = add(std::move(targets), from); !ok)
        return std::unexpected(ok.error());
      break;
    }
    case PrimitiveKind::kLook: {
      const HeadAngles head = HeadTargetsOf(primitive.argument, options.targets);
      if (auto ok =
              add({{Joint::kHeadYaw, head.yaw_rad}, {Joint::kHeadPitch, head.pitch_rad}},
                  from);
          !ok) {
        return std::unexpected(ok.error());
      }
      break;
    }
    case PrimitiveKind::kStand:
    case PrimitiveKind::kSit: {
      const LegPosture& goal =
          primitive.kind == PrimitiveKind::kStand ? kStandingLegs : kSittingLegs;
      JointState start = from;
      if (!LegsAt(from, goal, 0.0)) {
        // A posture change goes through the crouch, as Nao's posture transitions do.
        if (auto ok = add(PostureTargets(kCrouchLegs, from), from); !ok)
          return std::unexpected(ok.error());
        ApplyTargets(LegTargets(kCrouchLegs), start);
      }
      if (auto ok = add(PostureTargets(goal, start), start); !ok)
        return std::unexpected(ok.error());
      break;
    }
    case PrimitiveKind::kDetect:
      plan.segments.push_back(MotionSegment{{}, options.detect_time_s, 0.0});
      break;
    case PrimitiveKind::kSpeak:
      plan.segments.push_back(MotionSegment{{}, options.speech_time_s, 0.0});
      break;
    case PrimitiveKind::kTurn:
      return PlanTurn(primitive.argument, from, options);
    case PrimitiveKind::kWalk:
      return PlanWalk(primitive.argument, from, options);
    case PrimitiveKind::kKick:
      return PlanKick(from, options);
    case PrimitiveKind::kWave:
      return PlanWave(primitive.argument, from, options);
    case PrimitiveKind::kGrasp:
      return PlanGrasp(primitive.argument, from, options);
    case PrimitiveKind::kRelease:
      return PlanRelease(primitive.argument, from, options);
  }
  return plan;
}

}  // namespace selfassess
