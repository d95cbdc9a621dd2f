// Action scripts (paper section 3.2, DESIGN.md section 4): name, typed arguments, pre-,
// operating, success- and failure post-conditions, steps (or primitive), a say template,
// optional success and duration priors. Steps include the control steps if / retry /
// choose / repeat, kept as a tree of Step values.
#ifndef SELFASSESS_MODEL_ACTION_SCRIPT_H_
#define SELFASSESS_MODEL_ACTION_SCRIPT_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/error.h"
#include "model/term.h"

namespace selfassess {

// Where something was written: "nao.yaml:12:7". line and column are 1-based; 0 = unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
  std::string ToString() const;
};

// The variable every script has implicitly, bound to the robot itself (the constant
// `self`): danced(?actor).
inline constexpr std::string_view kActorVariable = "actor";
inline constexpr std::string_view kSelfConstant = "self";

enum class ChooseBy { kSuccess, kDuration };
std::string_view ToString(ChooseBy by);
[[nodiscard]] Result<ChooseBy> ParseChooseBy(std::string_view text);

// One step of a script. Exactly the fields of its kind are meaningful.
struct Step {
  enum class Kind { kAction, kIf, kRetry, kChoose, kRepeat };
  Kind kind = Kind::kAction;

  Term action;                          // kAction: raise(arms), look(?dir)
  std::vector<Term> conditions;         // kIf: a conjunction over beliefs
  std::optional<double> p;              // kIf: prior mean of a condition observed at run time
  std::vector<Step> then_steps;         // kIf
  std::vector<Step> else_steps;         // kIf (may be empty)
  std::vector<Step> body;               // kRetry, kRepeat
  int attempts = 0;                     // kRetry: at most this many attempts, >= 1
  int times = 0;                        // kRepeat: exactly this many runs, >= 0
  std::vector<std::vector<Step>> alternatives;  // kChoose: at least one
  ChooseBy by = ChooseBy::kSuccess;     // kChoose

  SourceLocation location;

  static Step Action(Term action, SourceLocation location = {});
  // A compact one-line form: "look(left)", "if blocked(door) then [...] else [...]",
  // "retry 3 [grasp(cup)]", "repeat 4 [step(forward)]", "choose by success [...] | [...]".
  std::string ToString() const;
};

std::string_view ToString(Step::Kind kind);

// A typed argument ?part:bodypart. `type` is empty when the library does not give one.
struct ArgumentSpec {
  std::string variable;  // without '?'
  std::string type;
};

// Success prior given in the library: Beta(mean * strength, (1 - mean) * strength).
struct SuccessPrior {
  double mean = 0.5;
  double strength = 2.0;
};

// Duration prior given in the library: log-normal with this median (seconds) and
// standard deviation of log duration (`spread`).
struct DurationPrior {
  double median_s = 1.0;
  double spread = 0.5;
};

struct ActionScript {
  std::string name;
  std::vector<ArgumentSpec> args;
  std::vector<Term> pre;
  std::vector<Term> operating;
  std::vector<Term> post;
  std::vector<Term> fail_post;
  bool primitive = false;
  std::vector<Step> steps;          // empty for a primitive
  std::string say;                  // "raise my ?part"; the name when not given
  std::optional<SuccessPrior> prior;
  std::optional<DurationPrior> duration_prior;
  SourceLocation location;

  // name(?a, ?b): the script's head term, with its declared argument variables.
  Term Head() const;
  std::size_t arity() const { return args.size(); }
};

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_ACTION_SCRIPT_H_
