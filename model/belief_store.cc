#include "model/belief_store.h"

#include <algorithm>
#include <functional>
#include <utility>

#include <fmt/format.h>

namespace selfassess {
namespace {

constexpr std::string_view kNot = "not";

bool IsNegation(const Term& term) { return term.name() == kNot && term.arity() == 1; }

// Splits `text` at top-level occurrences of `separator` (outside parentheses and quoted
// strings). Returns the pieces with their 0-based offsets.
std::vector<std::pair<std::string_view, std::size_t>> SplitTopLevel(std::string_view text,
                                                                     std::string_view separator) {
  std::vector<std::pair<std::string_view, std::size_t>> pieces;
  int depth = 0;
  bool in_string = false;
  std::size_t start = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '(') ++depth;
    else if (c == ')') --depth;
    else if (depth == 0 && text.substr(i, separator.size()) == separator) {
      pieces.emplace_back(text.substr(start, i - start), start);
      i += separator.size() - 1;
      start = i + 1;
    }
  }
  pieces.emplace_back(text.substr(start), start);
  return pieces;
}

// A goal of the resolution, with the rule-nesting depth it was introduced at.
struct Goal {
  Term term;
  int depth;
};

// SLD resolution with negation by failure over one store. Solutions are reported to a
// callback that returns false to stop the search.
class Solver {
 public:
  using Callback = std::function<bool(const Bindings&)>;

  explicit Solver(const BeliefStore& store) : store_(store) {}

  // Returns true when the search ran to the end or was stopped by the callback.
  Result<bool> Solve(std::vector<Goal> goals, const Bindings& bindings,
                     const Callback& on_solution) {
    if (goals.empty()) return on_solution(bindings);
    Goal goal = std::move(goals.front());
    goals.erase(goals.begin());
    if (goal.depth > store_.options().max_depth) {
      return MakeError(ErrorCode::kLimitExceeded,
                       fmt::format("proving '{}' needs more than {} nested rule applications "
                                   "(a rule that never terminates?)",
                                   Substitute(goal.term, bindings).ToString(),
                                   store_.options().max_depth));
    }
    const Term term = Substitute(goal.term, bindings);
    if (IsNegation(term)) {
      bool provable = false;
      auto searched = Solve({Goal{term.args()[0], goal.depth + 1}}, bindings,
                            [&](const Bindings&) {
                              provable = true;
                              return false;
                            });
      if (!searched) return searched;
      if (provable) return true;  // this branch fails; keep searching elsewhere
      return Solve(std::move(goals), bindings, on_solution);
    }
    for (const Term& fact : store_.facts()) {
      Bindings extended = bindings;
      if (!Unify(term, fact, extended)) continue;
      auto result = Solve(goals, extended, on_solution);
      if (!result || !*result) return result;
    }
    for (const Rule& rule : store_.rules()) {
      std::string suffix = fmt::format("#{}", ++rename_counter_);
      Term head = RenameVariables(rule.head, suffix);
      Bindings extended = bindings;
      if (!Unify(term, head, extended)) continue;
      std::vector<Goal> expanded;
      expanded.reserve(rule.body.size() + goals.size());
      for (const Term& body_term : rule.body) {
        expanded.push_back(Goal{RenameVariables(body_term, suffix), goal.depth + 1});
      }
      expanded.insert(expanded.end(), goals.begin(), goals.end());
      auto result = Solve(std::move(expanded), extended, on_solution);
      if (!result || !*result) return result;
    }
    return true;
  }

 private:
  const BeliefStore& store_;
  long rename_counter_ = 0;
};

Result<void> CheckStorable(const Term& term, std::string_view what) {
  if (!term.is_atomic_or_compound()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("{} '{}' must be a name or name(args)", what, term.ToString()));
  }
  if (IsNegation(term)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("{} '{}' cannot be a negation", what, term.ToString()));
  }
  return Ok();
}

}  // namespace

Result<Rule> Rule::Parse(std::string_view text) {
  auto sides = SplitTopLevel(text, ":-");
  if (sides.size() > 2) {
    return MakeError(ErrorCode::kParse,
                     fmt::format("rule '{}': more than one ':-'", text));
  }
  auto head = Term::Parse(sides[0].first);
  if (!head) return std::unexpected(head.error().WithContext(fmt::format("rule '{}' head", text)));
  Rule rule{std::move(*head), {}};
  if (sides.size() == 2) {
    auto items = SplitTopLevel(sides[1].first, ",");
    for (std::size_t i = 0; i < items.size(); ++i) {
      auto body = Term::Parse(items[i].first);
      if (!body) {
        return std::unexpected(body.error().WithContext(
            fmt::format("rule '{}' body item {} (at column {})", text, i + 1,
                        sides[1].second + items[i].second + 1)));
      }
      rule.body.push_back(std::move(*body));
    }
  }
  return rule;
}

std::string Rule::ToString() const {
  if (body.empty()) return head.ToString();
  return head.ToString() + " :- " + JoinTerms(body);
}

Result<void> BeliefStore::Options::Validate() const {
  if (max_depth < 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("BeliefStore max_depth {} must be at least 1", max_depth));
  }
  if (max_solutions < 1) {
    return MakeError(ErrorCode::kInvalidArgument, "BeliefStore max_solutions must be at least 1");
  }
  return Ok();
}

Result<void> BeliefStore::Assert(const Term& fact) {
  if (auto ok = CheckStorable(fact, "fact"); !ok) return ok;
  if (!fact.IsGround()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("fact '{}' has unbound variables", fact.ToString()));
  }
  if (std::find(facts_.begin(), facts_.end(), fact) == facts_.end()) facts_.push_back(fact);
  return Ok();
}

Result<void> BeliefStore::AddRule(Rule rule) {
  if (auto ok = CheckStorable(rule.head, "rule head"); !ok) return ok;
  rules_.push_back(std::move(rule));
  return Ok();
}

std::size_t BeliefStore::Retract(const Term& pattern) {
  std::size_t before = facts_.size();
  std::erase_if(facts_, [&](const Term& fact) {
    Bindings bindings;
    return Unify(pattern, fact, bindings);
  });
  return before - facts_.size();
}

Result<void> BeliefStore::CheckEffects(const std::vector<Term>& effects,
                                       const Bindings& bindings) const {
  for (const Term& effect : effects) {
    if (IsNegation(effect)) continue;
    Term fact = Substitute(effect, bindings);
    if (auto ok = CheckStorable(fact, "effect"); !ok) return ok;
    if (!fact.IsGround()) {
      return MakeError(ErrorCode::kInvalidArgument,
                       fmt::format("effect '{}' has unbound variables after binding "
                                   "the script's arguments",
                                   fact.ToString()));
    }
  }
  return Ok();
}

Result<void> BeliefStore::Apply(const std::vector<Term>& effects, const Bindings& bindings) {
  if (auto ok = CheckEffects(effects, bindings); !ok) return ok;
  for (const Term& effect : effects) {
    if (IsNegation(effect)) {
      Retract(Substitute(effect.args()[0], bindings));
    } else if (auto ok = Assert(Substitute(effect, bindings)); !ok) {
      return ok;
    }
  }
  return Ok();
}

Result<bool> BeliefStore::Holds(const Term& query) const { return HoldsAll({query}); }

Result<bool> BeliefStore::HoldsAll(const std::vector<Term>& conjunction,
                                   const Bindings& bindings) const {
  std::vector<Goal> goals;
  for (const Term& term : conjunction) goals.push_back(Goal{term, 0});
  bool found = false;
  Solver solver(*this);
  auto searched = solver.Solve(std::move(goals), bindings, [&](const Bindings&) {
    found = true;
    return false;
  });
  if (!searched) return std::unexpected(searched.error());
  return found;
}

Result<std::vector<Bindings>> BeliefStore::Query(const Term& query) const {
  return QueryAll({query});
}

Result<std::vector<Bindings>> BeliefStore::QueryAll(const std::vector<Term>& conjunction,
                                                    const Bindings& bindings) const {
  std::vector<std::string> variables;
  for (const Term& term : conjunction) CollectVariables(Substitute(term, bindings), variables);
  std::vector<Goal> goals;
  for (const Term& term : conjunction) goals.push_back(Goal{term, 0});
  std::vector<Bindings> solutions;
  std::size_t enumerated = 0;
  bool too_many = false;
  Solver solver(*this);
  auto searched = solver.Solve(std::move(goals), bindings, [&](const Bindings& found) {
    if (++enumerated > options_.max_solutions) {
      too_many = true;
      return false;
    }
    Bindings projected;
    for (const std::string& variable : variables) {
      projected[variable] = Substitute(Term::Variable(variable), found);
    }
    if (std::find(solutions.begin(), solutions.end(), projected) == solutions.end()) {
      solutions.push_back(std::move(projected));
    }
    return true;
  });
  if (!searched) return std::unexpected(searched.error());
  if (too_many) {
    return MakeError(ErrorCode::kLimitExceeded,
                     fmt::format("query '{}' has more than {} solutions", JoinTerms(conjunction),
                                 options_.max_solutions));
  }
  return solutions;
}

Result<std::optional<Term>> BeliefStore::FirstFailing(const std::vector<Term>& conjunction,
                                                      const Bindings& bindings) const {
  for (const Term& term : conjunction) {
    auto holds = HoldsAll({term}, bindings);
    if (!holds) return std::unexpected(holds.error());
    if (!*holds) return std::optional<Term>(Substitute(term, bindings));
  }
  return std::optional<Term>();
}

}  // namespace selfassess
