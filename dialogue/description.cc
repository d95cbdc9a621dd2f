#include "dialogue/description.h"

#include <fmt/format.h>

#include "dialogue/say.h"

namespace selfassess {
namespace {

std::string ConditionWords(const std::vector<Term>& conditions, const Bindings& bindings) {
  std::vector<std::string> words;
  for (const Term& condition : conditions) words.push_back(Substitute(condition, bindings).ToString());
  return JoinClauses(words);
}

std::string BranchOrNothing(const ActionLibrary& library, const std::vector<Step>& steps,
                            const Bindings& bindings) {
  if (steps.empty()) return "I do nothing";
  return DescribeSteps(library, steps, bindings);
}

}  // namespace

std::string DescribeStep(const ActionLibrary& library, const Step& step,
                         const Bindings& bindings) {
  switch (step.kind) {
    case Step::Kind::kAction:
      return "I " + SayAction(library, Substitute(step.action, bindings));
    case Step::Kind::kIf: {
      std::string out = fmt::format("if {}, {}", ConditionWords(step.conditions, bindings),
                                    BranchOrNothing(library, step.then_steps, bindings));
      if (!step.else_steps.empty()) {
        out += ", otherwise " + DescribeSteps(library, step.else_steps, bindings);
      }
      return out;
    }
    case Step::Kind::kRetry:
      return fmt::format("{} (trying up to {} {})",
                         BranchOrNothing(library, step.body, bindings), step.attempts,
                         step.attempts == 1 ? "time" : "times");
    case Step::Kind::kRepeat: {
      std::string body = BranchOrNothing(library, step.body, bindings);
      if (step.times == 1) return body + " once";
      return fmt::format("{} {} times", body, step.times);
    }
    case Step::Kind::kChoose: {
      std::vector<std::string> alternatives;
      for (const std::vector<Step>& alternative : step.alternatives) {
        alternatives.push_back(BranchOrNothing(library, alternative, bindings));
      }
      return JoinAlternatives(alternatives);
    }
  }
  return step.ToString();
}

std::string DescribeSteps(const ActionLibrary& library, const std::vector<Step>& steps,
                          const Bindings& bindings) {
  std::vector<std::string> clauses;
  clauses.reserve(steps.size());
  for (const Step& step : steps) clauses.push_back(DescribeStep(library, step, bindings));
  return JoinClauses(clauses);
}

Result<std::string> DescribeHow(const ActionLibrary& library, const Term& action) {
  auto match = library.Find(action);
  if (!match) {
    return MakeError(ErrorCode::kNotFound,
                     fmt::format("no action script for {}", action.ToString()));
  }
  const ActionScript& script = *match->script;
  const std::string said = FillSay(script.say, match->bindings);
  if (script.primitive) {
    return fmt::format("To {}, I just {}: it is one of my basic actions.", said, said);
  }
  if (script.steps.empty()) return fmt::format("To {}, I do nothing: it has no steps.", said);
  return fmt::format("To {}, {}.", said, DescribeSteps(library, script.steps, match->bindings));
}

}  // namespace selfassess
