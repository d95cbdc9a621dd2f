// Chat scripts: parsing (every line kind, errors with line numbers), loading, and the
// player's directives against the real goal manager on a virtual clock.
#include "dialogue/chat_script.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "tests/dialogue/dialogue_world.h"

namespace selfassess {
namespace {

using testing_support::MakeWorld;

TEST(ParseChatScript, ReadsEveryKindOfLineWithItsNumber) {
  auto script = ParseChatScript(
      "# a comment\n"
      "\n"
      "Human: Hello Dempster.\r\n"
      "   Human:   Please dance.   \n"
      "@after look(left)\n"
      "@wait 2.5\n"
      "@wait done\n"
      "@wait 0\n"
      "  # indented comment\n"
      "Human: Pause.",
      "demo.script");
  ASSERT_TRUE(script) << script.error().message;
  EXPECT_EQ(script->source_name, "demo.script");
  ASSERT_EQ(script->lines.size(), 7u);
  EXPECT_EQ(script->lines[0].kind, ChatLine::Kind::kHuman);
  EXPECT_EQ(script->lines[0].text, "Hello Dempster.");
  EXPECT_EQ(script->lines[0].line, 3);
  EXPECT_EQ(script->lines[1].text, "Please dance.");
  EXPECT_EQ(script->lines[2].kind, ChatLine::Kind::kAfter);
  EXPECT_EQ(script->lines[2].step.ToString(), "look(left)");
  EXPECT_EQ(script->lines[2].line, 5);
  EXPECT_EQ(script->lines[3].kind, ChatLine::Kind::kWait);
  EXPECT_DOUBLE_EQ(script->lines[3].seconds, 2.5);
  EXPECT_EQ(script->lines[4].kind, ChatLine::Kind::kWaitDone);
  EXPECT_EQ(script->lines[5].kind, ChatLine::Kind::kWait);
  EXPECT_DOUBLE_EQ(script->lines[5].seconds, 0.0);
  EXPECT_EQ(script->lines[6].text, "Pause.");
  EXPECT_EQ(script->lines[6].line, 10);
}

TEST(ParseChatScript, EmptyScriptsAreFine) {
  auto empty = ParseChatScript("", "empty.script");
  ASSERT_TRUE(empty);
  EXPECT_TRUE(empty->lines.empty());
  auto comments = ParseChatScript("# only\n\n# comments\n", "c.script");
  ASSERT_TRUE(comments);
  EXPECT_TRUE(comments->lines.empty());
}

// The error message of parsing `text`, or "" when it parses.
std::string ErrorOf(std::string_view text) {
  auto script = ParseChatScript(text, "demo.script");
  if (script) return "";
  EXPECT_EQ(script.error().code, ErrorCode::kParse);
  return script.error().message;
}

TEST(ParseChatScript, MalformedLinesNameTheLine) {
  EXPECT_EQ(ErrorOf("Human: a\nHuman: b\n\n@sleep 3\n"),
            "demo.script:4: unknown directive '@sleep'");
  EXPECT_EQ(ErrorOf("\n\n\n\n\n\n@wait soon\n"),
            "demo.script:7: @wait expects seconds or 'done', got 'soon'");
  EXPECT_EQ(ErrorOf("@wait\n"), "demo.script:1: @wait expects seconds or 'done', got ''");
  EXPECT_EQ(ErrorOf("@wait 2s\n"), "demo.script:1: @wait expects seconds or 'done', got '2s'");
  EXPECT_EQ(ErrorOf("@wait -1\n"),
            "demo.script:1: @wait expects a finite number of seconds >= 0, got '-1'");
  EXPECT_EQ(ErrorOf("@wait inf\n"),
            "demo.script:1: @wait expects a finite number of seconds >= 0, got 'inf'");
  EXPECT_EQ(ErrorOf("@wait nan\n"),
            "demo.script:1: @wait expects a finite number of seconds >= 0, got 'nan'");
  EXPECT_EQ(ErrorOf("@after\n"), "demo.script:1: @after expects a step such as look(left)");
  const std::string bad_term = ErrorOf("# c\n@after look(left\n");
  EXPECT_EQ(bad_term.rfind("demo.script:2: @after expects a step such as look(left): column ", 0),
            0u)
      << bad_term;
  EXPECT_EQ(ErrorOf("@after 3\n"),
            "demo.script:1: @after expects a step such as look(left), got '3'");
  EXPECT_EQ(ErrorOf("Human:\n"), "demo.script:1: expected an utterance after 'Human:'");
  const std::string robot_line = ErrorOf("Human: Hi\nRobot: Hello Tyler.\n");
  EXPECT_EQ(robot_line.rfind("demo.script:2: expected 'Human: ...'", 0), 0u) << robot_line;
  EXPECT_NE(robot_line.find("got 'Robot: Hello Tyler.'"), std::string::npos) << robot_line;
}

TEST(ParseChatScript, RandomBytesNeverCrash) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  const std::string pieces[] = {"Human: ", "@after ", "@wait ", "done", "\n", "#", "(", "1.5",
                                "look(left)", "@", " "};
  std::uniform_int_distribution<std::size_t> piece(0, std::size(pieces) - 1);
  for (int i = 0; i < 2000; ++i) {
    std::string text;
    for (int j = 0; j < 60; ++j) {
      if (i % 2 == 0) {
        text.push_back(static_cast<char>(byte(rng)));
      } else {
        text += pieces[piece(rng)];
      }
    }
    auto script = ParseChatScript(text, "fuzz.script");
    if (!script) {
      EXPECT_EQ(script.error().message.rfind("fuzz.script:", 0), 0u);
    }
  }
}

TEST(LoadChatScript, ReadsAFileAndReportsAMissingOne) {
  const std::string path = testing::TempDir() + "/dialogue_chat_script_test.script";
  {
    std::ofstream file(path);
    file << "Human: Hello.\n@wait sometime\n";
  }
  auto bad = LoadChatScript(path);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::kParse);
  EXPECT_EQ(bad.error().message,
            path + ":2: @wait expects seconds or 'done', got 'sometime'");
  {
    std::ofstream file(path);
    file << "Human: Hello.\n";
  }
  auto good = LoadChatScript(path);
  ASSERT_TRUE(good) << good.error().message;
  EXPECT_EQ(good->lines.size(), 1u);
  std::remove(path.c_str());
  auto missing = LoadChatScript(path);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::kIo);
  EXPECT_NE(missing.error().message.find(path), std::string::npos);
}

class ScriptPlayerTest : public testing::Test {
 protected:
  void SetUp() override {
    world_ = MakeWorld();
    ASSERT_TRUE(world_);
    conversation_ = std::make_unique<Conversation>(*world_->manager, *world_->assessment);
    player_ = std::make_unique<ScriptPlayer>(*conversation_, *world_->manager, &world_->clock);
  }
  Result<std::vector<std::string>> Play(std::string_view text) {
    auto script = ParseChatScript(text, "test.script");
    EXPECT_TRUE(script) << script.error().message;
    if (!script) return std::unexpected(script.error());
    return player_->Play(*script);
  }

  std::unique_ptr<testing_support::World> world_;
  std::unique_ptr<Conversation> conversation_;
  std::unique_ptr<ScriptPlayer> player_;
};

TEST_F(ScriptPlayerTest, TranscriptAlternatesHumanAndRobot) {
  auto transcript = Play("Human: Hello Dempster.\nHuman: Can you fly?\n");
  ASSERT_TRUE(transcript) << transcript.error().message;
  EXPECT_EQ(*transcript, (std::vector<std::string>{"Human: Hello Dempster.", "Robot: Hello Tyler.",
                                                   "Human: Can you fly?",
                                                   "Robot: No, I do not know how to fly."}));
}

TEST_F(ScriptPlayerTest, AfterWithoutARunningGoalNamesTheLine) {
  auto transcript = Play("Human: Hello.\n@after look(left)\n");
  ASSERT_FALSE(transcript);
  // Bad input (exit 2), not a failure of the program: it used to be kFailedPrecondition.
  EXPECT_EQ(transcript.error().code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(transcript.error().message.rfind("test.script:2: @after look(left): ", 0), 0u)
      << transcript.error().message;
}

TEST_F(ScriptPlayerTest, AfterAStepTheGoalNeverTakesFails) {
  auto transcript = Play("Human: Please dance.\n@after look(up)\n");
  ASSERT_FALSE(transcript);
  EXPECT_EQ(transcript.error().code, ErrorCode::kNotFound);
  EXPECT_EQ(transcript.error().message.rfind("test.script:2: @after look(up): ", 0), 0u)
      << transcript.error().message;
}

TEST_F(ScriptPlayerTest, WaitSecondsAdvancesTheClockAndRunsForThatLong) {
  // Nothing to run: the clock just moves.
  ASSERT_TRUE(Play("@wait 2.5\n"));
  EXPECT_DOUBLE_EQ(world_->clock.NowS(), 2.5);
  // FakeRobot primitives take 1 s: within 2.5 s raise, lower and look(left) start (the
  // last one completes), so the current step is look(right).
  auto transcript = Play(
      "Human: Please dance.\n@wait 2.5\nHuman: What is the current step of dance?\n");
  ASSERT_TRUE(transcript) << transcript.error().message;
  EXPECT_EQ(transcript->back(), "Robot: The current step of dance is that I look right.");
  EXPECT_DOUBLE_EQ(world_->clock.NowS(), 5.5);
}

TEST_F(ScriptPlayerTest, WaitDoneLetsTheGoalFinishAndNoDirectiveMovesNothing) {
  auto transcript = Play("Human: Please dance.\nHuman: What are you doing?\n");
  ASSERT_TRUE(transcript);
  EXPECT_EQ(transcript->back(), "Robot: I am about to dance.");
  EXPECT_DOUBLE_EQ(world_->clock.NowS(), 0.0);
  transcript = Play("@wait done\nHuman: What is the current step of dance?\n");
  ASSERT_TRUE(transcript);
  EXPECT_EQ(transcript->back(), "Robot: Dance has ended, so it has no current step.");
  EXPECT_DOUBLE_EQ(world_->clock.NowS(), 7.0);
}

}  // namespace
}  // namespace selfassess
