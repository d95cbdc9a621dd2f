// The assessment questions beyond the paper's demonstration: how long, how sure,
// which step is most likely to fail, which of two is better, and the probability
// asked while the goal runs (in situ).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dialogue/parser.h"
#include "dialogue/conversation.h"
#include "tests/dialogue/dialogue_world.h"

namespace selfassess {
namespace {

using testing::HasSubstr;
using testing::MatchesRegex;
using testing_support::MakeWorld;

Term T(std::string_view text) { return *Term::Parse(text); }

TEST(AssessmentParser, NewQuestionsMapToTheirRequests) {
  auto world = MakeWorld();
  ASSERT_NE(world, nullptr);
  UtteranceParser parser(world->library);
  EXPECT_EQ(ToString(parser.Parse("How long will it take you to dance?")), "durationOf(dance)");
  EXPECT_EQ(ToString(parser.Parse("how much time do you need to raise your arms")),
            "durationOf(raise(arms))");
  EXPECT_EQ(ToString(parser.Parse("How sure are you that you can dance?")), "confidenceIn(dance)");
  EXPECT_EQ(ToString(parser.Parse("How confident are you that you can raise your arms?")),
            "confidenceIn(raise(arms))");
  EXPECT_EQ(ToString(parser.Parse("Which step of dance is most likely to fail?")),
            "weakestStepOf(dance)");
  EXPECT_EQ(ToString(parser.Parse("What is the weakest step of dance?")), "weakestStepOf(dance)");
  EXPECT_EQ(ToString(parser.Parse("Which is more likely to succeed, dance or look left?")),
            "compare(success,dance,look(left))");
  EXPECT_EQ(ToString(parser.Parse("Which is faster, raise your arms or look right?")),
            "compare(duration,raise(arms),look(right))");
  // The demonstration's questions are unchanged.
  EXPECT_EQ(ToString(parser.Parse("What is the current step of dance?")), "stepOf(current,dance)");
  EXPECT_EQ(ToString(parser.Parse("What is the probability that you can dance?")),
            "probabilityOf(dance)");
}

TEST(AssessmentDialogue, HowLongAnswersWithTheMedianAndALikelyRange) {
  auto world = MakeWorld();
  ASSERT_NE(world, nullptr);
  Conversation conversation(*world->manager, *world->assessment, "Tyler");
  // raise has duration_prior median 1 s, spread 0.3.
  std::string answer = conversation.Respond("How long will it take you to raise your arms?");
  EXPECT_THAT(answer, MatchesRegex("It will take me about 1 second, most likely between "
                                   "0\\.[0-9]+ and 1\\.[0-9] seconds\\."))
      << answer;
  EXPECT_EQ(conversation.Respond("How long will it take you to fly?"),
            "I do not know how to fly.");
}

TEST(AssessmentDialogue, HowSureStatesTheInterval) {
  auto world = MakeWorld();
  ASSERT_NE(world, nullptr);
  Conversation conversation(*world->manager, *world->assessment, "Tyler");
  EXPECT_EQ(conversation.Respond("How sure are you that you can dance?"),
            "I am 90% sure that the probability that I dance is between 0.63751 and 0.99954: "
            "my best estimate is 0.9, but I have no experience of it yet.");
}

TEST(AssessmentDialogue, TheWeakestStepComesFromExperience) {
  auto world = MakeWorld();
  ASSERT_NE(world, nullptr);
  for (int i = 0; i < 20; ++i) {
    Outcome outcome = i < 4 ? Outcome::kSuccess : Outcome::kFailure;
    ASSERT_TRUE(world->model.Record(
        Observation{*Signature::Parse("look(right)"), Context(), outcome, 0.5}));
    for (const char* good : {"look(left)", "look(forward)", "raise(arms)", "lower(arms)"}) {
      ASSERT_TRUE(world->model.Record(
          Observation{*Signature::Parse(good), Context(), Outcome::kSuccess, 0.5}));
    }
  }
  Conversation conversation(*world->manager, *world->assessment, "Tyler");
  std::string answer = conversation.Respond("Which step of dance is most likely to fail?");
  EXPECT_THAT(answer, MatchesRegex("The step of dance most likely to fail is that I look "
                                   "right: about [0-9]+% of my attempts would fail there\\..*"))
      << answer;
}

TEST(AssessmentDialogue, ComparisonsNameTheBetterAction) {
  auto world = MakeWorld();
  ASSERT_NE(world, nullptr);
  Conversation conversation(*world->manager, *world->assessment, "Tyler");
  EXPECT_THAT(conversation.Respond("Which is more likely to succeed, dance or look left?"),
              HasSubstr("I am more likely to succeed if I dance: 0.9 against 0.5"));
  std::string faster = conversation.Respond("Which is faster, dance or raise your arms?");
  EXPECT_THAT(faster, HasSubstr("It is faster if I raise my arms")) << faster;
  EXPECT_EQ(conversation.Respond("Which is faster, dance or fly?"), "I do not know how to fly.");
}

TEST(AssessmentDialogue, TheProbabilityWhileDancingIsInSituAndNeverFalls) {
  auto world = MakeWorld();
  ASSERT_NE(world, nullptr);
  Conversation conversation(*world->manager, *world->assessment, "Tyler");
  auto probability = [&]() {
    std::string answer = conversation.Respond("What is the probability that you can dance?");
    std::string number = answer.substr(answer.rfind(' ') + 1);
    number.pop_back();  // the full stop
    return std::stod(number);
  };
  EXPECT_DOUBLE_EQ(probability(), 0.9);
  ASSERT_EQ(conversation.Respond("Please dance."), "Okay.");
  ASSERT_TRUE(world->manager->Step());  // the dance starts: its baseline is frozen
  double previous = probability();
  EXPECT_NEAR(previous, 0.9, 1e-9) << "before the first step, in situ equals a priori";
  for (const char* step : {"raise(arms)", "lower(arms)", "look(left)", "look(right)"}) {
    ASSERT_TRUE(world->manager->RunUntilFinished(T(step)));
    double now = probability();
    EXPECT_GE(now, previous) << "after " << step;
    previous = now;
  }
  EXPECT_GT(previous, 0.9);
  std::string remaining = conversation.Respond("How long will it take you to dance?");
  EXPECT_THAT(remaining, HasSubstr("It will take me about")) << remaining;
  world->manager->RunUntilIdle();
  // A new attempt, a priori, after one success: the paper's 0.91667.
  EXPECT_NEAR(probability(), 5.5 / 6.0, 1e-5);
}

}  // namespace
}  // namespace selfassess
