#include "model/action_script.h"

#include <fmt/format.h>

#include "model/enum_names.h"

namespace selfassess {
namespace {

std::string StepsToString(const std::vector<Step>& steps) {
  std::string out = "[";
  for (std::size_t i = 0; i < steps.size(); ++i) {
    if (i > 0) out += ", ";
    out += steps[i].ToString();
  }
  out += "]";
  return out;
}

}  // namespace

std::string SourceLocation::ToString() const {
  if (line <= 0) return file;
  return fmt::format("{}:{}:{}", file, line, column);
}

constexpr EnumNames<ChooseBy, 2> kChooseByNames{"choose by", "success|duration"};
constexpr EnumNames<Step::Kind, 5> kStepKindNames{"step kind", "action|if|retry|choose|repeat"};

std::string_view ToString(ChooseBy by) { return kChooseByNames.Name(by); }

Result<ChooseBy> ParseChooseBy(std::string_view text) {
  if (auto by = kChooseByNames.Find(text)) return *by;
  return MakeError(ErrorCode::kParse,
                   fmt::format("expected success or duration, got '{}'", text));
}

std::string_view ToString(Step::Kind kind) { return kStepKindNames.Name(kind); }

Step Step::Action(Term action, SourceLocation location) {
  Step step;
  step.kind = Kind::kAction;
  step.action = std::move(action);
  step.location = std::move(location);
  return step;
}

std::string Step::ToString() const {
  switch (kind) {
    case Kind::kAction:
      return action.ToString();
    case Kind::kIf: {
      std::string out = "if " + JoinTerms(conditions, " and ");
      if (p) out += fmt::format(" (p {})", *p);
      out += " then " + StepsToString(then_steps);
      if (!else_steps.empty()) out += " else " + StepsToString(else_steps);
      return out;
    }
    case Kind::kRetry:
      return fmt::format("retry {} {}", attempts, StepsToString(body));
    case Kind::kRepeat:
      return fmt::format("repeat {} {}", times, StepsToString(body));
    case Kind::kChoose: {
      std::string out = fmt::format("choose by {} ", selfassess::ToString(by));
      for (std::size_t i = 0; i < alternatives.size(); ++i) {
        if (i > 0) out += " | ";
        out += StepsToString(alternatives[i]);
      }
      return out;
    }
  }
  return action.ToString();
}

Term ActionScript::Head() const {
  std::vector<Term> variables;
  variables.reserve(args.size());
  for (const ArgumentSpec& arg : args) variables.push_back(Term::Variable(arg.variable));
  return Term::Compound(name, std::move(variables));
}

}  // namespace selfassess
