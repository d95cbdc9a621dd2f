// The belief store: mutable ground facts and Horn rules (reachable(?x) :- open(?x)),
// queried for truth or for every binding of a query's free variables. not(P) is
// negation by failure. Resolution depth is bounded: a too-deep proof is a clear
// kLimitExceeded error, never a hang. Not thread-safe; callers serialize access.
#ifndef SELFASSESS_MODEL_BELIEF_STORE_H_
#define SELFASSESS_MODEL_BELIEF_STORE_H_

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/error.h"
#include "model/term.h"

namespace selfassess {

// head :- body1, body2, ...   (an empty body makes the rule a fact schema).
struct Rule {
  Term head;
  std::vector<Term> body;

  // Parses "head :- b1, b2". Errors (kParse) name the column within the text.
  [[nodiscard]] static Result<Rule> Parse(std::string_view text);
  std::string ToString() const;
};

class BeliefStore {
 public:
  struct Options {
    // Default 64. Maximum nesting of rule applications in one proof; deeper proofs fail
    // with kLimitExceeded (a recursive rule set that does not terminate hits this).
    int max_depth = 64;
    // Default 100000. Maximum number of solutions one query may enumerate.
    std::size_t max_solutions = 100000;

    [[nodiscard]] Result<void> Validate() const;
  };

  BeliefStore() = default;
  explicit BeliefStore(Options options) : options_(options) {}

  // Adds a ground fact (a constant or compound). Asserting a fact already present is a
  // no-op. Errors (kInvalidArgument): the fact has variables, is a number or string, or
  // is a not(...).
  [[nodiscard]] Result<void> Assert(const Term& fact);
  // Adds a rule. Errors: the head is not a constant or compound, or is not(...).
  [[nodiscard]] Result<void> AddRule(Rule rule);
  // Removes every fact that unifies with `pattern` (which may hold variables) and
  // returns how many were removed. Rules are not affected.
  std::size_t Retract(const Term& pattern);

  // Applies effects in order, under `bindings`: not(P) retracts every fact matching P;
  // any other term is asserted. Errors when an asserted effect is not ground after
  // substitution; effects before the failing one stay applied, so callers that need
  // all-or-nothing validate first with CheckEffects().
  [[nodiscard]] Result<void> Apply(const std::vector<Term>& effects, const Bindings& bindings);
  // Returns an error if Apply() would fail for these effects and bindings.
  [[nodiscard]] Result<void> CheckEffects(const std::vector<Term>& effects,
                                          const Bindings& bindings) const;

  // True when the query (possibly with variables, read existentially) is provable.
  [[nodiscard]] Result<bool> Holds(const Term& query) const;
  // True when every conjunct holds under one common binding.
  [[nodiscard]] Result<bool> HoldsAll(const std::vector<Term>& conjunction,
                                      const Bindings& bindings = {}) const;
  // Every binding of the query's free variables that makes it provable, without
  // duplicates, in the order found (facts in insertion order, then rules). Each
  // Bindings maps exactly the query's variables (not the internal renamed ones).
  [[nodiscard]] Result<std::vector<Bindings>> Query(const Term& query) const;
  [[nodiscard]] Result<std::vector<Bindings>> QueryAll(const std::vector<Term>& conjunction,
                                                       const Bindings& bindings = {}) const;
  // The first conjunct that does not hold on its own under `bindings`, if any; used to
  // justify a failed pre- or operating condition.
  [[nodiscard]] Result<std::optional<Term>> FirstFailing(const std::vector<Term>& conjunction,
                                                         const Bindings& bindings) const;

  const std::vector<Term>& facts() const { return facts_; }
  const std::vector<Rule>& rules() const { return rules_; }
  const Options& options() const { return options_; }

 private:
  Options options_;
  std::vector<Term> facts_;
  std::vector<Rule> rules_;
};

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_BELIEF_STORE_H_
