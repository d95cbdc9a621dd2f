// Sentences from say templates (DESIGN.md section 6): an action's `say` template with
// its arguments filled in ("raise my ?part" + {part: arms} -> "raise my arms"), the
// English list joins the answers use ("I A, I B, and I C"), seconds in words ("9.8
// seconds", "3.5 minutes"; numbers by model/number_format.h), and the question for an
// argument left unsaid ("Should I raise my arms or my head?").
#ifndef SELFASSESS_DIALOGUE_SAY_H_
#define SELFASSESS_DIALOGUE_SAY_H_

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "model/action_library.h"
#include "model/term.h"

namespace selfassess {

// The words of a term: a constant's name with '_' read as a space (jump_rope -> "jump
// rope"), a number as printed, a string's value, a variable's name without '?', and a
// compound as its functor's words followed by its arguments' words ("wave(hand)" ->
// "wave hand").
std::string TermWords(const Term& term);

// Fills a say template: every ?var (a '?' followed by letters, digits, '_' or '-')
// becomes TermWords of its value under `bindings`; ?actor reads "myself". An unbound
// variable reads as its name ("raise my part").
std::string FillSay(std::string_view say_template, const Bindings& bindings);

// The words for an action: its script's say template filled with the bindings of
// ActionLibrary::Find; TermWords(action) when the library has no script for it.
std::string SayAction(const ActionLibrary& library, const Term& action);

// Seconds for speech: "0.62 seconds", "9.8 seconds", "12 seconds", "3.5 minutes";
// "an unknown time" for a negative or non-finite value.
std::string FormatSeconds(double seconds);

// English list of clauses: "a"; "a and b"; "a, b, and c". Empty for none.
std::string JoinClauses(const std::vector<std::string>& clauses);
// Alternatives: "a"; "either a or b"; "either a, b, or c".
std::string JoinAlternatives(const std::vector<std::string>& clauses);
// Choices offered in a question: "a"; "a or b"; "a, b, or c". Empty for none.
std::string JoinChoices(const std::vector<std::string>& clauses);

// When `action` is an action of the library with an argument left unbound (raise(?part),
// from "raise" said alone), the question that asks for the first such argument, built
// from the say template with each value of the argument's type: "Should I raise my arms,
// my leftarm, or my rightarm?" (the words before the argument said once, a determiner
// such as "my" kept with each value); for a type without listed values, "To raise, I
// need to know which part you mean.". A say template that does not mention the argument
// reads as the script's name followed by its arguments ("hold up ?part"). nullopt when
// every argument is bound or the library has no script for `action`.
std::optional<std::string> AskForMissingArgument(const ActionLibrary& library,
                                                 const Term& action);

}  // namespace selfassess

#endif  // SELFASSESS_DIALOGUE_SAY_H_
