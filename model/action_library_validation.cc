#include "model/action_library_validation.h"

#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <optional>
#include <utility>

#include "model/action_library_syntax.h"

namespace selfassess::internal {
namespace {

// At most this many actions are listed in a "names no action" error.
constexpr std::size_t kMaxKnownListed = 20;

std::string KnownActions(const std::vector<ActionScript>& scripts) {
  std::vector<std::string> known;
  for (const ActionScript& script : scripts) {
    if (known.size() == kMaxKnownListed) {
      known.push_back("...");
      break;
    }
    known.push_back(ActionSignature(script.name, script.arity()));
  }
  return known.empty() ? std::string("none") : Join(known, ", ");
}

std::string MembersOf(const std::vector<Term>& members) {
  return JoinTerms(members, ", ");
}

}  // namespace

const ActionScript* FindScript(const std::vector<ActionScript>& scripts,
                               std::string_view name, std::size_t arity) {
  for (const ActionScript& script : scripts) {
    if (script.name == name && script.arity() == arity) return &script;
  }
  return nullptr;
}

Result<void> CheckVariables(const SourceLocation& location, const std::string& path,
                            std::string_view what, const std::vector<std::string>& used,
                            const ActionScript& script) {
  for (const std::string& variable : used) {
    if (variable == kActorVariable) continue;
    bool declared =
        std::any_of(script.args.begin(), script.args.end(),
                    [&](const ArgumentSpec& arg) { return arg.variable == variable; });
    if (declared) continue;
    std::vector<std::string> names;
    for (const ArgumentSpec& arg : script.args) names.push_back("?" + arg.variable);
    names.push_back("?actor");
    return FailAt(
        location, path,
        fmt::format("{} uses ?{}, which is not an argument of '{}' (its variables: {})",
                    what, variable, script.name, Join(names, ", ")),
        ErrorCode::kInvalidArgument);
  }
  return Ok();
}

Result<void> CheckDuplicates(const std::vector<ActionScript>& scripts) {
  for (std::size_t i = 0; i < scripts.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (scripts[j].name != scripts[i].name ||
          scripts[j].arity() != scripts[i].arity()) {
        continue;
      }
      return FailAt(
          scripts[i].location, fmt::format("actions[{}]", i),
          fmt::format("duplicate action '{}': already defined at {} (actions[{}])",
                      ActionSignature(scripts[i].name, scripts[i].arity()),
                      scripts[j].location.ToString(), j),
          ErrorCode::kInvalidArgument);
    }
  }
  return Ok();
}

Result<void> CheckReferences(const std::vector<ActionScript>& scripts,
                             const std::vector<StepReference>& references,
                             const std::map<std::string, std::vector<Term>>& types) {
  for (const StepReference& reference : references) {
    const Term& action = reference.action;
    const ActionScript* target = FindScript(scripts, action.name(), action.arity());
    if (target == nullptr) {
      return FailAt(reference.location, reference.path,
                    fmt::format("step '{}' names no action of the library (known: {})",
                                action.ToString(), KnownActions(scripts)),
                    ErrorCode::kInvalidArgument);
    }
    for (std::size_t i = 0; i < action.arity(); ++i) {
      const Term& value = action.args()[i];
      auto type = types.find(target->args[i].type);
      if (!value.IsGround() || type == types.end()) continue;
      const std::vector<Term>& members = type->second;
      if (std::find(members.begin(), members.end(), value) != members.end()) continue;
      return FailAt(reference.location, reference.path,
                    fmt::format("step '{}': argument {} ({}) is not a {} (members: {})",
                                action.ToString(), i + 1, value.ToString(), type->first,
                                MembersOf(members)),
                    ErrorCode::kInvalidArgument);
    }
  }
  return Ok();
}

Result<void> CheckRecursion(const std::vector<ActionScript>& scripts,
                            const std::vector<StepReference>& references) {
  // callees[i]: (index of the called script, index of the reference) for script i.
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> callees(scripts.size());
  for (std::size_t r = 0; r < references.size(); ++r) {
    const Term& action = references[r].action;
    const ActionScript* target = FindScript(scripts, action.name(), action.arity());
    callees[references[r].caller].emplace_back(
        static_cast<std::size_t>(target - scripts.data()), r);
  }
  enum class Visit { kUnvisited, kOnPath, kDone };
  std::vector<Visit> marks(scripts.size(), Visit::kUnvisited);
  std::vector<std::size_t> path;
  std::optional<std::size_t> cycle_reference;
  std::function<bool(std::size_t)> visit = [&](std::size_t index) {
    marks[index] = Visit::kOnPath;
    path.push_back(index);
    for (auto [callee, reference] : callees[index]) {
      if (marks[callee] == Visit::kOnPath) {
        path.push_back(callee);
        cycle_reference = reference;
        return false;
      }
      if (marks[callee] == Visit::kUnvisited && !visit(callee)) return false;
    }
    path.pop_back();
    marks[index] = Visit::kDone;
    return true;
  };
  for (std::size_t i = 0; i < scripts.size(); ++i) {
    if (marks[i] != Visit::kUnvisited || visit(i)) continue;
    std::size_t start = static_cast<std::size_t>(
        std::find(path.begin(), path.end(), path.back()) - path.begin());
    std::vector<std::string> chain;
    for (std::size_t k = start; k < path.size(); ++k) {
      chain.push_back(ActionSignature(scripts[path[k]].name, scripts[path[k]].arity()));
    }
    const StepReference& reference = references[*cycle_reference];
    return FailAt(reference.location, reference.path,
                  fmt::format("step '{}' makes an action run itself ({})",
                              reference.action.ToString(), Join(chain, " -> ")),
                  ErrorCode::kInvalidArgument);
  }
  return Ok();
}

}  // namespace selfassess::internal
