// Conversation: the answers of every request kind against the real GoalManager on a
// FakeRobot, before, while and after a goal runs; and fuzzing with random bytes, words
// and questions, checking every answer is one line and every question changes nothing.
#include "dialogue/conversation.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cstdint>
#include <random>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tests/dialogue/dialogue_world.h"

namespace selfassess {
namespace {

using testing_support::MakeWorld;
using testing_support::World;

class ConversationTest : public testing::Test {
 protected:
  void SetUp() override {
    world_ = MakeWorld();
    ASSERT_TRUE(world_);
    conversation_ = std::make_unique<Conversation>(*world_->manager, *world_->assessment, "Tyler");
  }
  std::string Say(std::string_view utterance) { return conversation_->Respond(utterance); }
  GoalManager& manager() { return *world_->manager; }
  void RunUntilFinished(const char* step) {
    auto done = manager().RunUntilFinished(*Term::Parse(step));
    ASSERT_TRUE(done) << done.error().message;
  }

  std::unique_ptr<World> world_;
  std::unique_ptr<Conversation> conversation_;
};

TEST_F(ConversationTest, GreetsTheSpeakerWhenAddressedByName) {
  EXPECT_EQ(Say("Hello Dempster."), "Hello Tyler.");
  EXPECT_EQ(Say("hi dempster"), "Hello Tyler.");
  EXPECT_EQ(Say("Hello."), "Hello Tyler.");
  EXPECT_EQ(Say("Hello Bob."), "I am Dempster, not Bob.");
  Conversation other(manager(), *world_->assessment, "Matthias");
  EXPECT_EQ(other.Respond("Hello Dempster."), "Hello Matthias.");
  EXPECT_EQ(other.speaker(), "Matthias");
}

TEST_F(ConversationTest, KnowHow) {
  EXPECT_EQ(Say("Do you know how to dance?"), "Yes.");
  EXPECT_EQ(Say("Can you raise your arms?"), "Yes.");
  EXPECT_EQ(Say("Do you know how to fly?"), "No, I do not know how to fly.");
  EXPECT_EQ(Say("Can you jump rope?"), "No, I do not know how to jump rope.");
  EXPECT_EQ(Say("Can you raise your legs?"), "No, I do not know how to raise my legs.");
  EXPECT_EQ(ToString(conversation_->last_request()), "knowHow(raise_my_legs)");
}

TEST_F(ConversationTest, DescribesScriptsAndPrimitives) {
  EXPECT_EQ(Say("Describe how to dance."),
            "To dance, I raise my arms, I lower my arms, I look left, I look right, I look "
            "forward, I raise my arms, and I lower my arms.");
  EXPECT_EQ(Say("How would you raise your arms?"),
            "To raise my arms, I just raise my arms: it is one of my basic actions.");
  EXPECT_EQ(Say("How do you fly?"), "I do not know how to fly.");
}

TEST_F(ConversationTest, ProbabilityAPriori) {
  EXPECT_EQ(Say("What is the probability that you can dance?"),
            "The probability that I dance is 0.9.");
  EXPECT_EQ(Say("How likely are you to raise your arms?"),
            "The probability that I raise my arms is 0.5.");
  EXPECT_EQ(Say("What is the probability that you can fly?"), "I do not know how to fly.");
  EXPECT_EQ(Say("What is the probability that you can raise?"),
            "Should I raise my arms or my head?");
}

// With the arms up the dance cannot start (pre-condition down(arms)): the answers say
// so instead of "0" and "nothing is left".
TEST_F(ConversationTest, AnActionWhoseConditionDoesNotHoldCannotBeDoneNow) {
  ASSERT_EQ(Say("Please raise your arms."), "Okay.");
  manager().RunUntilIdle();
  EXPECT_EQ(Say("What is the probability that you can dance?"),
            "I cannot dance now: down(arms) does not hold, so the probability is 0.");
  EXPECT_EQ(Say("How long will it take you to dance?"),
            "I cannot dance now: down(arms) does not hold.");
  EXPECT_EQ(Say("Can you dance?"), "Yes.") << "it still knows how";
}

TEST_F(ConversationTest, DoSubmitsAGoal) {
  EXPECT_EQ(Say("Please fly."), "I do not know how to fly.");
  EXPECT_TRUE(manager().ActiveGoals().empty());
  EXPECT_EQ(Say("Please dance."), "Okay.");
  ASSERT_EQ(manager().ActiveGoals().size(), 1u);
  EXPECT_EQ(manager().ActiveGoals()[0].target.ToString(), "dance");
  // Without a directive nothing runs and the clock does not move.
  EXPECT_TRUE(world_->robot.calls().empty());
  EXPECT_EQ(world_->clock.NowS(), 0.0);
  EXPECT_EQ(Say("Please raise."), "Should I raise my arms or my head?");
  EXPECT_EQ(manager().ActiveGoals().size(), 1u) << "nothing submitted for raise";
}

// Regression: an action named without its argument ("raise" -> raise(?part)) was
// described as "To raise my part, I just raise my part..." and submitted or assessed
// into an internal error ("goal 'raise(?part)' leaves arguments unbound"). Every request
// that needs the argument now asks for it, with the values of its type.
TEST_F(ConversationTest, AnActionNamedWithoutItsArgumentGetsAQuestionForIt) {
  const std::string question = "Should I raise my arms or my head?";
  EXPECT_EQ(Say("Please raise."), question);
  EXPECT_EQ(Say("Raise."), question);
  EXPECT_EQ(Say("Describe how to raise."), question);
  EXPECT_EQ(Say("What is the probability that you can raise?"), question);
  EXPECT_EQ(Say("How long will it take you to raise?"), question);
  EXPECT_EQ(Say("How sure are you that you can raise?"), question);
  EXPECT_EQ(Say("Which step of raise is most likely to fail?"), question);
  EXPECT_EQ(Say("Which is faster, dance or raise?"), question);
  EXPECT_EQ(Say("Please look."), "Should I look left, right, or forward?");
  EXPECT_TRUE(manager().ActiveGoals().empty());
  EXPECT_EQ(Say("Do you know how to raise?"), "Yes.");
  EXPECT_EQ(Say("Please raise your arms."), "Okay.");
}

TEST_F(ConversationTest, ControlWithNothingToControl) {
  EXPECT_EQ(Say("Pause."), "I am not doing anything right now.");
  EXPECT_EQ(Say("Resume."), "There is nothing to resume.");
  EXPECT_EQ(Say("Stop."), "I am not doing anything right now.");
  EXPECT_EQ(Say("What are you doing?"), "I am not doing anything right now.");
}

TEST_F(ConversationTest, ResumeWithNothingSuspendedWhileAGoalRuns) {
  ASSERT_EQ(Say("Please dance."), "Okay.");
  RunUntilFinished("raise(arms)");
  EXPECT_EQ(Say("Resume."), "There is nothing to resume.");
  EXPECT_EQ(Say("Pause."), "Okay.");
  EXPECT_EQ(Say("Pause."), "I have already paused dance.");
  EXPECT_EQ(Say("Continue."), "Okay.");
  EXPECT_EQ(Say("Resume."), "There is nothing to resume.");
}

TEST_F(ConversationTest, PausingAGoalThatHasNotStarted) {
  ASSERT_EQ(Say("Please dance."), "Okay.");
  EXPECT_EQ(Say("What are you doing?"), "I am about to dance.");
  EXPECT_EQ(Say("Wait."), "Okay.");
  manager().RunUntilIdle();
  EXPECT_TRUE(world_->robot.calls().empty());
  EXPECT_EQ(Say("Go on."), "Okay.");
  manager().RunUntilIdle();
  EXPECT_EQ(world_->robot.calls().size(), 7u);
}

TEST_F(ConversationTest, CancelEndsTheGoal) {
  ASSERT_EQ(Say("Please dance."), "Okay.");
  RunUntilFinished("look(left)");
  EXPECT_EQ(Say("Stop."), "Okay.");
  ASSERT_EQ(manager().PastGoals().size(), 1u);
  EXPECT_EQ(manager().PastGoals()[0].status, GoalStatus::kCanceled);
  EXPECT_EQ(Say("What is the current step of dance?"),
            "Dance has ended, so it has no current step.");
  EXPECT_EQ(Say("Cancel."), "I am not doing anything right now.");
}

// Regression: with more dances queued behind the paused one, the step questions about
// dance used to describe the newest queued dance ("I raise my arms").
TEST_F(ConversationTest, StepQueriesAboutAnActionDescribeTheGoalThatHasStarted) {
  for (int i = 0; i < 3; ++i) ASSERT_EQ(Say("Please dance."), "Okay.");
  RunUntilFinished("look(left)");
  ASSERT_EQ(Say("Pause."), "Okay.");
  EXPECT_EQ(Say("What are you doing?"),
            "I have paused dance: the current step is that I look right.");
  EXPECT_EQ(Say("What is the current step of dance?"),
            "The current step of dance is that I look right.");
  EXPECT_EQ(Say("What is the previous step of dance?"),
            "The previous step of dance is that I look left.");
}

// The dance library plus a second script, to have two goals at once.
std::string DanceAndExerciseLibrary() {
  return testing_support::DanceLibraryYaml() + R"yaml(  - name: exercise
    steps: [raise(arms), lower(arms), raise(arms), lower(arms)]
    say: exercise
)yaml";
}

// Regression: after "Pause.", "Please exercise." and "Resume.", the exercise went on to
// its end before the dance although "Resume." had answered "Okay.". At equal priority the
// resumed dance takes the robot back at the next step boundary.
TEST(ConversationResume, AResumedGoalGoesOnBeforeTheGoalThatRanDuringThePause) {
  auto world = testing_support::MakeWorld(DanceAndExerciseLibrary());
  ASSERT_TRUE(world);
  Conversation conversation(*world->manager, *world->assessment, "Tyler");
  ASSERT_EQ(conversation.Respond("Please dance."), "Okay.");
  ASSERT_TRUE(world->manager->RunUntilFinished(*Term::Parse("look(left)")));
  ASSERT_EQ(conversation.Respond("Pause."), "Okay.");
  ASSERT_EQ(conversation.Respond("Please exercise."), "Okay.");
  ASSERT_TRUE(world->manager->RunUntilFinished(*Term::Parse("raise(arms)")));
  EXPECT_EQ(conversation.Respond("What are you doing?"),
            "I am doing exercise: the current step is that I lower my arms.");
  EXPECT_EQ(conversation.Respond("Resume."), "Okay.");
  EXPECT_EQ(conversation.Respond("What are you doing?"),
            "I am doing dance: the current step is that I look right.");
  ASSERT_TRUE(world->manager->RunUntilFinished(*Term::Parse("look(right)")));
  EXPECT_EQ(world->robot.calls().size(), 5u) << "the dance went on first";
  world->manager->RunUntilIdle();
  for (const Goal& goal : world->manager->PastGoals()) {
    EXPECT_EQ(goal.status, GoalStatus::kSatisfied) << goal.target.ToString();
  }
  EXPECT_EQ(world->manager->PastGoals().size(), 2u);
}

TEST(ConversationResume, AResumedGoalBehindAMoreImportantOneSaysWhenItWillGoOn) {
  auto world = testing_support::MakeWorld(DanceAndExerciseLibrary());
  ASSERT_TRUE(world);
  Conversation conversation(*world->manager, *world->assessment, "Tyler");
  ASSERT_EQ(conversation.Respond("Please dance."), "Okay.");
  ASSERT_TRUE(world->manager->RunUntilFinished(*Term::Parse("look(left)")));
  ASSERT_EQ(conversation.Respond("Pause."), "Okay.");
  ASSERT_TRUE(world->manager->Submit(*Term::Parse("exercise"), /*priority=*/5));
  ASSERT_TRUE(world->manager->Step());
  EXPECT_EQ(conversation.Respond("Resume."),
            "Okay. I will continue to dance after I exercise.");
  EXPECT_EQ(conversation.Respond("What are you doing?"),
            "I am doing exercise: the current step is that I raise my arms.");
}

TEST_F(ConversationTest, StepQueriesBeforeAGoal) {
  EXPECT_EQ(Say("What is the current step of dance?"), "I have not been asked to dance.");
  EXPECT_EQ(Say("What is the next step of raise your arms?"),
            "I have not been asked to raise my arms.");
  EXPECT_EQ(Say("What is the current step of fly?"), "I have not been asked to fly.");
}

TEST_F(ConversationTest, StepQueriesOfAPendingGoal) {
  ASSERT_EQ(Say("Please dance."), "Okay.");
  EXPECT_EQ(Say("What is the current step of dance?"),
            "The current step of dance is that I raise my arms.");
  EXPECT_EQ(Say("What is the previous step of dance?"), "Dance has no previous step yet.");
  EXPECT_EQ(Say("What is the next step of dance?"),
            "The next step of dance is that I lower my arms.");
}

TEST_F(ConversationTest, StepQueriesWhileAGoalRuns) {
  ASSERT_EQ(Say("Please dance."), "Okay.");
  RunUntilFinished("look(left)");
  EXPECT_EQ(Say("What is the current step of dance?"),
            "The current step of dance is that I look right.");
  EXPECT_EQ(Say("What was the previous step of the dance?"),
            "The previous step of dance is that I look left.");
  EXPECT_EQ(Say("What is the next step of dance?"),
            "The next step of dance is that I look forward.");
  EXPECT_EQ(Say("What are you doing?"),
            "I am doing dance: the current step is that I look right.");
  EXPECT_EQ(Say("What did you just do?"), "The previous step of dance is that I look left.");
  EXPECT_EQ(Say("What will you do next?"), "The next step of dance is that I look forward.");
  // The last step: raise(arms) has finished twice.
  RunUntilFinished("raise(arms)");
  EXPECT_EQ(Say("What is the current step of dance?"),
            "The current step of dance is that I lower my arms.");
  EXPECT_EQ(Say("What is the next step of dance?"), "Dance has no next step.");
}

TEST_F(ConversationTest, StepQueriesAfterAGoal) {
  ASSERT_EQ(Say("Please dance."), "Okay.");
  manager().RunUntilIdle();
  EXPECT_EQ(Say("What is the current step of dance?"),
            "Dance has ended, so it has no current step.");
  EXPECT_EQ(Say("What is the previous step of dance?"),
            "The previous step of dance is that I lower my arms.");
  EXPECT_EQ(Say("What is the next step of dance?"), "Dance has ended, so it has no next step.");
  EXPECT_EQ(Say("What are you doing?"), "I am not doing anything right now.");
  // A posteriori: one success on Beta(4.5, 0.5).
  EXPECT_EQ(Say("What is the probability that you can dance?"),
            "The probability that I dance is 0.91667.");
}

TEST_F(ConversationTest, StepOfAPrimitiveGoal) {
  ASSERT_EQ(Say("Raise your arms."), "Okay.");
  EXPECT_EQ(Say("What is the current step of raise your arms?"),
            "The current step of raise my arms is that I raise my arms.");
  manager().RunUntilIdle();
  EXPECT_EQ(Say("What is the previous step of raise(arms)?"),
            "The previous step of raise my arms is that I raise my arms.");
}

TEST_F(ConversationTest, UnknownUtterances) {
  EXPECT_EQ(Say("What is the weather like?"), "Sorry, I did not understand that.");
  EXPECT_EQ(Say(""), "Sorry, I did not understand that.");
  EXPECT_EQ(conversation_->last_request().kind, Request::Kind::kUnknown);
}

constexpr std::string_view kControlLibrary = R"yaml(
robot: {name: Dempster}
beliefs: [closed(door)]
actions:
  - name: coffee
    args: []
    prior: {mean: 0.8, strength: 4}
    steps:
      - look(left)
      - if: [blocked(door)]
        then: [push(door)]
        else: [open(door)]
      - retry: grasp(cup)
        attempts: 3
      - choose:
          - [open(door), walk(through)]
          - [break(door), walk(through)]
      - repeat: step(forward)
        times: 4
      - if: [thirsty(?actor)]
        then: [drink(coffee)]
    say: get coffee
  - {name: look, args: [?dir], primitive: true, say: look ?dir}
  - {name: push, args: [?x], primitive: true, say: push the ?x}
  - {name: open, args: [?x], primitive: true, say: open the ?x}
  - {name: break, args: [?x], primitive: true, say: break the ?x}
  - {name: grasp, args: [?x], primitive: true, say: grasp the ?x}
  - {name: walk, args: [?dir], primitive: true, say: walk ?dir}
  - {name: step, args: [?dir], primitive: true, say: step ?dir}
  - {name: drink, args: [?x], primitive: true, say: drink ?x}
)yaml";

TEST(ConversationControlSteps, DescribesControlStepsInWords) {
  auto world = MakeWorld(kControlLibrary, "control.yaml");
  ASSERT_TRUE(world);
  Conversation conversation(*world->manager, *world->assessment);
  EXPECT_EQ(conversation.Respond("Describe how to get coffee."),
            "To get coffee, I look left, if blocked(door), I push the door, otherwise I open "
            "the door, I grasp the cup (trying up to 3 times), either I open the door and I "
            "walk through or I break the door and I walk through, I step forward 4 times, "
            "and if thirsty(self), I drink coffee.");
  // A control step as the current step of a running goal.
  ASSERT_EQ(conversation.Respond("Please get coffee."), "Okay.");
  ASSERT_TRUE(world->manager->RunUntilFinished(*Term::Parse("look(left)")));
  EXPECT_EQ(conversation.Respond("What is the current step of get coffee?"),
            "The current step of get coffee is that if blocked(door), I push the door, "
            "otherwise I open the door.");
  EXPECT_EQ(conversation.Respond("What is the next step of get coffee?"),
            "The next step of get coffee is that I grasp the cup (trying up to 3 times).");
}

// What a question must leave as it found it: the goals (ids and statuses, active and
// past), the beliefs, and the performance model.
struct ObservableState {
  std::vector<std::pair<GoalId, GoalStatus>> active_goals;
  std::vector<std::pair<GoalId, GoalStatus>> past_goals;
  std::vector<Term> facts;
  std::uint64_t model_version = 0;
  std::size_t model_size = 0;
  friend bool operator==(const ObservableState&, const ObservableState&) = default;
};

ObservableState StateOf(const World& world) {
  ObservableState state;
  for (const Goal& goal : world.manager->ActiveGoals())
    state.active_goals.emplace_back(goal.id, goal.status);
  for (const Goal& goal : world.manager->PastGoals())
    state.past_goals.emplace_back(goal.id, goal.status);
  state.facts = world.manager->Beliefs().facts();
  state.model_version = world.model.version();
  state.model_size = world.model.size();
  return state;
}

// The request kinds that only ask: answering them must change nothing.
bool IsQuestion(Request::Kind kind) {
  switch (kind) {
    case Request::Kind::kGreet:
    case Request::Kind::kKnowHow:
    case Request::Kind::kDescribe:
    case Request::Kind::kProbability:
    case Request::Kind::kStepOf:
    case Request::Kind::kDuration:
    case Request::Kind::kConfidence:
    case Request::Kind::kWeakestStep:
    case Request::Kind::kCompare:
    case Request::Kind::kUnknown:
      return true;
    case Request::Kind::kDo:
    case Request::Kind::kSuspend:
    case Request::Kind::kResume:
    case Request::Kind::kCancel:
      return false;
  }
  return false;
}

// The lower-cased words (runs of letters) of `text`.
std::set<std::string> WordsOf(std::string_view text) {
  std::set<std::string> words;
  std::string word;
  for (char c : text) {
    if (std::isalpha(static_cast<unsigned char>(c))) {
      word.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    } else if (!word.empty()) {
      words.insert(std::exchange(word, {}));
    }
  }
  if (!word.empty()) words.insert(word);
  return words;
}

// Responds to `utterance` and checks the answer is one non-empty line, with no NaN or
// infinity printed as a number (a word "nan" or "inf" may only be the utterance's own,
// echoed back as an unknown action), and, when the utterance was a question, that the
// answer changed nothing.
void ExpectWellFormedAnswer(Conversation& conversation, const World& world,
                            const std::string& utterance) {
  const ObservableState before = StateOf(world);
  const std::string answer = conversation.Respond(utterance);
  // Print only the start of the long inputs.
  const std::string shown = utterance.substr(0, 80);
  EXPECT_FALSE(answer.empty()) << shown;
  EXPECT_EQ(answer.find('\n'), std::string::npos) << shown << " -> " << answer;
  EXPECT_EQ(answer.rfind("Sorry, something went wrong", 0), std::string::npos) << shown;
  const std::set<std::string> said = WordsOf(utterance);
  for (const std::string& word : WordsOf(answer)) {
    if (word != "nan" && word != "inf" && word != "infinity") continue;
    EXPECT_TRUE(said.contains(word)) << shown << " -> " << answer;
  }
  const Request::Kind kind = conversation.last_request().kind;
  if (IsQuestion(kind)) {
    EXPECT_TRUE(StateOf(world) == before)
        << "a " << ToString(kind) << " question changed the state: " << shown;
  }
}

TEST(ConversationFuzz, AnswersAreOneLineAndQuestionsChangeNothing) {
  auto world = MakeWorld();
  ASSERT_TRUE(world);
  Conversation conversation(*world->manager, *world->assessment);
  ASSERT_EQ(conversation.Respond("Please dance."), "Okay.");
  ASSERT_TRUE(world->manager->RunUntilFinished(*Term::Parse("look(left)")));
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> length(0, 120);
  const std::string alphabet = "abcdefghijklmnopqrstuvwxyz ?.,!()'\"?-_0123456789";
  std::uniform_int_distribution<std::size_t> letter(0, alphabet.size() - 1);
  const std::vector<std::string> fragments = {
      "what", "is", "the", "current", "step", "of", "dance", "please", "can", "you",
      "how", "likely", "are", "to", "raise", "your", "arms", "hello", "dempster",
      "pause", "resume", "stop", "probability", "that", "describe", "look", "left",
      "(", ")", "?", "raise(", "my", "myself", "next", "previous", "doing"};
  std::uniform_int_distribution<std::size_t> fragment(0, fragments.size() - 1);
  for (int i = 0; i < 3000; ++i) {
    std::string utterance;
    const int n = length(rng);
    for (int j = 0; j < n; ++j) {
      switch (i % 3) {
        case 0: utterance.push_back(static_cast<char>(byte(rng))); break;
        case 1: utterance.push_back(alphabet[letter(rng)]); break;
        default: utterance += fragments[fragment(rng)] + " "; break;
      }
    }
    ExpectWellFormedAnswer(conversation, *world, utterance);
  }
  // Random bytes and words seldom make a question of self-assessment: the questions'
  // openings followed by random fragments, so that every kind is asked with odd
  // actions (fixed seed of its own, so the loop above draws as it always did).
  const std::vector<std::pair<std::string, std::string>> questions = {
      {"what is the probability that you can", ""},
      {"how likely are you to", ""},
      {"how long will it take you to", ""},
      {"how sure are you that you can", ""},
      {"which step of", " is most likely to fail"},
      {"what is the current step of", ""},
      {"what is the next step of", ""},
      {"what is the previous step of", ""},
      {"which is more likely to succeed,", ""},
      {"which is faster,", ""},
      {"describe how to", ""},
      {"do you know how to", ""},
      {"hello", ""}};
  // Asked while a goal runs: the loop above stopped the first dance looking left, so
  // the robot looks forward (the dance's pre-condition) and dances again.
  ASSERT_EQ(conversation.Respond("Please look forward."), "Okay.");
  world->manager->RunUntilIdle();
  ASSERT_EQ(conversation.Respond("Please dance."), "Okay.");
  ASSERT_TRUE(world->manager->RunUntilFinished(*Term::Parse("look(left)")));
  ASSERT_TRUE(world->manager->CurrentGoal());
  std::mt19937 question_rng(20240612);
  std::uniform_int_distribution<std::size_t> question(0, questions.size() - 1);
  std::uniform_int_distribution<int> words(0, 6);
  for (int i = 0; i < 1500; ++i) {
    const auto& [opening, ending] = questions[question(question_rng)];
    std::string utterance = opening;
    const int n = words(question_rng);
    for (int j = 0; j < n; ++j) utterance += " " + fragments[fragment(question_rng)];
    if (i % 2 == 0) utterance += " or " + fragments[fragment(question_rng)];
    utterance += ending + "?";
    ExpectWellFormedAnswer(conversation, *world, utterance);
  }
  const std::vector<std::string> long_inputs = {
      std::string(200000, 'a'),
      std::string(100000, '('),
      std::string(100000, ')'),
      [] {
        std::string nested;
        for (int k = 0; k < 20000; ++k) nested += "raise(";
        return nested;
      }(),
      [] {
        std::string words = "can you ";
        for (int k = 0; k < 20000; ++k) words += "raise my arms ";
        return words;
      }(),
      std::string("Describe how to ") + std::string(50000, '?'),
      std::string("What is the current step of ") + std::string(50000, 'x') + "?",
      std::string(1000, '\0'),
      [] {
        std::string articles = "can you ";
        for (int k = 0; k < 50000; ++k) articles += "the ";
        return articles + "dance";
      }(),
      [] {
        std::string fillers;
        for (int k = 0; k < 50000; ++k) fillers += "okay dempster ";
        return fillers + "dance";
      }(),
  };
  for (const std::string& input : long_inputs) {
    ExpectWellFormedAnswer(conversation, *world, input);
  }
  // The conversation still works afterwards.
  EXPECT_EQ(conversation.Respond("Hello Dempster."), "Hello Tyler.");
  EXPECT_EQ(conversation.Respond("Do you know how to dance?"), "Yes.");
}

}  // namespace
}  // namespace selfassess
