#include "model/action_library_validation.h"

#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <optional>
#include <utility>

#include "model/action_library_syntax.h"
#include "model/script_index.h"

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

Result<void> CheckDuplicates(const std::vector<ActionScript>& scripts,
                             const ScriptIndex& index) {
  if (!index.first_duplicate()) return Ok();
  const auto [i, j] = *index.first_duplicate();
  return FailAt(scripts[i].location, fmt::format("actions[{}]", i),
                fmt::format("duplicate action '{}': already defined at {} (actions[{}])",
                            ActionSignature(scripts[i].name, scripts[i].arity()),
                            scripts[j].location.ToString(), j),
                ErrorCode::kInvalidArgument);
}

Result<void> CheckReferences(const std::vector<ActionScript>& scripts,
                             const ScriptIndex& index,
                             const std::vector<StepReference>& references,
                             const std::map<std::string, std::vector<Term>>& types) {
  for (const StepReference& reference : references) {
    const Term& action = reference.action;
    const auto position = index.Find(action.name(), action.arity());
    const ActionScript* target = position ? &scripts[*position] : nullptr;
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
                            const ScriptIndex& index,
                            const std::vector<StepReference>& references, int max_depth) {
  // callees[i]: (position of the called script, index of the reference) for script i.
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> callees(scripts.size());
  for (std::size_t r = 0; r < references.size(); ++r) {
    const Term& action = references[r].action;
    callees[references[r].caller].emplace_back(*index.Find(action.name(), action.arity()), r);
  }
  const auto signature = [&](std::size_t i) {
    return ActionSignature(scripts[i].name, scripts[i].arity());
  };
  // Depth-first, without recursion (a chain of 20000 scripts would overflow the stack):
  // `path` holds the scripts being visited with the next callee to look at. height[i]
  // is the longest chain of calls below script i; deepest[i] the callee on it.
  enum class Visit { kUnvisited, kOnPath, kDone };
  std::vector<Visit> marks(scripts.size(), Visit::kUnvisited);
  std::vector<int> height(scripts.size(), 0);
  std::vector<std::size_t> deepest(scripts.size(), scripts.size());
  struct Frame {
    std::size_t script;
    std::size_t next = 0;
  };
  std::vector<Frame> path;
  for (std::size_t root = 0; root < scripts.size(); ++root) {
    if (marks[root] != Visit::kUnvisited) continue;
    path.push_back({root});
    marks[root] = Visit::kOnPath;
    while (!path.empty()) {
      Frame& frame = path.back();
      if (frame.next == callees[frame.script].size()) {
        marks[frame.script] = Visit::kDone;
        const std::size_t done = frame.script;
        path.pop_back();
        if (!path.empty() && height[done] + 1 > height[path.back().script]) {
          height[path.back().script] = height[done] + 1;
          deepest[path.back().script] = done;
        }
        continue;
      }
      const auto [callee, reference] = callees[frame.script][frame.next++];
      if (marks[callee] == Visit::kOnPath) {
        std::vector<std::string> chain;
        auto start = std::find_if(path.begin(), path.end(),
                                  [&](const Frame& f) { return f.script == callee; });
        for (auto it = start; it != path.end(); ++it) chain.push_back(signature(it->script));
        chain.push_back(signature(callee));
        const StepReference& closing = references[reference];
        return FailAt(closing.location, closing.path,
                      fmt::format("step '{}' makes an action run itself ({})",
                                  closing.action.ToString(), Join(chain, " -> ")),
                      ErrorCode::kInvalidArgument);
      }
      if (marks[callee] == Visit::kDone) {
        if (height[callee] + 1 > height[frame.script]) {
          height[frame.script] = height[callee] + 1;
          deepest[frame.script] = callee;
        }
        continue;
      }
      marks[callee] = Visit::kOnPath;
      path.push_back({callee});
    }
  }
  for (std::size_t i = 0; i < scripts.size(); ++i) {
    if (height[i] <= max_depth) continue;
    // Spell the chain: its first scripts, then its last one.
    std::vector<std::string> chain;
    std::size_t at = i;
    std::size_t last = i;
    for (; at < scripts.size(); at = deepest[at]) {
      last = at;
      if (chain.size() < 5) chain.push_back(signature(at));
    }
    if (static_cast<std::size_t>(height[i]) + 1 > chain.size()) {
      chain.push_back("...");
      chain.push_back(signature(last));
    }
    return FailAt(scripts[i].location, fmt::format("actions[{}]", i),
                  fmt::format("'{}' runs scripts {} deep ({}), deeper than {} {}",
                              signature(i), height[i], Join(chain, " -> "), max_depth,
                              "(limit script_depth; the plan builder expands no deeper)"),
                  ErrorCode::kLimitExceeded);
  }
  return Ok();
}

}  // namespace selfassess::internal
