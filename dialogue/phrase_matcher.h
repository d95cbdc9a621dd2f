// Action phrases -> action terms: "raise my arms" -> raise(arms) by the library's say
// templates ("raise my ?part"), "raise(arms)" as a written term, "raise arms" by script
// name, and anything else ("jump rope") -> an unknown constant (jump_rope).
#ifndef SELFASSESS_DIALOGUE_PHRASE_MATCHER_H_
#define SELFASSESS_DIALOGUE_PHRASE_MATCHER_H_

#include <optional>
#include <string>
#include <vector>

#include "dialogue/words.h"
#include "model/action_library.h"
#include "model/term.h"

namespace selfassess {

struct PhraseMatch {
  Term action;         // raise(arms); jump_rope when unknown
  std::string phrase;  // "raise my arms": the words in lower case (for a written term
                       // the library knows, its say template filled in)
  bool known = false;  // ActionLibrary::Find has a script for `action`
};

// Turns second person into first: your -> my, yourself -> myself, yours -> mine,
// you -> me (in both the written and the lower-case form of each word).
void ToFirstPerson(std::vector<Word>& words);

class ActionPhraseMatcher {
 public:
  // `library` must outlive the matcher.
  explicit ActionPhraseMatcher(const ActionLibrary& library);

  // Matches a phrase already in first person, trying in order:
  //  1. a written term ("raise(arms)", any word holding '('), in written then lower case;
  //  2. the say templates in library order: a literal word matches itself (case
  //     ignored), "?var" matches one word that reads as a constant or number and becomes
  //     that argument, "?actor" matches "myself"; the first whose term
  //     ActionLibrary::Find accepts (typed arguments respected) wins;
  //  3. a script name followed by one word per argument ("raise arms"), or a bare name
  //     ("raise" -> raise(?part), the script's head);
  //  4. the same without a leading article (the / a / an);
  //  5. unknown: the constant of the lower-case words joined by '_', keeping letters,
  //     digits, '_' and '-' (others become '_'; "action" when nothing is left).
  // Never fails; an empty phrase gives the unknown constant `nothing`.
  PhraseMatch Match(const std::vector<Word>& words) const;

 private:
  struct Template {
    const ActionScript* script = nullptr;
    std::vector<std::string> words;  // lower case; "?part" for a variable
  };

  std::optional<PhraseMatch> MatchTerm(const std::vector<Word>& words) const;
  std::optional<PhraseMatch> MatchTemplates(const std::vector<Word>& words) const;
  std::optional<PhraseMatch> MatchByName(const std::vector<Word>& words) const;
  std::optional<PhraseMatch> Known(const Term& action, std::string phrase) const;

  const ActionLibrary& library_;
  std::vector<Template> templates_;
};

}  // namespace selfassess

#endif  // SELFASSESS_DIALOGUE_PHRASE_MATCHER_H_
