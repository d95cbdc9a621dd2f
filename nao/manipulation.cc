#include "nao/manipulation.h"

#include <utility>
#include <vector>

namespace selfassess {

double GripOpeningOf(std::string_view object) {
  if (object == "cup") return 0.35;
  if (object == "ball") return 0.45;
  SELFASSESS_CHECK(object == "toy" && "not a graspable object");
  return 0.20;
}

Result<MotionPlan> PlanGrasp(std::string_view object, const JointState& from,
                             const SimulatedNaoOptions& options) {
  const double settle_s = options.settle_s;
  MotionPlanBuilder plan(from, options);
  const HeadAngles down = HeadTargetsOf("down", options.targets);  // as look(down)
  if (auto ok = plan.Move({{Joint::kHeadYaw, down.yaw_rad},
                           {Joint::kHeadPitch, down.pitch_rad}});
      !ok) {
    return std::unexpected(ok.error());
  }
  plan.Wait(options.detect_time_s);
  const std::vector<JointTarget> steps[] = {
      {{Joint::kRShoulderPitch, kGraspReachShoulderPitchRad},
       {Joint::kRElbowRoll, kGraspBentElbowRollRad},
       {Joint::kRHand, kHandOpen}},
      {{Joint::kRElbowRoll, kGraspReachElbowRollRad}},
      {{Joint::kRHand, GripOpeningOf(object)}},
      {{Joint::kRShoulderPitch, kGraspLiftShoulderPitchRad},
       {Joint::kHeadYaw, from.angle(Joint::kHeadYaw)},
       {Joint::kHeadPitch, from.angle(Joint::kHeadPitch)}},
  };
  // reach: no settle; approach, close and lift: settle.
  const double settles[] = {0.0, settle_s, settle_s, settle_s};
  for (std::size_t i = 0; i < std::size(steps); ++i) {
    if (auto ok = plan.Move(steps[i], settles[i]); !ok) return std::unexpected(ok.error());
  }
  return plan.Finish();
}

Result<MotionPlan> PlanRelease(std::string_view /*object*/, const JointState& from,
                               const SimulatedNaoOptions& options) {
  const double settle_s = options.settle_s;
  const JointState rest = RestPosture(options.targets, /*standing=*/true);
  MotionPlanBuilder plan(from, options);
  const std::vector<JointTarget> steps[] = {
      {{Joint::kRShoulderPitch, kGraspReachShoulderPitchRad}},
      {{Joint::kRHand, kHandOpen}},
      {{Joint::kRElbowRoll, kGraspBentElbowRollRad}},
      {{Joint::kRShoulderPitch, rest.angle(Joint::kRShoulderPitch)},
       {Joint::kRElbowRoll, rest.angle(Joint::kRElbowRoll)},
       {Joint::kRHand, kHandClosed}},
  };
  // lower and rest: settle; open and withdraw: none.
  const double settles[] = {settle_s, 0.0, 0.0, settle_s};
  for (std::size_t i = 0; i < std::size(steps); ++i) {
    if (auto ok = plan.Move(steps[i], settles[i]); !ok) return std::unexpected(ok.error());
  }
  return plan.Finish();
}

JointState ClosedOnNothing(JointState reached) {
  SELFASSESS_CHECK(reached.Set(Joint::kRHand, kHandClosed).has_value());
  return reached;
}

}  // namespace selfassess
