// Chat scripts (DESIGN.md section 6): the human's lines of a conversation with clock
// directives for the virtual clock, and the player that turns a script into the
// transcript ("Human: ..." followed by "Robot: ...").
//
// Format, one item a line (leading and trailing spaces ignored):
//   Human: TEXT       an utterance (TEXT must not be empty)
//   # ...             a comment;   blank lines are ignored
//   @after STEP       let the running goal go on until STEP (a term: look(left)) finished
//   @wait SECONDS     advance the clock (a finite number >= 0)
//   @wait done        let the running goal finish
#ifndef SELFASSESS_DIALOGUE_CHAT_SCRIPT_H_
#define SELFASSESS_DIALOGUE_CHAT_SCRIPT_H_

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "dialogue/conversation.h"
#include "goalmgr/clock.h"
#include "goalmgr/goal_manager.h"
#include "model/action_library.h"
#include "model/error.h"
#include "model/term.h"

namespace selfassess {

struct ChatLine {
  enum class Kind { kHuman, kAfter, kWait, kWaitDone };
  Kind kind = Kind::kHuman;
  std::string text;     // kHuman: the utterance
  Term step;            // kAfter: the step to wait for
  double seconds = 0;   // kWait
  int line = 0;         // 1-based line in the source
};

struct ChatScript {
  std::string source_name;  // for messages: "demo.script"
  std::vector<ChatLine> lines;
};

// Parses a chat script. Errors (kParse) read "SOURCE:LINE: what", e.g.
// "demo.script:4: unknown directive '@sleep'",
// "demo.script:7: @wait expects seconds or 'done', got 'soon'",
// "demo.script:9: @after expects a step such as look(left): column 5: ...".
[[nodiscard]] Result<ChatScript> ParseChatScript(std::string_view text,
                                                 std::string_view source_name);
// Checks, before anything runs, that every @after names an action of `library`
// (kNotFound "SOURCE:LINE: @after fly(moon): no action of the library is fly(moon)"):
// a script that could only fail at that line starts no mission.
[[nodiscard]] Result<void> CheckScriptSteps(const ChatScript& script,
                                            const ActionLibrary& library);

// Reads and parses a file; the path names it in messages. Unreadable file: kIo; a
// directory: kInvalidArgument.
[[nodiscard]] Result<ChatScript> LoadChatScript(const std::string& path);

class ScriptPlayer {
 public:
  // `conversation` and `manager` (the one the conversation talks to) must outlive the
  // player. `clock` is the manager's clock when it is virtual, so that @wait advances
  // it; null otherwise (then @wait only runs events for that long). `after_line`, when
  // given, is called after each line has been played (the CLI commits the events
  // recorded so far there when they are due).
  ScriptPlayer(Conversation& conversation, GoalManager& manager, VirtualClock* clock,
               std::function<void()> after_line = {});

  // Plays the script and returns the transcript: for each Human line "Human: TEXT" then
  // "Robot: ANSWER". Directives drive the goal manager: @after -> RunUntilFinished(step),
  // @wait SECONDS -> RunFor(seconds, clock), @wait done -> RunUntilIdle(). Between lines
  // nothing else runs. Errors: a failing @after, as "SOURCE:LINE: @after look(left):
  // message" with the manager's code (kInvalidArgument when no goal runs: the script is
  // wrong).
  [[nodiscard]] Result<std::vector<std::string>> Play(const ChatScript& script);

 private:
  Conversation& conversation_;
  GoalManager& manager_;
  VirtualClock* clock_;
  std::function<void()> after_line_;
};

}  // namespace selfassess

#endif  // SELFASSESS_DIALOGUE_CHAT_SCRIPT_H_
