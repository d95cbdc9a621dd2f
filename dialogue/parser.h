// English utterances -> semantic requests (DESIGN.md section 6): "Do you know how to
// dance?" -> knowHow(dance), "What is the current step of dance?" -> stepOf(current,
// dance). Tolerant of case, punctuation and extra spaces; robot-independent (action
// phrases are matched against the library's say templates).
#ifndef SELFASSESS_DIALOGUE_PARSER_H_
#define SELFASSESS_DIALOGUE_PARSER_H_

#include <cstddef>
#include <optional>
#include <string>
#include <span>
#include <string_view>
#include <vector>

#include "dialogue/phrase_matcher.h"
#include "dialogue/request.h"
#include "dialogue/words.h"
#include "model/action_library.h"

namespace selfassess {

// The forms understood (X is an action phrase, matched by ActionPhraseMatcher after
// second person is turned into first: "raise your arms" -> raise(arms)):
//   greet        hello / hi / hey / greetings / good morning|afternoon|evening [there]
//                [NAME]; the robot's name alone. A greeting followed by another request
//                ("Hi, can you dance?") is that request.
//   knowHow      do you know how [to] X; can you X; could you X; are you able to X;
//                would you be able to X; is it possible for you to X
//   describe     describe|explain [how to | how you would | how you] X; tell me how
//                [to | you would | you] X; how would|do|will|can you X; how to X
//   probability  what is|are the|your probability|chance|chances|likelihood|odds
//                [that | of | for] you [can|will|could|would|are able to] [to] X;
//                how likely|probable are you to X; how likely|probable is it [that]
//                you [can|will|could|would] X; how likely is it for you to X
//   do           please X / X please / kindly X; can|could|would|will you please X;
//                would you X; i want you to X; i would like you to X; go ahead and X;
//                try to X; X alone when X is an action the library knows
//   suspend      pause ...; wait ...; hold on ...; hang on ...; stop for a moment;
//                freeze
//   resume       resume ...; continue ...; go on; carry on; keep going; go ahead;
//                proceed ...; unpause
//   cancel       stop ...; cancel ...; abort ...; never mind; forget it; quit
//   stepOf       what is|was|will be|which is [the|your] current|previous|prior|last|
//                next|following step [of|in|for X] (no X: the current goal);
//                what are you doing [now|right now|at the moment]; what step are you on
//                [in X]; what did you just do (previous); what will you do next (next)
// Words "please", "kindly", leading "okay" / "ok" / "now" / "so" / "alright" / "well"
// and the robot's name as a vocative ("Dempster, dance.") are ignored.
class UtteranceParser {
 public:
  // Longer utterances are not understood (kUnknown): no one says them, and it keeps
  // every parse cheap whatever the input.
  static constexpr std::size_t kMaxWords = 100;

  // `library` must outlive the parser.
  explicit UtteranceParser(const ActionLibrary& library);

  // The request an utterance stands for; kUnknown when no form matches. Never fails
  // and never throws, whatever the bytes.
  Request Parse(std::string_view utterance) const;

 private:
  Request ParseWords(std::vector<Word> words, bool allow_greeting) const;
  std::optional<Request> ParseGreeting(const std::vector<Word>& words) const;
  std::optional<Request> ParseControl(const std::vector<Word>& words) const;
  std::optional<Request> ParseStepOf(const std::vector<Word>& words) const;
  std::optional<Request> ParseProbability(const std::vector<Word>& words) const;
  std::optional<Request> ParseDuration(const std::vector<Word>& words) const;
  std::optional<Request> ParseConfidence(const std::vector<Word>& words) const;
  std::optional<Request> ParseWeakestStep(const std::vector<Word>& words) const;
  std::optional<Request> ParseCompare(const std::vector<Word>& words) const;
  std::optional<Request> ParseDescribe(const std::vector<Word>& words) const;
  std::optional<Request> ParseKnowHow(const std::vector<Word>& words, bool polite) const;
  std::optional<Request> ParseDo(const std::vector<Word>& words) const;
  // The request of `kind` about the action phrase words[begin...]; nullopt when empty.
  std::optional<Request> About(Request::Kind kind, const std::vector<Word>& words,
                               std::size_t begin) const;
  // The request of `kind` about the words after the first of `patterns` that matches at
  // the start; nullopt when none matches (or nothing follows). The shape of most forms.
  std::optional<Request> AboutAfterAny(Request::Kind kind, const std::vector<Word>& words,
                                       std::span<const std::string_view> patterns) const;
  PhraseMatch MatchPhrase(std::vector<Word> words) const;
  bool IsRobotName(const std::vector<Word>& words, std::size_t begin, std::size_t& end) const;

  const ActionLibrary& library_;
  ActionPhraseMatcher matcher_;
  std::vector<std::string> robot_name_;  // lower-case words of the robot's name
};

}  // namespace selfassess

#endif  // SELFASSESS_DIALOGUE_PARSER_H_
