// A signature is a parameterized action with its arguments bound, raise(arms): the
// unit whose performance is tracked. Its action name (raise) is the level that pools
// over arguments.
#ifndef SELFASSESS_MODEL_SIGNATURE_H_
#define SELFASSESS_MODEL_SIGNATURE_H_

#include <compare>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "model/error.h"
#include "model/term.h"

namespace selfassess {

class Signature {
 public:
  // REQUIRES: term is ground and a constant or compound.
  explicit Signature(Term term);

  // Parses "raise(arms)". Errors: a parse error, a variable in the term, or a term
  // that is not an action (a number or string).
  [[nodiscard]] static Result<Signature> Parse(std::string_view text);
  // Like the constructor, but an error instead of an abort for a non-ground term.
  [[nodiscard]] static Result<Signature> FromTerm(const Term& term);

  const Term& term() const { return term_; }
  // The action name: raise for raise(arms).
  const std::string& action() const { return term_.name(); }
  std::size_t arity() const { return term_.arity(); }
  // "raise(arms)": the key of this signature in the model and the database.
  const std::string& key() const { return key_; }

  friend bool operator==(const Signature& a, const Signature& b) { return a.key_ == b.key_; }
  friend std::strong_ordering operator<=>(const Signature& a, const Signature& b) {
    return a.key_ <=> b.key_;
  }

 private:
  Term term_;
  std::string key_;
};

struct SignatureHash {
  std::size_t operator()(const Signature& signature) const;
};

// The term an observed `if` condition is tracked under, like an action's signature:
// the condition itself for one condition (far(person)), and(c1, c2, ...) for a
// conjunction. The executor records each observation under it; the plan builder reads
// the condition's learned probability from it. REQUIRES: !conditions.empty().
Term ConditionSignature(const std::vector<Term>& conditions);

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_SIGNATURE_H_
