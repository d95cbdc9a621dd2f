#include "goalmgr/control/choose_runner.h"

#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "goalmgr/control/loop_runner.h"
#include "goalmgr/control/runners.h"
#include "model/number_format.h"

namespace selfassess {

Result<AlternativeChoice> ChooseByAssessment(const Step& choose_step,
                                             const Bindings& bindings,
                                             const Context& context,
                                             const PlanAssessor& assessor) {
  SELFASSESS_CHECK(choose_step.kind == Step::Kind::kChoose);
  auto ranking = assessor.RankAlternatives(choose_step, bindings, context);
  if (!ranking) return std::unexpected(ranking.error());
  const bool by_success = ranking->by == ChooseBy::kSuccess;
  std::string figures;
  for (std::size_t i = 0; i < ranking->figures.size(); ++i) {
    if (i > 0) figures += " vs ";
    const double figure = ranking->figures[i];
    // An alternative that never succeeded in the simulation has no time given success.
    // Side by side: the same decimals for each ("0.80 vs 0.83", "2.0 s vs 3.5 s").
    figures +=
        by_success ? FormatNumber(figure, {.decimals = 2, .keep_trailing_zeros = true})
        : std::isfinite(figure)
            ? FormatNumber(figure, {.decimals = 1, .keep_trailing_zeros = true}) + " s"
            : std::string("unknown");
  }
  return AlternativeChoice{ranking->chosen,
                           fmt::format("by {}: {}", ToString(ranking->by), figures)};
}

namespace {

class ChooseRunner : public LoopRunner {
 public:
  void Start(ControlHost& host, NodeId node) override;

 private:
  void Ended(ControlHost& host, NodeId node, bool succeeded,
             const std::string& reason) override;
  // One group: the chosen alternative.
  std::string GroupLabel(int) const override {
    return fmt::format("alternative {}", alternative_ + 1);
  }
  const std::vector<Step>& GroupSteps(const Step& step) const override {
    return step.alternatives[alternative_];
  }

  int alternative_ = 0;
  std::string choice_;  // "alternative 2 of 2 (by success: 0.45 vs 0.81)"
};

void ChooseRunner::Start(ControlHost& host, NodeId node) {
  const ExecutionNode& control = host.execution_tree().node(node);
  const Step& step = *control.step;
  auto choice = host.ChooseAlternative(step, control.arguments, control.context);
  if (!choice) {
    host.End(node, ActionStatus::kFailed,
             Because(Justification::Reason::kUnsupported,
                     fmt::format("its alternatives cannot be assessed: {}",
                                 choice.error().message)));
    return;
  }
  const int count = static_cast<int>(step.alternatives.size());
  if (choice->index < 0 || choice->index >= count) {
    host.End(node, ActionStatus::kFailed,
             Because(Justification::Reason::kUnsupported,
                     fmt::format("alternative {} was chosen ({}), but the step has {}",
                                 choice->index + 1, choice->reason, count)));
    return;
  }
  alternative_ = choice->index;
  choice_ =
      fmt::format("alternative {} of {} ({})", alternative_ + 1, count, choice->reason);
  host.execution_tree().node(node).justification =
      Because(Justification::Reason::kNone, choice_);
  host.NotifyNode(node);
  StartNextGroup(host, node);
}

void ChooseRunner::Ended(ControlHost& host, NodeId node, bool succeeded,
                         const std::string& reason) {
  if (succeeded) {
    host.End(node, ActionStatus::kSucceeded,
             Because(Justification::Reason::kSucceeded, choice_ + " succeeded"));
  } else {
    host.End(node, ActionStatus::kFailed,
             Because(Justification::Reason::kStepFailed, choice_ + " failed: " + reason,
                     std::nullopt, 0));
  }
}

}  // namespace

std::unique_ptr<ControlRunner> MakeChooseRunner() {
  return std::make_unique<ChooseRunner>();
}

}  // namespace selfassess
