#include "nao/whole_body_motion.h"

#include <utility>
#include <vector>

namespace selfassess {
namespace {

// One gait step swinging the left (swing_left) or right leg.
Result<void> GaitStep(MotionPlanBuilder& builder, bool swing_left, bool turning) {
  const bool support_left = !swing_left;
  if (auto ok = builder.Move(WeightShiftTargets(support_left, kGaitShiftRollRad)); !ok)
    return ok;
  std::vector<JointTarget> lift = OneLegTargets(kGaitLiftLegs, swing_left);
  std::vector<JointTarget> place = OneLegTargets(kStandingLegs, swing_left);
  if (turning) {
    lift.push_back({Joint::kLHipYawPitch, kTurnHipYawPitchRad});
    place.push_back({Joint::kLHipYawPitch, 0.0});
  }
  if (auto ok = builder.Move(std::move(lift)); !ok) return ok;
  if (auto ok = builder.Move(std::move(place)); !ok) return ok;
  return builder.Move(WeightShiftTargets(support_left, 0.0));
}

Result<MotionPlan> Gait(int steps, bool left_first, bool turning, const JointState& from,
                        const SimulatedNaoOptions& options) {
  MotionPlanBuilder builder(from, options);
  for (int step = 0; step < steps; ++step) {
    const bool swing_left = (step % 2 == 0) == left_first;
    if (auto ok = GaitStep(builder, swing_left, turning); !ok)
      return std::unexpected(ok.error());
  }
  return builder.Finish();
}

}  // namespace

std::vector<JointTarget> WeightShiftTargets(bool support_left, double roll_rad) {
  const double hip = support_left ? roll_rad : -roll_rad;
  return {{Joint::kLHipRoll, hip},
          {Joint::kRHipRoll, hip},
          {Joint::kLAnkleRoll, -hip},
          {Joint::kRAnkleRoll, -hip}};
}

Result<MotionPlan> PlanTurn(std::string_view side, const JointState& from,
                            const SimulatedNaoOptions& options) {
  return Gait(kTurnSteps, /*left_first=*/side == "left", /*turning=*/true, from, options);
}

Result<MotionPlan> PlanWalk(std::string_view /*heading*/, const JointState& from,
                            const SimulatedNaoOptions& options) {
  return Gait(kWalkSteps, /*left_first=*/true, /*turning=*/false, from, options);
}

Result<MotionPlan> PlanKick(const JointState& from, const SimulatedNaoOptions& options) {
  MotionPlanBuilder builder(from, options);
  constexpr bool kKickWithLeftLeg = false;  // the left leg supports, the right kicks
  if (auto ok = builder.Move(WeightShiftTargets(/*support_left=*/true, kKickShiftRollRad),
                             options.settle_s);
      !ok) {
    return std::unexpected(ok.error());
  }
  for (const LegPosture* legs : {&kKickChamberLegs, &kKickExtendLegs, &kStandingLegs}) {
    if (auto ok = builder.Move(OneLegTargets(*legs, kKickWithLeftLeg)); !ok)
      return std::unexpected(ok.error());
  }
  if (auto ok = builder.Move(WeightShiftTargets(true, 0.0)); !ok)
    return std::unexpected(ok.error());
  return builder.Finish();
}

Result<MotionPlan> PlanWave(std::string_view arm, const JointState& from,
                            const SimulatedNaoOptions& options) {
  const bool left = arm == "leftarm";
  const double mirror = left ? -1.0 : 1.0;  // the right arm's signs, mirrored for left
  const Joint pitch = left ? Joint::kLShoulderPitch : Joint::kRShoulderPitch;
  const Joint roll = left ? Joint::kLShoulderRoll : Joint::kRShoulderRoll;
  const Joint elbow_yaw = left ? Joint::kLElbowYaw : Joint::kRElbowYaw;
  const Joint elbow_roll = left ? Joint::kLElbowRoll : Joint::kRElbowRoll;
  MotionPlanBuilder builder(from, options);
  const std::vector<JointTarget> raise = {
      {pitch, kWaveShoulderPitchRad},
      {roll, -mirror * kWaveShoulderRollRad},
      {elbow_yaw, mirror * kWaveElbowYawRad},
      {elbow_roll, mirror * kWaveElbowRollHighRad},
  };
  const std::vector<JointTarget> back = {
      {pitch, from.angle(pitch)},
      {roll, from.angle(roll)},
      {elbow_yaw, from.angle(elbow_yaw)},
      {elbow_roll, from.angle(elbow_roll)},
  };
  for (std::vector<JointTarget> targets :
       {raise, std::vector<JointTarget>{{elbow_roll, mirror * kWaveElbowRollLowRad}},
        std::vector<JointTarget>{{elbow_roll, mirror * kWaveElbowRollHighRad}}, back}) {
    if (auto ok = builder.Move(std::move(targets)); !ok)
      return std::unexpected(ok.error());
  }
  return builder.Finish();
}

}  // namespace selfassess
