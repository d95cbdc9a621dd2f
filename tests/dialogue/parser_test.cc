// UtteranceParser: every form and its variants (case, punctuation, spaces), action
// phrases matched through say templates, written terms and names, unknown actions.
#include "dialogue/parser.h"

#include <gtest/gtest.h>

#include <string>

#include "dialogue/request.h"
#include "model/action_library.h"
#include "tests/dialogue/dialogue_world.h"

namespace selfassess {
namespace {

class ParserTest : public testing::Test {
 protected:
  void SetUp() override {
    auto library = ActionLibrary::LoadString(testing_support::DanceLibraryYaml(), "dance.yaml");
    ASSERT_TRUE(library) << library.error().message;
    library_ = std::move(*library);
    parser_ = std::make_unique<UtteranceParser>(library_);
  }
  // The request in predicate form, e.g. "knowHow(dance)".
  std::string P(std::string_view utterance) const { return ToString(parser_->Parse(utterance)); }

  ActionLibrary library_;
  std::unique_ptr<UtteranceParser> parser_;
};

TEST_F(ParserTest, Greetings) {
  EXPECT_EQ(P("Hello Dempster."), "greet(Dempster)");
  EXPECT_EQ(P("Hi Dempster"), "greet(Dempster)");
  EXPECT_EQ(P("Hello."), "greet");
  EXPECT_EQ(P("hey there"), "greet");
  EXPECT_EQ(P("Good morning, Dempster!"), "greet(Dempster)");
  EXPECT_EQ(P("  hello    DEMPSTER !! "), "greet(DEMPSTER)");
  EXPECT_EQ(P("Hello Bob."), "greet(Bob)");
  EXPECT_EQ(P("Dempster?"), "greet(Dempster)");
  EXPECT_EQ(parser_->Parse("Hello Dempster.").name, "Dempster");
}

TEST_F(ParserTest, AGreetingFollowedByARequestIsThatRequest) {
  EXPECT_EQ(P("Hi, can you dance?"), "knowHow(dance)");
  EXPECT_EQ(P("Hello Dempster, please dance."), "do(dance)");
}

TEST_F(ParserTest, KnowHow) {
  EXPECT_EQ(P("Do you know how to dance?"), "knowHow(dance)");
  EXPECT_EQ(P("Can you dance?"), "knowHow(dance)");
  EXPECT_EQ(P("Could you dance?"), "knowHow(dance)");
  EXPECT_EQ(P("Are you able to look left?"), "knowHow(look(left))");
  EXPECT_EQ(P("Would you be able to dance?"), "knowHow(dance)");
  EXPECT_EQ(P("Is it possible for you to dance?"), "knowHow(dance)");
  EXPECT_EQ(P("Do you know how dance"), "knowHow(dance)");
}

TEST_F(ParserTest, SecondPersonBecomesFirst) {
  Request request = parser_->Parse("Do you know how to raise your arms?");
  EXPECT_EQ(ToString(request), "knowHow(raise(arms))");
  EXPECT_EQ(request.phrase, "raise my arms");
  EXPECT_EQ(P("Can you lower your head?"), "knowHow(lower(head))");
}

TEST_F(ParserTest, Describe) {
  EXPECT_EQ(P("Describe how to dance."), "describe(how(dance))");
  EXPECT_EQ(P("How would you dance?"), "describe(how(dance))");
  EXPECT_EQ(P("How do you dance?"), "describe(how(dance))");
  EXPECT_EQ(P("How will you dance?"), "describe(how(dance))");
  EXPECT_EQ(P("Can you tell me how to dance?"), "describe(how(dance))");
  EXPECT_EQ(P("Tell me how you would dance."), "describe(how(dance))");
  EXPECT_EQ(P("Explain how you would raise your arms."), "describe(how(raise(arms)))");
  EXPECT_EQ(P("Describe how you dance"), "describe(how(dance))");
  EXPECT_EQ(P("Please describe how to dance."), "describe(how(dance))");
  EXPECT_EQ(P("Describe dance."), "describe(how(dance))");
}

TEST_F(ParserTest, Probability) {
  EXPECT_EQ(P("What is the probability that you can dance?"), "probabilityOf(dance)");
  EXPECT_EQ(P("What is the probability that you dance?"), "probabilityOf(dance)");
  EXPECT_EQ(P("How likely are you to dance?"), "probabilityOf(dance)");
  EXPECT_EQ(P("What's the probability that you will dance?"), "probabilityOf(dance)");
  EXPECT_EQ(P("What are the chances you can raise your arms?"), "probabilityOf(raise(arms))");
  EXPECT_EQ(P("How likely is it that you can look left?"), "probabilityOf(look(left))");
  EXPECT_EQ(P("How likely is it for you to dance?"), "probabilityOf(dance)");
  EXPECT_EQ(P("What is the probability for you to dance?"), "probabilityOf(dance)");
  EXPECT_EQ(P("what is the likelihood that you are able to dance"), "probabilityOf(dance)");
  EXPECT_EQ(P("What is the probability that you can fly?"), "probabilityOf(fly)");
  EXPECT_EQ(P("What is the probability?"), "unknown");
}

TEST_F(ParserTest, Do) {
  EXPECT_EQ(P("Please dance."), "do(dance)");
  EXPECT_EQ(P("Dance."), "do(dance)");
  EXPECT_EQ(P("dance"), "do(dance)");
  EXPECT_EQ(P("Dance, please!"), "do(dance)");
  EXPECT_EQ(P("Can you please dance?"), "do(dance)");
  EXPECT_EQ(P("Could you please dance?"), "do(dance)");
  EXPECT_EQ(P("Would you look right?"), "do(look(right))");
  EXPECT_EQ(P("Raise your arms."), "do(raise(arms))");
  EXPECT_EQ(P("Dempster, dance."), "do(dance)");
  EXPECT_EQ(P("Dance, Dempster."), "do(dance)");
  EXPECT_EQ(P("Okay, now dance."), "do(dance)");
  EXPECT_EQ(P("Dance for me now."), "do(dance)");
  EXPECT_EQ(P("I want you to look left."), "do(look(left))");
  EXPECT_EQ(P("Go ahead and dance."), "do(dance)");
  EXPECT_EQ(P("Please fly."), "do(fly)");
}

TEST_F(ParserTest, AnUnknownBarePhraseIsNotAnOrder) {
  EXPECT_EQ(P("Fly."), "unknown");
  EXPECT_EQ(P("What is the weather like?"), "unknown");
  EXPECT_EQ(P("Please."), "unknown");
  EXPECT_EQ(P(""), "unknown");
  EXPECT_EQ(P("  ?!., "), "unknown");
}

TEST_F(ParserTest, SuspendResumeCancel) {
  for (const char* text : {"Pause.", "Wait.", "Hold on.", "pause", "Please pause.",
                           "Hold on a second!", "Wait a moment.", "Stop for a moment.",
                           "PAUSE!!", "Hang on."}) {
    EXPECT_EQ(P(text), "suspend") << text;
  }
  for (const char* text : {"Resume.", "Continue.", "Go on.", "Please continue", "Carry on.",
                           "Keep going!", "Go ahead.", "resume the dance"}) {
    EXPECT_EQ(P(text), "resume") << text;
  }
  for (const char* text : {"Stop.", "Cancel.", "Abort.", "Stop that!", "Cancel the dance.",
                           "Never mind.", "Dempster, stop!"}) {
    EXPECT_EQ(P(text), "cancel") << text;
  }
}

TEST_F(ParserTest, StepOf) {
  EXPECT_EQ(P("What is the current step of dance?"), "stepOf(current,dance)");
  EXPECT_EQ(P("What is the previous step of dance?"), "stepOf(previous,dance)");
  EXPECT_EQ(P("What is the next step of dance?"), "stepOf(next,dance)");
  EXPECT_EQ(P("What was the previous step of the dance?"), "stepOf(previous,dance)");
  EXPECT_EQ(P("What will be the next step of dance?"), "stepOf(next,dance)");
  EXPECT_EQ(P("What's the current step in dance?"), "stepOf(current,dance)");
  EXPECT_EQ(P("What is your current step of raise your arms?"),
            "stepOf(current,raise(arms))");
  EXPECT_EQ(P("What is the current step of fly?"), "stepOf(current,fly)");
  Request request = parser_->Parse("What is the next step of dance?");
  EXPECT_EQ(request.location, StepLocation::kNext);
  EXPECT_EQ(request.phrase, "dance");
  EXPECT_FALSE(request.about_current_goal());
}

TEST_F(ParserTest, StepOfTheCurrentGoal) {
  EXPECT_EQ(P("What are you doing?"), "stepOf(current,?goal)");
  EXPECT_EQ(P("What are you doing right now?"), "stepOf(current,?goal)");
  EXPECT_EQ(P("What is your current step?"), "stepOf(current,?goal)");
  EXPECT_EQ(P("What step are you on?"), "stepOf(current,?goal)");
  EXPECT_EQ(P("What is the next step?"), "stepOf(next,?goal)");
  EXPECT_EQ(P("What did you just do?"), "stepOf(previous,?goal)");
  EXPECT_EQ(P("What will you do next?"), "stepOf(next,?goal)");
  EXPECT_TRUE(parser_->Parse("What are you doing?").about_current_goal());
}

TEST_F(ParserTest, ToleratesCasePunctuationAndSpaces) {
  EXPECT_EQ(P("   DO you KNOW how to DANCE???  "), "knowHow(dance)");
  EXPECT_EQ(P("what is the probability, that you can dance ?"), "probabilityOf(dance)");
  EXPECT_EQ(P("Describe how to dance . "), "describe(how(dance))");
  EXPECT_EQ(P("please,dance!"), "do(dance)");
  EXPECT_EQ(P("What\tis the\ncurrent step of dance"), "stepOf(current,dance)");
  EXPECT_EQ(P("What\xE2\x80\x99s the current step of dance?"), "stepOf(current,dance)");
  EXPECT_EQ(P("Raise YOUR Arms."), "do(raise(arms))");
}

TEST_F(ParserTest, OverlongUtterancesAreNotUnderstood) {
  std::string many = "please";
  for (std::size_t i = 0; i < UtteranceParser::kMaxWords; ++i) many += " the";
  EXPECT_EQ(P(many + " dance"), "unknown");
  EXPECT_EQ(P("please the the the dance"), "do(dance)");
}

TEST_F(ParserTest, ActionsWrittenAsTermsOrByName) {
  EXPECT_EQ(P("Do you know how to raise(arms)?"), "knowHow(raise(arms))");
  EXPECT_EQ(parser_->Parse("Do you know how to raise(arms)?").phrase, "raise my arms");
  EXPECT_EQ(P("Please look( left )."), "do(look(left))");
  EXPECT_EQ(P("raise arms"), "do(raise(arms))");
  EXPECT_EQ(P("Can you raise head?"), "knowHow(raise(head))");
  EXPECT_EQ(P("Do you know how to raise?"), "knowHow(raise(?part))");
  EXPECT_EQ(P("Can you fly(high)?"), "knowHow(fly(high))");
}

TEST_F(ParserTest, UnknownPhrasesBecomeConstants) {
  Request fly = parser_->Parse("Do you know how to fly?");
  EXPECT_EQ(ToString(fly), "knowHow(fly)");
  EXPECT_EQ(fly.phrase, "fly");
  Request rope = parser_->Parse("Can you jump rope?");
  EXPECT_EQ(ToString(rope), "knowHow(jump_rope)");
  EXPECT_EQ(rope.phrase, "jump rope");
  // Typed arguments: legs is no bodypart and up no direction here.
  Request legs = parser_->Parse("Can you raise your legs?");
  EXPECT_EQ(ToString(legs), "knowHow(raise_my_legs)");
  EXPECT_EQ(legs.phrase, "raise my legs");
  EXPECT_EQ(P("Can you look up?"), "knowHow(look_up)");
  EXPECT_EQ(P("Can you do 3 flips?"), "knowHow(do_3_flips)");
  EXPECT_EQ(P("Can you 3d print?"), "knowHow(action_3d_print)");
}

TEST(ParserTemplates, TypedArgumentsFallBackToOtherTemplatesAndActorReadsMyself) {
  auto library = ActionLibrary::LoadString(R"yaml(
robot: {name: R2 D2}
types:
  direction: [left, right]
  object: [ball, cup]
actions:
  - name: look
    args: [?dir:direction]
    primitive: true
    say: look ?dir
  - name: watch
    args: [?thing:object]
    primitive: true
    say: look ?thing
  - name: introduce
    args: []
    primitive: true
    say: introduce ?actor
  - name: fetch
    args: [?thing:object, ?dir:direction]
    primitive: true
    say: fetch the ?thing from the ?dir
)yaml",
                                           "typed.yaml");
  ASSERT_TRUE(library) << library.error().message;
  UtteranceParser parser(*library);
  EXPECT_EQ(ToString(parser.Parse("Look left.")), "do(look(left))");
  EXPECT_EQ(ToString(parser.Parse("Look ball.")), "do(watch(ball))");
  EXPECT_EQ(ToString(parser.Parse("Look person.")), "unknown");
  EXPECT_EQ(ToString(parser.Parse("Can you introduce yourself?")), "knowHow(introduce)");
  EXPECT_EQ(ToString(parser.Parse("Please fetch the cup from the right.")),
            "do(fetch(cup,right))");
  // A robot name of two words, as a greeting and as a vocative.
  EXPECT_EQ(ToString(parser.Parse("Hello R2 D2!")), "greet(R2 D2)");
  EXPECT_EQ(ToString(parser.Parse("R2 D2, look left.")), "do(look(left))");
}

TEST(RequestKind, RoundTripsThroughStrings) {
  for (Request::Kind kind :
       {Request::Kind::kGreet, Request::Kind::kKnowHow, Request::Kind::kDescribe,
        Request::Kind::kProbability, Request::Kind::kDo, Request::Kind::kSuspend,
        Request::Kind::kResume, Request::Kind::kCancel, Request::Kind::kStepOf,
        Request::Kind::kUnknown}) {
    auto parsed = ParseRequestKind(ToString(kind));
    ASSERT_TRUE(parsed) << ToString(kind);
    EXPECT_EQ(*parsed, kind);
  }
  EXPECT_FALSE(ParseRequestKind("dance"));
}

TEST(RequestToString, PrintsPredicateForms) {
  Request request;
  request.kind = Request::Kind::kStepOf;
  request.location = StepLocation::kPrevious;
  request.action = *Term::Parse("dance");
  request.phrase = "dance";
  EXPECT_EQ(ToString(request), "stepOf(previous,dance)");
  request.kind = Request::Kind::kDescribe;
  EXPECT_EQ(ToString(request), "describe(how(dance))");
  request.kind = Request::Kind::kSuspend;
  EXPECT_EQ(ToString(request), "suspend");
  request.kind = Request::Kind::kGreet;
  request.name = "Dempster";
  EXPECT_EQ(ToString(request), "greet(Dempster)");
}

}  // namespace
}  // namespace selfassess
