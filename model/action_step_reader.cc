#include "model/action_step_reader.h"

#include <fmt/format.h>

#include <string>
#include <utility>

#include "model/action_library_syntax.h"
#include "model/library_limits.h"

namespace selfassess::internal {
namespace {

// Control steps nest at most this deep (also stops a cyclic YAML alias, &a [*a]).
constexpr int kMaxStepNesting = 64;

// Reads the steps of one script, recording each action step as a reference.
class StepReader {
 public:
  StepReader(const FieldReader& reader, std::size_t caller,
             std::vector<StepReference>* references, StepBudget* budget)
      : reader_(reader), caller_(caller), references_(references), budget_(budget) {}

  Result<std::vector<Step>> ReadStepList(const Field& field, const ActionScript& script,
                                         int depth, bool allow_empty);

 private:
  Result<std::vector<Step>> ReadBody(const Field& field, const ActionScript& script,
                                     int depth, bool allow_empty);
  Result<Step> ReadStep(const Field& field, const ActionScript& script, int depth);
  Result<Step> ReadActionStep(const Field& field, const ActionScript& script);
  Result<Step> ReadIf(const Field& field, const ActionScript& script, int depth);
  Result<Step> ReadRetry(const Field& field, const ActionScript& script, int depth);
  Result<Step> ReadChoose(const Field& field, const ActionScript& script, int depth);
  Result<Step> ReadRepeat(const Field& field, const ActionScript& script, int depth);

  const FieldReader& reader_;
  std::size_t caller_;                      // index of the script being read
  std::vector<StepReference>* references_;  // not owned
  StepBudget* budget_;                      // not owned
};

Result<std::vector<Step>> StepReader::ReadStepList(const Field& field,
                                                   const ActionScript& script, int depth,
                                                   bool allow_empty) {
  if (!field.node.IsSequence() && !(allow_empty && field.node.IsNull())) {
    return reader_.Fail(field, fmt::format("expected a list of steps, got {}",
                                           reader_.Describe(field.node)));
  }
  auto items = reader_.ReadSequence(field);
  if (!items) return std::unexpected(items.error());
  if (items->empty() && !allow_empty) {
    return reader_.Fail(field, "expected at least one step");
  }
  std::vector<Step> steps;
  for (const Field& item : *items) {
    auto step = ReadStep(item, script, depth);
    if (!step) return std::unexpected(step.error());
    steps.push_back(std::move(*step));
  }
  return steps;
}

// One step (a term or a control mapping) or a list of steps.
Result<std::vector<Step>> StepReader::ReadBody(const Field& field,
                                               const ActionScript& script, int depth,
                                               bool allow_empty) {
  if (field.node.IsSequence() || field.node.IsNull()) {
    return ReadStepList(field, script, depth, allow_empty);
  }
  auto step = ReadStep(field, script, depth);
  if (!step) return std::unexpected(step.error());
  std::vector<Step> steps;
  steps.push_back(std::move(*step));
  return steps;
}

Result<Step> StepReader::ReadStep(const Field& field, const ActionScript& script,
                                  int depth) {
  if (++budget_->read > budget_->max) {
    return reader_.Fail(field, fmt::format("the library has more than {} steps {}",
                                           budget_->max, LimitHint("steps", budget_->max)),
                        ErrorCode::kLimitExceeded);
  }
  if (depth > kMaxStepNesting) {
    return reader_.Fail(field, fmt::format("control steps nested deeper than {} levels",
                                           kMaxStepNesting));
  }
  if (field.node.IsScalar()) return ReadActionStep(field, script);
  if (!field.node.IsMapping()) {
    return reader_.Fail(
        field, fmt::format("expected an action term or a control step (if, retry, "
                           "choose or repeat), got {}",
                           reader_.Describe(field.node)));
  }
  std::vector<std::string> kinds;
  std::vector<std::string> keys;
  for (std::size_t i = 0; i < field.node.size(); ++i) {
    const YamlNode key_node = field.node.key(i);
    std::string key = key_node.IsScalar() ? std::string(key_node.scalar()) : "?";
    keys.push_back(fmt::format("'{}'", key));
    if (key == "if" || key == "retry" || key == "choose" || key == "repeat")
      kinds.push_back(key);
  }
  if (kinds.empty()) {
    return reader_.Fail(
        field, fmt::format("a control step needs one of the keys if, retry, choose, "
                           "repeat; found {}",
                           Join(keys, ", ")));
  }
  if (kinds.size() > 1) {
    return reader_.Fail(
        field, fmt::format("a control step has exactly one of if, retry, choose, "
                           "repeat; found {}",
                           Join(kinds, " and ")));
  }
  if (kinds[0] == "if") return ReadIf(field, script, depth);
  if (kinds[0] == "retry") return ReadRetry(field, script, depth);
  if (kinds[0] == "choose") return ReadChoose(field, script, depth);
  return ReadRepeat(field, script, depth);
}

Result<Step> StepReader::ReadActionStep(const Field& field, const ActionScript& script) {
  auto term = reader_.ReadTerm(field);
  if (!term) return std::unexpected(term.error());
  if (!term->is_atomic_or_compound()) {
    return reader_.Fail(field,
                        fmt::format("expected an action term such as raise(arms), got {}",
                                    term->ToString()));
  }
  std::vector<std::string> used;
  CollectVariables(*term, used);
  if (auto ok = CheckVariables(reader_.LocationOf(field), field.path,
                               fmt::format("step '{}'", term->ToString()), used, script);
      !ok) {
    return std::unexpected(ok.error());
  }
  Step step = Step::Action(*term, reader_.LocationOf(field));
  references_->push_back(StepReference{*term, step.location, field.path, caller_});
  return step;
}

Result<Step> StepReader::ReadIf(const Field& field, const ActionScript& script,
                                int depth) {
  auto mapping = reader_.ReadMapping(field, {"if", "p", "then", "else"});
  if (!mapping) return std::unexpected(mapping.error());
  Step step;
  step.kind = Step::Kind::kIf;
  step.location = reader_.LocationOf(field);

  const Field& conditions = *mapping->Find("if");
  auto terms = reader_.ReadConditions(conditions, /*allow_single=*/true);
  if (!terms) return std::unexpected(terms.error());
  if (terms->empty()) return reader_.Fail(conditions, "expected at least one condition");
  step.conditions = std::move(*terms);

  if (const Field* p = mapping->Find("p")) {
    auto value = reader_.ReadNumber(*p);
    if (!value) return std::unexpected(value.error());
    if (!(*value >= 0.0 && *value <= 1.0)) {
      return reader_.Fail(*p,
                          fmt::format("expected a probability between 0 and 1, got {}",
                                      p->node.scalar()));
    }
    step.p = *value;
  }

  const Field* then_field = mapping->Find("then");
  if (then_field == nullptr) return reader_.Fail(field, "missing required field 'then'");
  auto then_steps = ReadBody(*then_field, script, depth + 1, /*allow_empty=*/false);
  if (!then_steps) return std::unexpected(then_steps.error());
  step.then_steps = std::move(*then_steps);

  if (const Field* else_field = mapping->Find("else")) {
    auto else_steps = ReadBody(*else_field, script, depth + 1, /*allow_empty=*/true);
    if (!else_steps) return std::unexpected(else_steps.error());
    step.else_steps = std::move(*else_steps);
  }
  return step;
}

Result<Step> StepReader::ReadRetry(const Field& field, const ActionScript& script,
                                   int depth) {
  auto mapping = reader_.ReadMapping(field, {"retry", "attempts"});
  if (!mapping) return std::unexpected(mapping.error());
  Step step;
  step.kind = Step::Kind::kRetry;
  step.location = reader_.LocationOf(field);
  auto body = ReadBody(*mapping->Find("retry"), script, depth + 1, /*allow_empty=*/false);
  if (!body) return std::unexpected(body.error());
  step.body = std::move(*body);
  const Field* attempts = mapping->Find("attempts");
  if (attempts == nullptr) {
    return reader_.Fail(field, "missing required field 'attempts'");
  }
  auto value = reader_.ReadInteger(*attempts, 1, kMaxRetryAttempts);
  if (!value) return std::unexpected(value.error());
  step.attempts = *value;
  return step;
}

Result<Step> StepReader::ReadChoose(const Field& field, const ActionScript& script,
                                    int depth) {
  auto mapping = reader_.ReadMapping(field, {"choose", "by"});
  if (!mapping) return std::unexpected(mapping.error());
  Step step;
  step.kind = Step::Kind::kChoose;
  step.location = reader_.LocationOf(field);
  const Field& choose = *mapping->Find("choose");
  if (!choose.node.IsSequence()) {
    return reader_.Fail(choose, fmt::format("expected a list of alternatives, got {}",
                                            reader_.Describe(choose.node)));
  }
  auto alternatives = reader_.ReadSequence(choose);
  if (!alternatives) return std::unexpected(alternatives.error());
  if (alternatives->empty()) {
    return reader_.Fail(choose, "expected at least one alternative");
  }
  for (const Field& alternative : *alternatives) {
    auto steps = ReadBody(alternative, script, depth + 1, /*allow_empty=*/false);
    if (!steps) return std::unexpected(steps.error());
    step.alternatives.push_back(std::move(*steps));
  }
  if (const Field* by = mapping->Find("by")) {
    auto text = reader_.ReadString(*by);
    if (!text) return std::unexpected(text.error());
    auto parsed = ParseChooseBy(*text);
    if (!parsed) return reader_.Fail(*by, parsed.error().message);
    step.by = *parsed;
  }
  return step;
}

Result<Step> StepReader::ReadRepeat(const Field& field, const ActionScript& script,
                                    int depth) {
  auto mapping = reader_.ReadMapping(field, {"repeat", "times"});
  if (!mapping) return std::unexpected(mapping.error());
  Step step;
  step.kind = Step::Kind::kRepeat;
  step.location = reader_.LocationOf(field);
  auto body =
      ReadBody(*mapping->Find("repeat"), script, depth + 1, /*allow_empty=*/false);
  if (!body) return std::unexpected(body.error());
  step.body = std::move(*body);
  const Field* times = mapping->Find("times");
  if (times == nullptr) return reader_.Fail(field, "missing required field 'times'");
  auto value = reader_.ReadInteger(*times, 0, kMaxRepeatTimes);
  if (!value) return std::unexpected(value.error());
  step.times = *value;
  return step;
}

}  // namespace

Result<std::vector<Step>> ReadSteps(const FieldReader& reader, const Field& field,
                                    const ActionScript& script, std::size_t caller,
                                    std::vector<StepReference>* references,
                                    StepBudget* budget) {
  return StepReader(reader, caller, references, budget)
      .ReadStepList(field, script, 0, /*allow_empty=*/true);
}

}  // namespace selfassess::internal
