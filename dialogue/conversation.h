// Answers in English (DESIGN.md section 6): a Conversation parses each utterance into a
// Request, asks the goal manager (goals, steps, pause and resume) or the robot's
// self-assessment (how likely, how sure, how long, which step, which is better), and
// words the answer from the library's say templates: "The probability that I dance is
// 0.9."
#ifndef SELFASSESS_DIALOGUE_CONVERSATION_H_
#define SELFASSESS_DIALOGUE_CONVERSATION_H_

#include <optional>
#include <string>
#include <string_view>

#include "dialogue/parser.h"
#include "dialogue/request.h"
#include "goalmgr/goal_manager.h"
#include "goalmgr/self_assessment.h"

namespace selfassess {

// One conversation between the robot and a speaker. Not thread-safe (one speaker at a
// time); the goal manager it talks to is, so a worker may run meanwhile.
class Conversation {
 public:
  // `manager` (and its library) and `assessment` must outlive the conversation.
  // `speaker` is the name the robot greets ("Hello Tyler.").
  Conversation(GoalManager& manager, SelfAssessment& assessment, std::string speaker = "Tyler");

  // Answers one utterance (the sentences are listed in the .cc, per request kind):
  //   greet        "Hello Tyler." (the robot's name or none); "I am Dempster, not Bob."
  //   knowHow      "Yes." / "No, I do not know how to fly."
  //   describe     "To dance, I raise my arms, ..., and I lower my arms."
  //   probability  "The probability that I dance is 0.9." (SelfAssessment::Assess)
  //   do           "Okay." (GoalManager::Submit) / "I do not know how to fly."
  //   suspend, resume, cancel   "Okay." / "I am not doing anything right now." /
  //                "There is nothing to resume." / "Okay. I will continue to dance after
  //                I exercise." (resumed behind a goal of higher priority)
  //   stepOf       "The current step of dance is that I look right." /
  //                "I have not been asked to dance." / "Dance has no previous step yet."
  //   unknown      "Sorry, I did not understand that."
  // An action named without an argument it needs ("Please raise.") gets the question
  // for it instead (describe, probability, do, duration, confidence, weakest step,
  // compare): "Should I raise my arms, my leftarm, or my rightarm?"
  // (AskForMissingArgument). Never throws and never crashes, whatever the input.
  std::string Respond(std::string_view utterance);

  // The request the last utterance was parsed into (kUnknown before the first).
  const Request& last_request() const { return last_request_; }
  const std::string& speaker() const { return speaker_; }

 private:
  std::string Answer(const Request& request);
  std::string Greet(const Request& request) const;
  std::string KnowHow(const Request& request) const;
  std::string Describe(const Request& request) const;
  std::string Probability(const Request& request) const;
  std::string Do(const Request& request);
  std::string Suspend();
  std::string Resume();
  std::string Cancel();
  std::string StepOf(const Request& request) const;
  std::string Duration(const Request& request) const;
  std::string Confidence(const Request& request) const;
  std::string WeakestStep(const Request& request) const;
  std::string Compare(const Request& request) const;
  std::string StepOfCurrentGoal(StepLocation location) const;
  // "I look right" (or a control step in words) for a step of goal `id`.
  std::string StepClause(GoalId id, const StepInfo& step) const;
  // The goal a suspend or cancel is about: the current goal, else the newest pending one.
  std::optional<Goal> GoalToControl() const;

  GoalManager& manager_;
  SelfAssessment& assessment_;
  std::string speaker_;
  UtteranceParser parser_;
  Request last_request_;
};

}  // namespace selfassess

#endif  // SELFASSESS_DIALOGUE_CONVERSATION_H_
