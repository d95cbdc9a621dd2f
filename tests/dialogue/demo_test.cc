// The paper's demonstration (section 4, DESIGN.md section 6) end to end: the Table 1
// dance library, the real goal manager on a FakeRobot, a chat script with @after and
// @wait, compared line for line with the expected transcript. Then the same with the
// Nao library and demo script from nao/.
#include <gtest/gtest.h>

#include "tests/support/demo_transcript.h"

#include <string>
#include <vector>

#include "dialogue/chat_script.h"
#include "dialogue/conversation.h"
#include "tests/dialogue/dialogue_world.h"

namespace selfassess {
namespace {

using testing_support::MakeWorld;
using testing_support::MakeWorldFromFile;

constexpr std::string_view kDemoScript = R"(# The demonstration.
Human: Hello Dempster.
Human: Do you know how to dance?
Human: Describe how to dance.
Human: What is the probability that you can dance?
Human: Please dance.
@after look(left)
Human: Pause.
Human: What is the current step of dance?
Human: What is the previous step of dance?
Human: What is the next step of dance?
Human: Resume.
@wait done
Human: What is the probability that you can dance?
)";

const std::vector<std::string>& kExpectedTranscript = testing_support::DemoTranscript();

void ExpectTranscript(const std::vector<std::string>& actual) {
  ASSERT_EQ(actual.size(), kExpectedTranscript.size());
  for (std::size_t i = 0; i < actual.size(); ++i) {
    EXPECT_EQ(actual[i], kExpectedTranscript[i]) << "line " << i + 1;
  }
}

TEST(Demonstration, TranscriptMatchesThePaperLineForLine) {
  auto world = MakeWorld();
  ASSERT_TRUE(world);
  auto script = ParseChatScript(kDemoScript, "demo.script");
  ASSERT_TRUE(script) << script.error().message;
  Conversation conversation(*world->manager, *world->assessment, "Tyler");
  ScriptPlayer player(conversation, *world->manager, &world->clock);
  auto transcript = player.Play(*script);
  ASSERT_TRUE(transcript) << transcript.error().message;
  ExpectTranscript(*transcript);
  // The dance ran to its end, every primitive once per step.
  ASSERT_EQ(world->manager->PastGoals().size(), 1u);
  EXPECT_EQ(world->manager->PastGoals()[0].status, GoalStatus::kSatisfied);
  EXPECT_EQ(world->robot.CallCount("raise(arms)"), 2);
  EXPECT_EQ(world->robot.CallCount("look(right)"), 1);
}

TEST(Demonstration, ThePauseLandsAfterLookLeft) {
  auto world = MakeWorld();
  ASSERT_TRUE(world);
  Conversation conversation(*world->manager, *world->assessment);
  ASSERT_EQ(conversation.Respond("Please dance."), "Okay.");
  ASSERT_TRUE(world->manager->RunUntilFinished(*Term::Parse("look(left)")));
  ASSERT_EQ(conversation.Respond("Pause."), "Okay.");
  // Nothing runs while paused.
  world->manager->RunUntilIdle();
  EXPECT_EQ(world->robot.CallCount("look(right)"), 0);
  EXPECT_EQ(conversation.Respond("What are you doing?"),
            "I have paused dance: the current step is that I look right.");
  EXPECT_EQ(conversation.Respond("Resume."), "Okay.");
  EXPECT_EQ(conversation.Respond("What are you doing?"),
            "I am doing dance: the current step is that I look right.");
  world->manager->RunUntilIdle();
  EXPECT_EQ(world->robot.CallCount("look(right)"), 1);
}

TEST(Demonstration, NaoLibraryAndDemoScriptGiveTheSameTranscript) {
  const std::string root = SELFASSESS_SOURCE_DIR;
  auto world = MakeWorldFromFile(root + "/nao/library/nao.yaml");
  ASSERT_TRUE(world);
  auto script = LoadChatScript(root + "/nao/demo.script");
  ASSERT_TRUE(script) << script.error().message;
  Conversation conversation(*world->manager, *world->assessment, "Tyler");
  ScriptPlayer player(conversation, *world->manager, &world->clock);
  auto transcript = player.Play(*script);
  ASSERT_TRUE(transcript) << transcript.error().message;
  ExpectTranscript(*transcript);
}

}  // namespace
}  // namespace selfassess
