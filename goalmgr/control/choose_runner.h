// `choose: [ALTERNATIVES], by: success|duration`: runs the one alternative the goal
// manager picks when execution reaches the step (its choose_alternative callback, else
// the plan assessment now, ChooseByAssessment below).
//
//   - choose:                     choose by success ── alternative 2 ── wave(rightarm)
//       - [speak(greeting)]
//       - [wave(rightarm)]
//
// The node's justification names the choice while it runs ("alternative 2 of 2 (by
// success: 0.45 vs 0.81)"); it succeeds or fails with the alternative ("... succeeded",
// "... failed: ..."). An alternative that cannot be assessed, or an index out of
// range, fails the step (kUnsupported) without running anything.
#ifndef SELFASSESS_GOALMGR_CONTROL_CHOOSE_RUNNER_H_
#define SELFASSESS_GOALMGR_CONTROL_CHOOSE_RUNNER_H_

#include "goalmgr/control/control_runner.h"
#include "plans/plan_assessor.h"

namespace selfassess {

// The default choice for a `choose` step: the alternative `assessor` prefers now, in
// `context` (PlanAssessor::RankAlternatives): by success the highest P(success) of the
// alternative's plan (exact where the plan allows, else sampled; shared signatures
// counted once), by duration the lowest median duration given success (sampled,
// seeded); ties go to the first alternative. The reason lists the figures: "by
// success: 0.15 vs 0.45", "by duration: 2.0 s vs 3.5 s" ("unknown" for an alternative
// that never succeeded in the simulation). Errors: those of the assessment (an
// alternative naming an unknown action, a plan beyond the build limits). Nothing is
// modified. REQUIRES: choose_step.kind == Step::Kind::kChoose.
[[nodiscard]] Result<AlternativeChoice> ChooseByAssessment(const Step& choose_step,
                                                           const Bindings& bindings,
                                                           const Context& context,
                                                           const PlanAssessor& assessor);

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_CONTROL_CHOOSE_RUNNER_H_
