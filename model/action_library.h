// The action library: every action script a robot knows, loaded from one YAML file
// (DESIGN.md section 4), with the robot's name, argument types and initial beliefs.
// Lookup by name and arguments (unification: raise(arms) finds raise(?part)) and by
// post-condition (danced(self) finds dance). Immutable after loading; thread-safe reads.
#ifndef SELFASSESS_MODEL_ACTION_LIBRARY_H_
#define SELFASSESS_MODEL_ACTION_LIBRARY_H_

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/action_script.h"
#include "model/belief_store.h"
#include "model/error.h"
#include "model/library_limits.h"
#include "model/script_index.h"
#include "model/term.h"

namespace selfassess {

// A script found for a term, with the bindings of its argument variables (and of
// ?actor to self).
struct ScriptMatch {
  const ActionScript* script = nullptr;
  Bindings bindings;
};

class ActionLibrary {
 public:
  ActionLibrary() = default;

  // Loads and validates a whole library. A malformed file is rejected whole: the
  // error (kParse or kInvalidArgument) reads "FILE:LINE:COLUMN: field: what was
  // expected", e.g. "nao.yaml:14:13: actions[2].prior.mean: expected a number from
  // 1e-06 to 0.999999, got 1.5". An unreadable file is kIo.
  // `limits` bound the file's size, its steps, names and texts and how deep its scripts
  // nest (model/library_limits.h); a limit hit is kLimitExceeded, naming it.
  [[nodiscard]] static Result<ActionLibrary> LoadFile(const std::string& path,
                                                      const LibraryLimits& limits = {});
  // Same, from text; `source_name` stands for the file in error messages.
  [[nodiscard]] static Result<ActionLibrary> LoadString(std::string_view yaml,
                                                        std::string_view source_name,
                                                        const LibraryLimits& limits = {});

  // The robot's name (robot.name), e.g. Dempster.
  const std::string& robot_name() const { return robot_name_; }
  const std::vector<ActionScript>& scripts() const { return scripts_; }
  // Argument type -> its members (types: section); a type absent here is open.
  const std::map<std::string, std::vector<Term>>& types() const { return types_; }
  // Initial facts (beliefs:) and rules (rules:) of the robot's world.
  const std::vector<Term>& initial_facts() const { return initial_facts_; }
  const std::vector<Rule>& initial_rules() const { return initial_rules_; }

  // The script named `name` with `arity` arguments, or nullptr.
  const ActionScript* FindByName(std::string_view name, std::size_t arity) const;
  // True when some script has this name (any arity).
  bool HasActionNamed(std::string_view name) const;
  // The script whose head unifies with `action` (same name and arity, typed arguments
  // respected), with bindings; nullopt when none matches.
  std::optional<ScriptMatch> Find(const Term& action) const;
  // Every script with a success post-condition that unifies with `state`, in library
  // order, with bindings (?actor bound to self).
  std::vector<ScriptMatch> FindByPostCondition(const Term& state) const;
  // True when `value` is a member of `type` (or the type is open).
  bool IsOfType(const Term& value, const std::string& type) const;

  // Builds a belief store holding the initial facts and rules.
  [[nodiscard]] Result<BeliefStore> MakeInitialBeliefs(BeliefStore::Options options = {}) const;

  // Internal: used by the loader to fill a validated library.
  struct Parts {
    std::string robot_name;
    std::vector<ActionScript> scripts;
    std::map<std::string, std::vector<Term>> types;
    std::vector<Term> initial_facts;
    std::vector<Rule> initial_rules;
    // The loader's index of `scripts` (by position), so that it is not built twice;
    // built from `scripts` when not given.
    std::optional<ScriptIndex> index;
  };
  explicit ActionLibrary(Parts parts);

 private:
  std::string robot_name_;
  std::vector<ActionScript> scripts_;
  std::map<std::string, std::vector<Term>> types_;
  std::vector<Term> initial_facts_;
  std::vector<Rule> initial_rules_;
  ScriptIndex index_;  // of scripts_, by position: copies and moves keep it valid
};

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_ACTION_LIBRARY_H_
