// The control steps of the GoalExecutor (DESIGN.md section 4) as frames of its machine:
// `if` decided by the beliefs or by an observation, `retry`, `repeat` and `choose` as
// loops over groups of steps; and the choice of a choose step's alternative by the plan
// assessment.
// The tree shape of each control step is described in goalmgr/executor.h.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "estimators/plan_assessor.h"
#include "goalmgr/executor.h"

namespace selfassess {
namespace {

Justification Because(Justification::Reason reason, std::string text,
                      std::optional<Term> condition = std::nullopt,
                      std::optional<int> step = std::nullopt) {
  return Justification{reason, std::move(condition), step, std::move(text)};
}

// The signature an observed conjunction is recorded under: the condition itself,
// far(person), or and(c1, c2, ...) for a conjunction.
Term ConditionSignature(const std::vector<Term>& conditions) {
  if (conditions.size() == 1) return conditions.front();
  return Term::Compound("and", conditions);
}

// Brings the beliefs in line with an observed truth value: a condition that held is
// asserted, one that did not is retracted (for not(P) the other way round: P is retracted
// when not(P) held, asserted when it did not). A fact derived by a rule is not removed by
// retracting it.
Result<void> ApplyObserved(BeliefStore& beliefs, const Term& condition, bool held) {
  const bool negated = condition.kind() == Term::Kind::kCompound &&
                       condition.name() == "not" && condition.arity() == 1;
  const Term& fact = negated ? condition.args().front() : condition;
  if (held != negated) return beliefs.Assert(fact);
  beliefs.Retract(fact);
  return Ok();
}

std::string GroupLabel(const Step& step, int run, int alternative) {
  switch (step.kind) {
    case Step::Kind::kRetry:
      return fmt::format("attempt {}", run);
    case Step::Kind::kRepeat:
      return fmt::format("run {}", run);
    default:
      return fmt::format("alternative {}", alternative + 1);
  }
}

}  // namespace

Result<AlternativeChoice> ChooseByAssessment(const Step& choose_step, const Bindings& bindings,
                                             const Context& context,
                                             const ActionLibrary& library,
                                             const PerformanceModel& model,
                                             const BeliefStore* beliefs,
                                             const AssessorOptions& options) {
  SELFASSESS_CHECK(choose_step.kind == Step::Kind::kChoose);
  auto ranking =
      PlanAssessor(library, model, beliefs, options).RankAlternatives(choose_step, bindings, context);
  if (!ranking) return std::unexpected(ranking.error());
  const bool by_success = ranking->by == ChooseBy::kSuccess;
  std::string figures;
  for (std::size_t i = 0; i < ranking->figures.size(); ++i) {
    if (i > 0) figures += " vs ";
    const double figure = ranking->figures[i];
    // An alternative that never succeeded in the simulation has no time given success.
    figures += by_success                ? fmt::format("{:.2f}", figure)
               : std::isfinite(figure) ? fmt::format("{:.1f} s", figure)
                                       : std::string("unknown");
  }
  return AlternativeChoice{ranking->chosen,
                           fmt::format("by {}: {}", ToString(ranking->by), figures)};
}

void GoalExecutor::StartControl(NodeId id) {
  ExecutionNode& node = tree_.node(id);
  SELFASSESS_CHECK(node.step != nullptr);
  node.status = ActionStatus::kRunning;
  node.ran = true;
  NotifyNode(id);
  if (node.step->kind == Step::Kind::kIf) {
    StartIf(id);
  } else {
    StartLoop(id);
  }
}

void GoalExecutor::StartIf(NodeId id) {
  std::string why;
  std::optional<bool> held = DecideIf(id, why);
  if (!held) {
    Finish(id, ActionStatus::kFailed,
           Because(Justification::Reason::kConditionError, why));
    return;
  }
  const Step& step = *tree_.node(id).step;
  const std::vector<Step>& branch = *held ? step.then_steps : step.else_steps;
  if (branch.empty()) {
    Finish(id, ActionStatus::kSucceeded,
           Because(Justification::Reason::kSucceeded,
                   why + ", and there is no else branch"));
    return;
  }
  why += *held ? ", so the then branch ran" : ", so the else branch ran";
  tree_.node(id).justification =
      Because(Justification::Reason::kNone, why);  // while it runs
  NotifyNode(id);
  AddStepNodes(id, branch);
  Frame frame;
  frame.kind = Frame::Kind::kGroup;
  frame.node = id;
  frame.steps = tree_.StepChildren(id);
  frame.why = std::move(why);
  frames_.push_back(std::move(frame));
}

std::optional<bool> GoalExecutor::DecideIf(NodeId if_node, std::string& why) {
  const Step& step = *tree_.node(if_node).step;
  const Bindings bindings = tree_.node(if_node).arguments;
  const NodeId check_id = AddCheck(if_node, "if", step.conditions);
  const std::vector<Term> conditions = tree_.node(check_id).conditions;  // substituted
  const std::string conjunction = JoinTerms(conditions, " and ");

  // A `p:` condition is observed when the robot can observe every conjunct.
  std::vector<bool> observed;
  if (step.p && std::all_of(conditions.begin(), conditions.end(),
                            [](const Term& condition) { return condition.IsGround(); })) {
    for (const Term& condition : conditions) {
      std::optional<bool> value = env_.robot->Observe(condition);
      if (!value) break;
      observed.push_back(*value);
    }
    if (observed.size() != conditions.size()) observed.clear();
  }

  bool held = false;
  std::optional<Term> deciding;
  std::string how;
  std::string notes;
  if (!observed.empty()) {
    held =
        std::all_of(observed.begin(), observed.end(), [](bool value) { return value; });
    for (std::size_t i = 0; i < conditions.size(); ++i) {
      if (!observed[i] && !deciding) deciding = conditions[i];
      if (auto applied = ApplyObserved(*env_.beliefs, conditions[i], observed[i]);
          !applied) {
        notes += fmt::format("; {} could not be applied to the beliefs: {}",
                             conditions[i].ToString(), applied.error().message);
      }
    }
    how = "observed by the robot";
  } else {
    auto holds = env_.beliefs->HoldsAll(step.conditions, bindings);
    if (!holds) {
      SettleCheck(check_id, std::unexpected(holds.error()));  // a kConditionError
      why = fmt::format("the condition {} could not be evaluated: {}", conjunction,
                        holds.error().message);
      return std::nullopt;
    }
    held = *holds;
    if (!held) {
      auto failing = env_.beliefs->FirstFailing(step.conditions, bindings);
      if (failing && failing->has_value()) deciding = **failing;
    }
    how = step.p ? "by the beliefs: the robot could not observe it" : "by the beliefs";
  }
  why = fmt::format("{} {} ({})", conjunction, held ? "held" : "did not hold", how);
  ExecutionNode& node = tree_.node(check_id);
  node.status = held ? ActionStatus::kSucceeded : ActionStatus::kFailed;
  node.justification = Because(
      held ? Justification::Reason::kSucceeded : Justification::Reason::kConditionFalse,
      why + notes, deciding);
  NotifyNode(check_id);
  if (!observed.empty()) RecordCondition(check_id, ConditionSignature(conditions), held);
  return held;
}

void GoalExecutor::RecordCondition(NodeId check_node, const Term& signature_term,
                                   bool held) {
  auto signature = Signature::FromTerm(signature_term);
  if (!signature) return;
  const ExecutionNode& node = tree_.node(check_node);
  Observation observation{*signature, node.context,
                          held ? Outcome::kSuccess : Outcome::kFailure, 0.0};
  if (!env_.model->Record(observation)) return;
  for (ExecutionObserver* observer : env_.observers) {
    observer->OnExecution(goal_, node, observation);
  }
}

void GoalExecutor::StartLoop(NodeId id) {
  const Step& step = *tree_.node(id).step;
  Frame frame;
  frame.kind = Frame::Kind::kLoop;
  frame.node = id;
  frame.control = &step;
  switch (step.kind) {
    case Step::Kind::kRetry:
      frame.count = std::max(step.attempts, 1);
      break;
    case Step::Kind::kRepeat:
      if (step.times <= 0) {
        Finish(id, ActionStatus::kSucceeded,
               Because(Justification::Reason::kSucceeded,
                       "it was to run 0 times: nothing to do"));
        return;
      }
      frame.count = step.times;
      break;
    case Step::Kind::kChoose: {
      const ExecutionNode& node = tree_.node(id);
      AlternativeChoice choice;
      if (env_.choose_alternative) {
        choice.index = env_.choose_alternative(step, node.arguments, node.context);
        choice.reason = "chosen by the choose_alternative callback";
      } else {
        auto assessed = ChooseByAssessment(step, node.arguments, node.context, *env_.library,
                                           *env_.model, env_.beliefs, env_.assessment_options);
        if (!assessed) {
          Finish(id, ActionStatus::kFailed,
                 Because(Justification::Reason::kUnsupported,
                         fmt::format("its alternatives cannot be assessed: {}",
                                     assessed.error().message)));
          return;
        }
        choice = std::move(*assessed);
      }
      const int count = static_cast<int>(step.alternatives.size());
      if (choice.index < 0 || choice.index >= count) {
        Finish(id, ActionStatus::kFailed,
               Because(Justification::Reason::kUnsupported,
                       fmt::format("alternative {} was chosen ({}), but the step has {}",
                                   choice.index + 1, choice.reason, count)));
        return;
      }
      frame.count = 1;
      frame.alternative = choice.index;
      frame.why = fmt::format("alternative {} of {} ({})", choice.index + 1, count,
                              choice.reason);
      tree_.node(id).justification = Because(Justification::Reason::kNone, frame.why);
      NotifyNode(id);
      break;
    }
    default:
      SELFASSESS_CHECK(false && "StartLoop is for retry, repeat and choose");
  }
  frames_.push_back(std::move(frame));
  StartGroup();
}

void GoalExecutor::StartGroup() {
  Frame& loop = frames_.back();
  SELFASSESS_CHECK(loop.kind == Frame::Kind::kLoop);
  const Step& step = *loop.control;
  const int run = ++loop.runs;
  const std::vector<Step>& body =
      step.kind == Step::Kind::kChoose ? step.alternatives[loop.alternative] : step.body;
  const NodeId loop_node = loop.node;
  ExecutionNode group;
  group.kind = ExecutionNode::Kind::kControl;
  group.label = GroupLabel(step, run, loop.alternative);
  group.action = Term::String(group.label);
  group.arguments = tree_.node(loop_node).arguments;
  group.context = env_.robot->CurrentContext();
  group.start_s = env_.clock->NowS();
  group.status = ActionStatus::kRunning;
  group.ran = true;
  const NodeId group_id = tree_.Add(std::move(group), loop_node);
  NotifyNode(group_id);
  AddStepNodes(group_id, body);
  Frame frame;
  frame.kind = Frame::Kind::kGroup;
  frame.node = group_id;
  frame.steps = tree_.StepChildren(group_id);
  frames_.push_back(std::move(frame));  // `loop` is invalid from here on
}

void GoalExecutor::GroupEnded(NodeId group) {
  const Frame& loop = frames_.back();
  SELFASSESS_CHECK(loop.kind == Frame::Kind::kLoop);
  const Step& step = *loop.control;
  const NodeId loop_node = loop.node;
  const int runs = loop.runs;
  const int count = loop.count;
  const std::string choice = loop.why;
  const ActionStatus status = tree_.node(group).status;
  const std::string label = tree_.node(group).label;
  const std::string reason = tree_.node(group).justification.text;
  auto end_loop = [&](ActionStatus end_status, Justification justification) {
    frames_.pop_back();
    Finish(loop_node, end_status, std::move(justification));
  };
  if (status == ActionStatus::kCanceled) {
    end_loop(ActionStatus::kCanceled,
             Because(Justification::Reason::kCanceled, label + " was canceled",
                     std::nullopt, runs - 1));
    return;
  }
  const bool succeeded = status == ActionStatus::kSucceeded;
  switch (step.kind) {
    case Step::Kind::kRetry:
      if (succeeded) {
        end_loop(ActionStatus::kSucceeded,
                 Because(Justification::Reason::kSucceeded,
                         fmt::format("attempt {} of {} succeeded", runs, count)));
      } else if (runs < count) {
        StartGroup();  // the failed attempt's failure post-conditions stay applied
      } else {
        end_loop(ActionStatus::kFailed,
                 Because(Justification::Reason::kStepFailed,
                         count == 1 ? fmt::format("its only attempt failed: {}", reason)
                                    : fmt::format("all {} attempts failed; the last: {}",
                                                  count, reason),
                         std::nullopt, runs - 1));
      }
      return;
    case Step::Kind::kRepeat:
      if (!succeeded) {
        end_loop(ActionStatus::kFailed,
                 Because(Justification::Reason::kStepFailed,
                         fmt::format("run {} of {} failed: {}", runs, count, reason),
                         std::nullopt, runs - 1));
      } else if (runs < count) {
        StartGroup();
      } else {
        end_loop(ActionStatus::kSucceeded,
                 Because(Justification::Reason::kSucceeded,
                         count == 1 ? std::string("its only run succeeded")
                                    : fmt::format("all {} runs succeeded", count)));
      }
      return;
    default:  // kChoose: one group, the chosen alternative
      if (succeeded) {
        end_loop(ActionStatus::kSucceeded,
                 Because(Justification::Reason::kSucceeded, choice + " succeeded"));
      } else {
        end_loop(ActionStatus::kFailed,
                 Because(Justification::Reason::kStepFailed,
                         choice + " failed: " + reason, std::nullopt, 0));
      }
      return;
  }
}

}  // namespace selfassess
