#include "nao/sim_nao.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "model/action_script.h"
#include "nao/manipulation.h"
#include "nao/motion.h"
#include "model/number_format.h"

namespace selfassess {
namespace {

constexpr double kPostureToleranceRad = 0.02;

bool Near(double angle, double target) {
  return std::abs(angle - target) <= kPostureToleranceRad;
}

// The draws of one Execute(), taken together so every call consumes the same amount.
struct ExecutionDraws {
  double noise_z;
  double success_u;
  double stall_u;
  double joint_u;
};

// The primitives whose failure is in the world rather than a stalled joint.
bool FailsInTheWorld(PrimitiveKind kind) {
  return MovesNoJoint(kind) || NeedsStanding(kind) || kind == PrimitiveKind::kGrasp ||
         kind == PrimitiveKind::kRelease;
}

// Why a detect, speak, turn, walk, kick, grasp or release failed, with the context
// when there is one: "no ball detected (light=dark)", "kick(ball): missed the ball
// (floor=grass)", "grasp(cup): the hand closed on nothing: cup slipped
// (clutter=high)".
std::string WorldFailure(const Signature& signature, const Primitive& primitive,
                         const Context& context) {
  const std::string where =
      context.empty() ? "" : fmt::format(" ({})", context.ToString());
  switch (primitive.kind) {
    case PrimitiveKind::kDetect:
      return fmt::format("no {} detected{}", primitive.argument, where);
    case PrimitiveKind::kSpeak:
      return fmt::format("{}: text-to-speech failed", signature.key());
    case PrimitiveKind::kTurn:
      return fmt::format("{}: the feet slipped and the turn fell short{}",
                         signature.key(), where);
    case PrimitiveKind::kWalk:
      return fmt::format("{}: the feet slipped and the walk fell short{}",
                         signature.key(), where);
    case PrimitiveKind::kKick:
      return fmt::format("{}: missed the ball{}", signature.key(), where);
    case PrimitiveKind::kGrasp:
      return fmt::format("{}: the hand closed on nothing: {} slipped{}", signature.key(),
                         primitive.argument, where);
    case PrimitiveKind::kRelease:
      return fmt::format("{}: the {} fell over as the hand let go{}", signature.key(),
                         primitive.argument, where);
    default:
      return fmt::format("{} failed{}", signature.key(), where);
  }
}

}  // namespace

SimulatedNao::SimulatedNao(Clock& clock, Options options, Context context)
    : clock_(clock),
      options_(std::move(options)),
      ground_truth_(options_),
      context_(std::move(context)),
      joints_(RestPosture(options_.targets, options_.start_standing)),
      random_(options_.seed) {
  SELFASSESS_CHECK(GroundTruth::ValidateContext(context_).has_value());
}

bool SimulatedNao::CanExecute(const Signature& primitive) const {
  return ParsePrimitive(primitive).has_value();
}

PrimitiveResult SimulatedNao::Execute(const Signature& primitive, std::stop_token stop) {
  JointState from;
  Context context;
  ExecutionDraws draws{};
  {
    std::lock_guard lock(mutex_);
    ++execution_count_;
    from = joints_;
    context = context_;
    draws.noise_z = random_.Normal();
    draws.success_u = random_.Uniform();
    draws.stall_u = random_.Uniform();
    draws.joint_u = random_.Uniform();
  }

  auto parsed = ParsePrimitive(primitive);
  if (!parsed) return PrimitiveResult{Outcome::kFailure, 0.0, parsed.error().message};
  auto plan = PlanMotion(*parsed, from, options_);
  if (!plan) {
    return PrimitiveResult{Outcome::kFailure, 0.0,
                           fmt::format("{}: {}", primitive.key(), plan.error().message)};
  }

  const bool success =
      draws.success_u < ground_truth_.SuccessProbability(primitive, context);
  const double median_s =
      plan->DurationS() * ground_truth_.SlowdownFactor(primitive, context);
  const double full_s =
      median_s *
      std::exp(ground_truth_.DurationLogSd(primitive, context) * draws.noise_z);
  // A failed detect, speak, turn, walk, kick, grasp or release runs to its end; other
  // motions stall.
  const bool runs_to_end = FailsInTheWorld(parsed->kind);
  // The fraction of the motion that runs before it ends (success) or stalls.
  const double end_fraction = success || runs_to_end ? 1.0 : 0.2 + 0.7 * draws.stall_u;
  const double planned_s = end_fraction * full_s;

  const double slept_s = clock_.SleepFor(planned_s, stop);
  const bool canceled = slept_s < planned_s;
  const double reached_fraction =
      canceled ? (full_s > 0.0 ? std::clamp(slept_s / full_s, 0.0, 1.0) : 0.0)
               : end_fraction;
  JointState reached = plan->StateAt(from, reached_fraction);
  // A failed grasp closed its hand on nothing.
  if (!success && !canceled && parsed->kind == PrimitiveKind::kGrasp) {
    reached = ClosedOnNothing(std::move(reached));
  }
  {
    std::lock_guard lock(mutex_);
    joints_ = reached;
  }

  if (canceled) {
    return PrimitiveResult{
        Outcome::kCanceled, slept_s,
        fmt::format("{} canceled after {} s", primitive.key(),
                    FormatNumber(slept_s, {.decimals = 2, .keep_trailing_zeros = true}))};
  }
  if (success) return PrimitiveResult{Outcome::kSuccess, slept_s, ""};
  if (runs_to_end) {
    return PrimitiveResult{Outcome::kFailure, slept_s,
                           WorldFailure(primitive, *parsed, context)};
  }
  std::vector<Joint> moving = plan->MovingJointsAt(from, end_fraction);
  if (moving.empty()) {
    for (const JointTarget& target : plan->segments.front().targets) {
      moving.push_back(target.joint);
    }
  }
  const std::size_t index = std::min(
      moving.size() - 1, static_cast<std::size_t>(draws.joint_u * moving.size()));
  const Joint stalled = moving[index];
  return PrimitiveResult{
      Outcome::kFailure, slept_s,
      fmt::format("{} stalled at {} rad", ToString(stalled),
                  FormatNumber(reached.angle(stalled),
                               {.decimals = 2, .keep_trailing_zeros = true}))};
}

Context SimulatedNao::CurrentContext() const {
  std::lock_guard lock(mutex_);
  return context_;
}

Result<void> SimulatedNao::SetContext(Context context) {
  if (auto ok = GroundTruth::ValidateContext(context); !ok) return ok;
  std::lock_guard lock(mutex_);
  context_ = std::move(context);
  return Ok();
}

std::optional<bool> SimulatedNao::Observe(const Term& condition) {
  std::lock_guard lock(mutex_);
  if (auto body = ObserveBody(condition, joints_)) return body;
  auto p = ground_truth_.ObservationProbability(condition, context_);
  if (!p) return std::nullopt;
  return random_.Bernoulli(*p);
}

std::optional<bool> SimulatedNao::ObserveBody(const Term& condition,
                                              const JointState& joints) const {
  if (condition.kind() != Term::Kind::kCompound || condition.arity() != 1)
    return std::nullopt;
  const Term& argument = condition.args()[0];
  if (argument.kind() != Term::Kind::kConstant) return std::nullopt;
  const std::string& name = condition.name();
  const std::string& value = argument.name();
  const PrimitiveTargets& targets = options_.targets;

  if ((name == "standing" || name == "sitting") && value == kSelfConstant) {
    return LegsAt(joints, name == "standing" ? kStandingLegs : kSittingLegs,
                  kPostureToleranceRad);
  }
  if ((name == "up" || name == "down") &&
      std::ranges::find(kBodyParts, value) != kBodyParts.end()) {
    const double target = name == "up" ? targets.raised_shoulder_pitch_rad
                                       : targets.lowered_shoulder_pitch_rad;
    return std::ranges::all_of(ShoulderPitchJoints(value), [&](Joint joint) {
      return Near(joints.angle(joint), target);
    });
  }
  if (name == "looking" && std::ranges::find(kDirections, value) != kDirections.end()) {
    const HeadAngles head = HeadTargetsOf(value, targets);
    return Near(joints.angle(Joint::kHeadYaw), head.yaw_rad) &&
           Near(joints.angle(Joint::kHeadPitch), head.pitch_rad);
  }
  return std::nullopt;
}

JointState SimulatedNao::joint_state() const {
  std::lock_guard lock(mutex_);
  return joints_;
}

std::size_t SimulatedNao::execution_count() const {
  std::lock_guard lock(mutex_);
  return execution_count_;
}

}  // namespace selfassess
