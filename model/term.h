// First-order terms: constants (arms), variables (?agent), numbers, quoted strings and
// compounds (raise(arms)). Parse, print, compare, hash, unify and substitute. Terms are
// the currency of beliefs, action scripts, goals and signatures.
#ifndef SELFASSESS_MODEL_TERM_H_
#define SELFASSESS_MODEL_TERM_H_

#include <compare>
#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "model/error.h"

namespace selfassess {

class Term {
 public:
  enum class Kind { kConstant, kVariable, kNumber, kString, kCompound };

  // The constant `nil`. Terms are normally made by the factories below or Parse().
  Term();

  static Term Constant(std::string name);
  // `name` without the leading '?': Variable("x") prints as ?x.
  static Term Variable(std::string name);
  static Term Number(double value);
  static Term String(std::string value);
  // A compound with no arguments is the constant of that name: foo() == foo.
  static Term Compound(std::string functor, std::vector<Term> args);

  // Parses one term. Grammar:
  //   term     := variable | number | string | name [ '(' [term {',' term}] ')' ]
  //   variable := '?' name        name := letter { letter | digit | '_' | '-' }
  //   number   := ['-'] digits ['.' digits] [exponent]   string := '"' chars '"'
  // Whitespace between tokens is ignored. Errors (kParse) name the 1-based column and
  // what was expected: "column 11: expected ')' or ','".
  [[nodiscard]] static Result<Term> Parse(std::string_view text);

  Kind kind() const { return kind_; }
  bool is_variable() const { return kind_ == Kind::kVariable; }
  bool is_number() const { return kind_ == Kind::kNumber; }
  bool is_string() const { return kind_ == Kind::kString; }
  // Constants and compounds both have a functor name; a constant has no arguments.
  bool is_atomic_or_compound() const {
    return kind_ == Kind::kConstant || kind_ == Kind::kCompound;
  }
  // The functor of a compound, the name of a constant or variable, a string's value.
  // For a number: its printed form.
  const std::string& name() const { return name_; }
  double number() const { return number_; }
  const std::vector<Term>& args() const { return args_; }
  std::size_t arity() const { return args_.size(); }

  // True when no variable occurs in the term.
  bool IsGround() const;

  // Canonical text, which Parse() reads back to an equal term: raise(arms), ?x,
  // 0.4, "a \"quoted\" string", at(cup,table).
  std::string ToString() const;

  std::size_t Hash() const;

  friend bool operator==(const Term& a, const Term& b);
  // A total order: by kind, then name / value, then arguments.
  friend std::strong_ordering operator<=>(const Term& a, const Term& b);

 private:
  // A term of `kind` (a constant, a variable or a string) with no arguments.
  static Term Named(Kind kind, std::string name);

  Kind kind_ = Kind::kConstant;
  std::string name_;
  double number_ = 0.0;
  std::vector<Term> args_;
};

struct TermHash {
  std::size_t operator()(const Term& term) const { return term.Hash(); }
};

// Variable name (without '?') -> value. Values may themselves contain variables.
using Bindings = std::map<std::string, Term>;

// Follows variable bindings until an unbound variable or a non-variable term.
const Term& Resolve(const Term& term, const Bindings& bindings);

// Unifies a and b under `bindings`, extending it. Returns false when they do not unify;
// `bindings` is then unchanged. Performs the occurs check.
bool Unify(const Term& a, const Term& b, Bindings& bindings);

// Replaces every bound variable by its (fully resolved) value; unbound ones stay.
Term Substitute(const Term& term, const Bindings& bindings);

// Appends the names of the variables of `term`, each once, in order of appearance.
void CollectVariables(const Term& term, std::vector<std::string>& names);

// Renames every variable ?x of `term` to ?x<suffix> (used to rename rules apart).
Term RenameVariables(const Term& term, std::string_view suffix);

// Parses a list of terms, e.g. from a YAML sequence; the error names the item index.
[[nodiscard]] Result<std::vector<Term>> ParseTerms(const std::vector<std::string>& texts);

// "a, b and c" helpers live in dialogue/; this joins terms as "t1, t2".
std::string JoinTerms(const std::vector<Term>& terms, std::string_view separator = ", ");

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_TERM_H_
