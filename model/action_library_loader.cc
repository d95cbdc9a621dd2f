#include "model/action_library_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstddef>
#include <exception>
#include <functional>
#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "model/action_library_syntax.h"
#include "model/action_library_validation.h"
#include "model/action_step_reader.h"
#include "model/belief_store.h"
#include "model/library_limits.h"
#include "model/script_index.h"
#include "model/text.h"
#include "model/value_ranges.h"
#include "model/yaml_document.h"
#include "model/yaml_field_reader.h"
#include "model/yaml_flow_escape.h"

namespace selfassess::internal {
namespace {

// Line and column (1-based, in bytes) of byte `offset` of `text`.
SourceLocation LocationOfOffset(const std::string& file, std::string_view text,
                                std::size_t offset) {
  SourceLocation location{file, 1, 1};
  const std::string_view before = text.substr(0, offset);
  const std::size_t line_start = before.rfind('\n');
  location.line = 1 + static_cast<int>(std::count(before.begin(), before.end(), '\n'));
  location.column =
      static_cast<int>(offset - (line_start == std::string_view::npos ? 0 : line_start + 1)) + 1;
  return location;
}

// Reads one library document into ActionLibrary::Parts, validating as it goes. The
// first error found is returned; nothing is kept from a failed load.
class Loader {
 public:
  Loader(std::string file, const LibraryLimits& limits)
      : reader_(std::move(file), limits), limits_(limits) {
    step_budget_.max = limits.max_steps;
  }

  Result<ActionLibrary::Parts> Load(YamlNode root);

 private:
  // ---- sections
  Result<std::string> ReadRobot(const Field& field) const;
  Result<void> ReadTypes(const Field& field);
  Result<std::vector<Term>> ReadBeliefs(const Field& field) const;
  Result<std::vector<Rule>> ReadRules(const Field& field) const;
  Result<std::vector<ActionScript>> ReadActions(const Field& field);
  Result<void> CheckWorld(const std::vector<Term>& facts, const std::vector<Rule>& rules,
                          const Field& beliefs, const Field& rules_field) const;

  // ---- one action
  Result<ActionScript> ReadAction(const Field& field);
  Result<std::vector<ArgumentSpec>> ReadArgs(const Field& field) const;
  Result<ArgumentSpec> ReadArg(const Field& field) const;
  Result<std::string> ReadSay(const Field& field, const ActionScript& script) const;
  Result<SuccessPrior> ReadPrior(const Field& field) const;
  Result<DurationPrior> ReadDurationPrior(const Field& field) const;

  FieldReader reader_;
  LibraryLimits limits_;
  StepBudget step_budget_;
  bool types_present_ = false;
  std::set<std::string, std::less<>> declared_types_;  // closed and open ones
  std::map<std::string, std::vector<Term>> types_;     // closed types only
  std::size_t current_script_ = 0;
  std::vector<StepReference> references_;
};

// ---- sections

Result<ActionLibrary::Parts> Loader::Load(YamlNode root) {
  Field top = MakeField(root, YamlMark(), "");
  if (!root.IsMapping()) {
    return reader_.Fail(
        top, fmt::format("expected a mapping with 'robot' and 'actions', got {}",
                         reader_.Describe(root)));
  }
  auto mapping =
      reader_.ReadMapping(top, {"robot", "types", "beliefs", "rules", "actions"});
  if (!mapping) return std::unexpected(mapping.error());
  for (std::string_view required : {"robot", "actions"}) {
    if (mapping->Find(required) == nullptr) {
      return reader_.Fail(top, fmt::format("missing required field '{}'", required));
    }
  }

  ActionLibrary::Parts parts;
  auto robot = ReadRobot(*mapping->Find("robot"));
  if (!robot) return std::unexpected(robot.error());
  parts.robot_name = std::move(*robot);

  if (const Field* types = mapping->Find("types")) {
    if (auto ok = ReadTypes(*types); !ok) return std::unexpected(ok.error());
  }
  Field no_beliefs = MakeField(YamlNode(), top.mark, "beliefs");
  Field no_rules = MakeField(YamlNode(), top.mark, "rules");
  const Field* beliefs = mapping->Find("beliefs");
  const Field* rules = mapping->Find("rules");
  if (beliefs == nullptr) beliefs = &no_beliefs;
  if (rules == nullptr) rules = &no_rules;
  auto facts = ReadBeliefs(*beliefs);
  if (!facts) return std::unexpected(facts.error());
  auto rule_list = ReadRules(*rules);
  if (!rule_list) return std::unexpected(rule_list.error());
  if (auto ok = CheckWorld(*facts, *rule_list, *beliefs, *rules); !ok) {
    return std::unexpected(ok.error());
  }

  auto scripts = ReadActions(*mapping->Find("actions"));
  if (!scripts) return std::unexpected(scripts.error());
  ScriptIndex index(*scripts);
  if (auto ok = CheckDuplicates(*scripts, index); !ok) return std::unexpected(ok.error());
  if (auto ok = CheckReferences(*scripts, index, references_, types_); !ok) {
    return std::unexpected(ok.error());
  }
  if (auto ok = CheckRecursion(*scripts, index, references_, limits_.max_script_depth); !ok) {
    return std::unexpected(ok.error());
  }

  parts.scripts = std::move(*scripts);
  parts.index = std::move(index);  // by position: still right for the moved scripts
  parts.types = types_;
  parts.initial_facts = std::move(*facts);
  parts.initial_rules = std::move(*rule_list);
  return parts;
}

Result<std::string> Loader::ReadRobot(const Field& field) const {
  auto mapping = reader_.ReadMapping(field, {"name"});
  if (!mapping) return std::unexpected(mapping.error());
  const Field* name = mapping->Find("name");
  if (name == nullptr) return reader_.Fail(field, "missing required field 'name'");
  auto text = reader_.ReadString(*name);
  if (!text) return text;
  if (text->empty()) return reader_.Fail(*name, "expected a non-empty robot name");
  if (text->size() > limits_.max_name_bytes) {
    return reader_.Fail(*name,
                        fmt::format("a robot name of {} bytes is longer than {} bytes {}",
                                    text->size(), limits_.max_name_bytes,
                                    LimitHint("name_bytes", limits_.max_name_bytes)),
                        ErrorCode::kLimitExceeded);
  }
  return text;
}

// types: {bodypart: [arms, head], object: []}. A type with members is closed; one given
// with no members (object: [] or object:) is declared open: anything is an object.
Result<void> Loader::ReadTypes(const Field& field) {
  types_present_ = true;
  if (field.node.IsNull()) return Ok();
  if (!field.node.IsMapping()) {
    return reader_.Fail(field,
                        fmt::format("expected a mapping from type to members, got {}",
                                    reader_.Describe(field.node)));
  }
  for (std::size_t i = 0; i < field.node.size(); ++i) {
    Field key = MakeField(field.node.key(i), field.mark, field.path);
    auto name = reader_.ReadName(key);
    if (!name) return std::unexpected(name.error());
    if (declared_types_.contains(*name)) {
      return reader_.Fail(key, fmt::format("type '{}' declared twice", *name));
    }
    Field value = MakeField(field.node.value(i), key.mark, Member(field.path, *name));
    auto items = reader_.ReadSequence(value);
    if (!items) return std::unexpected(items.error());
    std::vector<Term> members;
    for (const Field& item : *items) {
      auto member = reader_.ReadTerm(item);
      if (!member) return std::unexpected(member.error());
      if (!member->IsGround()) {
        return reader_.Fail(item,
                            fmt::format("expected a ground member (no variables), got {}",
                                        member->ToString()));
      }
      if (std::find(members.begin(), members.end(), *member) == members.end()) {
        members.push_back(std::move(*member));
      }
    }
    declared_types_.insert(*name);
    if (!members.empty()) types_.emplace(*name, std::move(members));
  }
  return Ok();
}

Result<std::vector<Term>> Loader::ReadBeliefs(const Field& field) const {
  auto items = reader_.ReadSequence(field);
  if (!items) return std::unexpected(items.error());
  std::vector<Term> facts;
  for (const Field& item : *items) {
    auto fact = reader_.ReadTerm(item);
    if (!fact) return std::unexpected(fact.error());
    if (!fact->is_atomic_or_compound() || !fact->IsGround() || fact->name() == "not") {
      return reader_.Fail(
          item, fmt::format("expected a ground fact (a constant or compound without "
                            "variables, not a not(...)), got {}",
                            fact->ToString()));
    }
    facts.push_back(std::move(*fact));
  }
  return facts;
}

Result<std::vector<Rule>> Loader::ReadRules(const Field& field) const {
  auto items = reader_.ReadSequence(field);
  if (!items) return std::unexpected(items.error());
  std::vector<Rule> rules;
  for (const Field& item : *items) {
    auto text = reader_.ReadString(item);
    if (!text) return std::unexpected(text.error());
    auto rule = Rule::Parse(*text);
    if (!rule) return reader_.Fail(item, rule.error().message);
    rules.push_back(std::move(*rule));
  }
  return rules;
}

// Builds a trial belief store so that MakeInitialBeliefs() cannot fail later on what the
// file says (a rule head that is not(...), a number as a fact, ...).
Result<void> Loader::CheckWorld(const std::vector<Term>& facts,
                                const std::vector<Rule>& rules, const Field& beliefs,
                                const Field& rules_field) const {
  BeliefStore store;
  for (std::size_t i = 0; i < facts.size(); ++i) {
    if (auto ok = store.Assert(facts[i]); !ok) {
      Field item = MakeField(beliefs.node.item(i), beliefs.mark, Index(beliefs.path, i));
      return reader_.Fail(item, ok.error().message);
    }
  }
  for (std::size_t i = 0; i < rules.size(); ++i) {
    if (auto ok = store.AddRule(rules[i]); !ok) {
      Field item =
          MakeField(rules_field.node.item(i), rules_field.mark, Index(rules_field.path, i));
      return reader_.Fail(item, ok.error().message);
    }
  }
  return Ok();
}

Result<std::vector<ActionScript>> Loader::ReadActions(const Field& field) {
  if (!field.node.IsSequence()) {
    return reader_.Fail(field, fmt::format("expected a list of actions, got {}",
                                           reader_.Describe(field.node)));
  }
  auto items = reader_.ReadSequence(field);
  if (!items) return std::unexpected(items.error());
  std::vector<ActionScript> scripts;
  // An ActionScript is large: growing the vector would move each one again and again.
  scripts.reserve(items->size());
  for (std::size_t i = 0; i < items->size(); ++i) {
    current_script_ = i;
    auto script = ReadAction((*items)[i]);
    if (!script) return std::unexpected(script.error());
    scripts.push_back(std::move(*script));
  }
  return scripts;
}

// ---- one action

Result<ActionScript> Loader::ReadAction(const Field& field) {
  auto mapping = reader_.ReadMapping(
      field, {"name", "args", "pre", "operating", "steps", "post", "fail_post",
              "primitive", "prior", "duration_prior", "say"});
  if (!mapping) return std::unexpected(mapping.error());
  ActionScript script;
  script.location = reader_.LocationOf(field);

  const Field* name = mapping->Find("name");
  if (name == nullptr) return reader_.Fail(field, "missing required field 'name'");
  auto name_text = reader_.ReadName(*name);
  if (!name_text) return std::unexpected(name_text.error());
  script.name = std::move(*name_text);

  if (const Field* args = mapping->Find("args")) {
    auto specs = ReadArgs(*args);
    if (!specs) return std::unexpected(specs.error());
    script.args = std::move(*specs);
  }

  struct ConditionList {
    std::string_view key;
    std::vector<Term>* target;
  };
  for (ConditionList list :
       {ConditionList{"pre", &script.pre}, ConditionList{"operating", &script.operating},
        ConditionList{"post", &script.post},
        ConditionList{"fail_post", &script.fail_post}}) {
    if (const Field* terms_field = mapping->Find(list.key)) {
      auto terms = reader_.ReadConditions(*terms_field, /*allow_single=*/true);
      if (!terms) return std::unexpected(terms.error());
      *list.target = std::move(*terms);
    }
  }

  if (const Field* primitive = mapping->Find("primitive")) {
    auto value = reader_.ReadBool(*primitive);
    if (!value) return std::unexpected(value.error());
    script.primitive = *value;
  }
  const Field* steps = mapping->Find("steps");
  if (steps != nullptr) {
    auto list =
        ReadSteps(reader_, *steps, script, current_script_, &references_, &step_budget_);
    if (!list) return std::unexpected(list.error());
    script.steps = std::move(*list);
  }
  if (script.primitive && !script.steps.empty()) {
    return reader_.Fail(
        *steps, "a primitive action has no steps (remove steps: or primitive: true)");
  }
  if (!script.primitive && script.steps.empty()) {
    return reader_.Fail(
        steps != nullptr ? *steps : field,
        "a non-primitive action needs at least one step (or primitive: true)");
  }

  script.say = script.name;
  if (const Field* say = mapping->Find("say")) {
    auto text = ReadSay(*say, script);
    if (!text) return std::unexpected(text.error());
    script.say = std::move(*text);
  }

  if (const Field* prior = mapping->Find("prior")) {
    auto value = ReadPrior(*prior);
    if (!value) return std::unexpected(value.error());
    script.prior = *value;
  }
  if (const Field* duration_prior = mapping->Find("duration_prior")) {
    auto value = ReadDurationPrior(*duration_prior);
    if (!value) return std::unexpected(value.error());
    script.duration_prior = *value;
  }
  return script;
}

// A say template, "raise my ?part": its variables must be arguments or ?actor.
Result<std::string> Loader::ReadSay(const Field& field,
                                    const ActionScript& script) const {
  auto text = reader_.ReadString(field);
  if (!text) return text;
  if (text->empty()) return reader_.Fail(field, "expected a non-empty say template");
  std::vector<std::string> used;
  for (std::size_t i = 0; i + 1 < text->size(); ++i) {
    if ((*text)[i] != '?' || !IsNameStart((*text)[i + 1])) continue;
    std::size_t end = i + 1;
    while (end < text->size() && IsNameChar((*text)[end])) ++end;
    used.push_back(text->substr(i + 1, end - i - 1));
  }
  if (auto ok = CheckVariables(reader_.LocationOf(field), field.path,
                               fmt::format("say '{}'", *text), used, script);
      !ok) {
    return std::unexpected(ok.error());
  }
  return text;
}

Result<std::vector<ArgumentSpec>> Loader::ReadArgs(const Field& field) const {
  auto items = reader_.ReadSequence(field);
  if (!items) return std::unexpected(items.error());
  std::vector<ArgumentSpec> specs;
  for (const Field& item : *items) {
    auto spec = ReadArg(item);
    if (!spec) return std::unexpected(spec.error());
    for (const ArgumentSpec& earlier : specs) {
      if (earlier.variable == spec->variable) {
        return reader_.Fail(item,
                            fmt::format("argument ?{} given twice", spec->variable));
      }
    }
    specs.push_back(std::move(*spec));
  }
  return specs;
}

// "?part" or "?part:bodypart".
Result<ArgumentSpec> Loader::ReadArg(const Field& field) const {
  constexpr std::string_view kExpected = "expected ?variable or ?variable:type";
  if (field.node.IsMapping()) {
    return reader_.Fail(
        field, fmt::format("{} (write no space after ':'), got a mapping", kExpected));
  }
  auto text = reader_.ReadString(field);
  if (!text) return std::unexpected(text.error());
  std::string_view rest = *text;
  if (rest.empty() || rest.front() != '?') {
    return reader_.Fail(field, fmt::format("{}, got '{}'", kExpected, *text));
  }
  rest.remove_prefix(1);
  ArgumentSpec spec;
  std::size_t colon = rest.find(':');
  spec.variable = std::string(rest.substr(0, colon));
  if (colon != std::string_view::npos) spec.type = std::string(rest.substr(colon + 1));
  if (!IsName(spec.variable) || (colon != std::string_view::npos && !IsName(spec.type))) {
    return reader_.Fail(field, fmt::format("{}, got '{}'", kExpected, *text));
  }
  if (spec.variable == kActorVariable) {
    return reader_.Fail(field,
                        "?actor is implicit in every action and cannot be declared",
                        ErrorCode::kInvalidArgument);
  }
  if (types_present_ && !spec.type.empty() && !declared_types_.contains(spec.type)) {
    std::vector<std::string> declared(declared_types_.begin(), declared_types_.end());
    return reader_.Fail(
        field,
        fmt::format("type '{}' is not declared in types: (declared: {})", spec.type,
                    declared.empty() ? std::string("none") : Join(declared, ", ")),
        ErrorCode::kInvalidArgument);
  }
  return spec;
}

Result<SuccessPrior> Loader::ReadPrior(const Field& field) const {
  auto mapping = reader_.ReadMapping(field, {"mean", "strength"});
  if (!mapping) return std::unexpected(mapping.error());
  SuccessPrior prior;
  const Field* mean = mapping->Find("mean");
  const Field* strength = mapping->Find("strength");
  if (mean == nullptr) return reader_.Fail(field, "missing required field 'mean'");
  if (strength == nullptr) {
    return reader_.Fail(field, "missing required field 'strength'");
  }
  auto mean_value = reader_.ReadNumber(*mean);
  if (!mean_value) return std::unexpected(mean_value.error());
  if (!kPriorMeanRange.Contains(*mean_value)) {
    return reader_.Fail(*mean, fmt::format("expected a number {}, got {}",
                                           kPriorMeanRange.Describe(),
                                           mean->node.scalar()));
  }
  auto strength_value = reader_.ReadNumber(*strength);
  if (!strength_value) return std::unexpected(strength_value.error());
  if (!kPriorStrengthRange.Contains(*strength_value)) {
    return reader_.Fail(*strength, fmt::format("expected a number {}, got {}",
                                               kPriorStrengthRange.Describe(),
                                               strength->node.scalar()));
  }
  prior.mean = *mean_value;
  prior.strength = *strength_value;
  return prior;
}

Result<DurationPrior> Loader::ReadDurationPrior(const Field& field) const {
  auto mapping = reader_.ReadMapping(field, {"median_s", "spread"});
  if (!mapping) return std::unexpected(mapping.error());
  DurationPrior prior;
  struct Part {
    std::string_view key;
    double* target;
    const ValueRange* range;
  };
  for (Part part : {Part{"median_s", &prior.median_s, &kDurationMedianRange},
                    Part{"spread", &prior.spread, &kDurationSpreadRange}}) {
    const Field* value_field = mapping->Find(part.key);
    if (value_field == nullptr) {
      return reader_.Fail(field, fmt::format("missing required field '{}'", part.key));
    }
    auto value = reader_.ReadNumber(*value_field);
    if (!value) return std::unexpected(value.error());
    if (!part.range->Contains(*value)) {
      return reader_.Fail(*value_field,
                          fmt::format("expected a number {}, got {}", part.range->Describe(),
                                      value_field->node.scalar()));
    }
    *part.target = *value;
  }
  return prior;
}

}  // namespace

Result<ActionLibrary::Parts> LoadLibraryParts(std::string_view yaml,
                                              std::string_view source_name,
                                              const LibraryLimits& limits) {
  std::string file(source_name);
  if (auto ok = limits.Validate(); !ok) return std::unexpected(ok.error());
  if (yaml.size() > limits.max_file_bytes) {
    return MakeError(ErrorCode::kLimitExceeded,
                     fmt::format("{}: the library has {} bytes, more than {} {}", file,
                                 yaml.size(), limits.max_file_bytes,
                                 LimitHint("file_bytes", limits.max_file_bytes)));
  }
  if (auto bad = FindInvalidUtf8OrNul(yaml)) {
    const SourceLocation location = LocationOfOffset(file, yaml, *bad);
    return MakeError(ErrorCode::kParse,
                     fmt::format("{}: {} (a library is UTF-8 text)", location.ToString(),
                                 yaml[*bad] == '\0' ? std::string("a NUL byte")
                                                    : fmt::format("byte \\x{:02x} is not UTF-8",
                                                                  static_cast<unsigned char>(yaml[*bad]))));
  }
  // Only allocation failures throw here (libyaml and our own code return errors).
  try {
    const FlowEscapes escapes(yaml);
    auto document = YamlDocument::Parse(escapes.Hide(yaml), file);
    if (!document) return std::unexpected(document.error());
    escapes.Restore(document->mutable_scalar_bytes());
    Loader loader(file, limits);
    return loader.Load(document->root());
  } catch (const std::exception& error) {
    return MakeError(
        ErrorCode::kInternal,
        fmt::format("{}: cannot load the action library: {}", file, error.what()));
  } catch (...) {
    return MakeError(
        ErrorCode::kInternal,
        fmt::format("{}: cannot load the action library: unknown error", file));
  }
}

}  // namespace selfassess::internal
