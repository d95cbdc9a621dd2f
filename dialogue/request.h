// The semantic request an utterance stands for, in DIARC's style: knowHow(dance),
// describe(how(dance)), probabilityOf(dance), do(dance), stepOf(current, dance), ...
// The parser produces requests; the Conversation (dialogue/conversation.h) answers them.
#ifndef SELFASSESS_DIALOGUE_REQUEST_H_
#define SELFASSESS_DIALOGUE_REQUEST_H_

#include <string>
#include <string_view>

#include "goalmgr/goal_manager.h"
#include "model/error.h"
#include "model/term.h"

namespace selfassess {

// One utterance understood: what is asked or ordered (`kind`), about which action
// (`action`, as a term the library may or may not know, and `phrase`, as it was said),
// and the few details some kinds carry (the step asked for, the name greeted, the
// second action of a comparison). A value type: the parser fills it from the words
// alone, without asking the goal manager; the Conversation decides what it means now
// (an unknown action is answered "I do not know how to ..."). Fields a kind does not
// use keep their defaults.
struct Request {
  enum class Kind {
    kGreet,        // "Hello Dempster."
    kKnowHow,      // "Do you know how to dance?"
    kDescribe,     // "Describe how to dance."
    kProbability,  // "What is the probability that you can dance?"
    kDo,           // "Please dance."
    kSuspend,      // "Pause."
    kResume,       // "Resume."
    kCancel,       // "Stop."
    kStepOf,       // "What is the current step of dance?"
    kDuration,     // "How long will it take you to dance?"
    kConfidence,   // "How sure are you that you can dance?"
    kWeakestStep,  // "Which step of dance is most likely to fail?"
    kCompare,      // "Which is more likely to succeed, X or Y?" / "Which is faster, X or Y?"
    kUnknown,      // anything else
  };

  Kind kind = Kind::kUnknown;
  // The action asked about: dance, raise(arms), fly (an unknown phrase becomes a
  // constant, words joined by '_'). For kStepOf with an empty `phrase`: unused, the
  // request is about the current goal ("What are you doing?").
  Term action;
  // The action as the human said it, turned to first person: "dance", "raise my arms".
  std::string phrase;
  // kStepOf: which step.
  StepLocation location = StepLocation::kCurrent;
  // kGreet: the name addressed, as written ("Dempster"); empty when none.
  std::string name;
  // kCompare: the second action and how to compare (by success, else by duration).
  Term other_action;
  std::string other_phrase;
  bool by_duration = false;

  // True for a kStepOf request about whatever the robot is doing now.
  bool about_current_goal() const { return kind == Kind::kStepOf && phrase.empty(); }
};

// "greet", "knowHow", "describe", "probabilityOf", "do", "suspend", "resume", "cancel",
// "stepOf", "unknown".
std::string_view ToString(Request::Kind kind);
// The inverse of ToString(Request::Kind). Errors (kParse) name the text.
[[nodiscard]] Result<Request::Kind> ParseRequestKind(std::string_view text);

// The request in predicate form: greet(Dempster) (greet without a name),
// knowHow(dance), describe(how(dance)), probabilityOf(raise(arms)), do(dance),
// suspend, resume, cancel, stepOf(current,dance) (stepOf(current,?goal) for the current
// goal), unknown.
std::string ToString(const Request& request);

}  // namespace selfassess

#endif  // SELFASSESS_DIALOGUE_REQUEST_H_
