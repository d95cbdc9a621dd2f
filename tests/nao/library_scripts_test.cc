// The Nao library's scripts beyond the dance (find_ball, kick_ball, greet_person,
// exercise, look_around) and its whole-body primitives: loaded through the
// ActionLibrary, each step as written (nested control steps included), and every
// primitive matched by the simulated body.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "model/action_library.h"
#include "nao/ground_truth.h"
#include "nao/motion.h"

namespace selfassess {
namespace {

const std::string kLibraryPath =
    std::string(SELFASSESS_SOURCE_DIR) + "/nao/library/nao.yaml";

class NaoScriptsTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto loaded = ActionLibrary::LoadFile(kLibraryPath);
    ASSERT_TRUE(loaded) << loaded.error().message;
    library_ = new ActionLibrary(std::move(*loaded));
  }
  static void TearDownTestSuite() {
    delete library_;
    library_ = nullptr;
  }

  // The script named `name` with no arguments; fails the test when absent.
  static const ActionScript& Script(const char* name) {
    const ActionScript* script = library_->FindByName(name, 0);
    EXPECT_NE(script, nullptr) << name;
    static const ActionScript kMissing;
    return script ? *script : kMissing;
  }

  static std::vector<std::string> Texts(const std::vector<Step>& steps) {
    std::vector<std::string> texts;
    for (const Step& step : steps) texts.push_back(step.ToString());
    return texts;
  }

  static const ActionLibrary* library_;
};

const ActionLibrary* NaoScriptsTest::library_ = nullptr;

TEST_F(NaoScriptsTest, FindBallTurnsAndLooksUntilDetected) {
  const ActionScript& script = Script("find_ball");
  EXPECT_FALSE(script.primitive);
  EXPECT_EQ(script.say, "find the ball");
  ASSERT_EQ(script.steps.size(), 1u);
  const Step& retry = script.steps[0];
  ASSERT_EQ(retry.kind, Step::Kind::kRetry);
  EXPECT_EQ(retry.attempts, 4);
  EXPECT_EQ(Texts(retry.body), (std::vector<std::string>{"turn(left)", "detect(ball)"}));
  EXPECT_EQ(JoinTerms(script.post, ", "), "detected(ball)");
  EXPECT_EQ(JoinTerms(script.operating, ", "), "standing(?actor)");
}

TEST_F(NaoScriptsTest, KickBallFindsApproachesAndRetriesTheKick) {
  const ActionScript& script = Script("kick_ball");
  EXPECT_EQ(script.say, "find and kick the ball");
  ASSERT_EQ(script.steps.size(), 3u);
  EXPECT_EQ(script.steps[0].kind, Step::Kind::kAction);
  EXPECT_EQ(script.steps[0].action.ToString(), "find_ball");  // a nested script
  EXPECT_EQ(script.steps[1].action.ToString(), "walk(closer)");
  const Step& retry = script.steps[2];
  ASSERT_EQ(retry.kind, Step::Kind::kRetry);
  EXPECT_EQ(retry.attempts, 2);
  EXPECT_EQ(Texts(retry.body), std::vector<std::string>{"kick(ball)"});
  EXPECT_EQ(JoinTerms(script.post, ", "), "kicked(ball)");
  EXPECT_EQ(script.steps[2].ToString(), "retry 2 [kick(ball)]");

  // The goal state kicked(ball) is this script's alone (the primitive kick only
  // strikes the ball), so a state goal selects the whole plan.
  const std::vector<ScriptMatch> matches =
      library_->FindByPostCondition(*Term::Parse("kicked(ball)"));
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].script->name, "kick_ball");
}

TEST_F(NaoScriptsTest, GreetPersonWalksCloserWhenFarThenWavesOrSpeaks) {
  const ActionScript& script = Script("greet_person");
  EXPECT_EQ(script.say, "greet the person");
  ASSERT_EQ(script.steps.size(), 4u);
  EXPECT_EQ(script.steps[0].ToString(), "detect(person)");

  const Step& branch = script.steps[1];
  ASSERT_EQ(branch.kind, Step::Kind::kIf);
  EXPECT_EQ(JoinTerms(branch.conditions, ", "), "far(person)");
  ASSERT_TRUE(branch.p);
  EXPECT_DOUBLE_EQ(*branch.p, 0.4);
  EXPECT_EQ(Texts(branch.then_steps), std::vector<std::string>{"walk(closer)"});
  EXPECT_TRUE(branch.else_steps.empty());

  const Step& choose = script.steps[2];
  ASSERT_EQ(choose.kind, Step::Kind::kChoose);
  EXPECT_EQ(choose.by, ChooseBy::kSuccess);
  ASSERT_EQ(choose.alternatives.size(), 2u);
  EXPECT_EQ(Texts(choose.alternatives[0]), std::vector<std::string>{"wave(rightarm)"});
  EXPECT_EQ(Texts(choose.alternatives[1]), std::vector<std::string>{"speak(greeting)"});

  EXPECT_EQ(script.steps[3].ToString(), "speak(name)");
  const std::vector<ScriptMatch> matches =
      library_->FindByPostCondition(*Term::Parse("greeted(person)"));
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].script->name, "greet_person");
}

TEST_F(NaoScriptsTest, ExerciseRepeatsArmRaisesThenStandsIfSitting) {
  const ActionScript& script = Script("exercise");
  ASSERT_EQ(script.steps.size(), 2u);
  const Step& repeat = script.steps[0];
  ASSERT_EQ(repeat.kind, Step::Kind::kRepeat);
  EXPECT_EQ(repeat.times, 3);
  EXPECT_EQ(Texts(repeat.body), (std::vector<std::string>{"raise(arms)", "lower(arms)"}));
  const Step& branch = script.steps[1];
  ASSERT_EQ(branch.kind, Step::Kind::kIf);
  EXPECT_FALSE(branch.p);  // decided by the beliefs
  EXPECT_EQ(JoinTerms(branch.conditions, ", "), "sitting(self)");
  EXPECT_EQ(Texts(branch.then_steps), std::vector<std::string>{"stand"});
  EXPECT_EQ(JoinTerms(script.pre, ", "), "down(arms)");
  EXPECT_EQ(script.steps[1].ToString(), "if sitting(self) then [stand]");
}

TEST_F(NaoScriptsTest, LookAroundChoosesTheQuickerWay) {
  const ActionScript& script = Script("look_around");
  ASSERT_EQ(script.steps.size(), 1u);
  const Step& choose = script.steps[0];
  ASSERT_EQ(choose.kind, Step::Kind::kChoose);
  EXPECT_EQ(choose.by, ChooseBy::kDuration);
  ASSERT_EQ(choose.alternatives.size(), 2u);
  EXPECT_EQ(Texts(choose.alternatives[0]),
            (std::vector<std::string>{"look(left)", "look(right)", "look(forward)"}));
  ASSERT_EQ(choose.alternatives[1].size(), 1u);
  const Step& repeat = choose.alternatives[1][0];  // a control step inside a choose
  ASSERT_EQ(repeat.kind, Step::Kind::kRepeat);
  EXPECT_EQ(repeat.times, 4);
  EXPECT_EQ(Texts(repeat.body), std::vector<std::string>{"turn(left)"});
  EXPECT_EQ(choose.ToString(),
            "choose by duration [look(left), look(right), look(forward)] | "
            "[repeat 4 [turn(left)]]");
}

// Together the scripts use every control step: if with and without p:, retry, choose
// by success and by duration, repeat.
TEST_F(NaoScriptsTest, TheScriptsUseEveryControlStep) {
  std::set<std::string> used;
  auto visit = [&used](auto&& self, const std::vector<Step>& steps) -> void {
    for (const Step& step : steps) {
      switch (step.kind) {
        case Step::Kind::kAction:
          break;
        case Step::Kind::kIf:
          used.insert(step.p ? "if p" : "if");
          self(self, step.then_steps);
          self(self, step.else_steps);
          break;
        case Step::Kind::kRetry:
          used.insert("retry");
          self(self, step.body);
          break;
        case Step::Kind::kRepeat:
          used.insert("repeat");
          self(self, step.body);
          break;
        case Step::Kind::kChoose:
          used.insert(std::string("choose ") + std::string(ToString(step.by)));
          for (const auto& alternative : step.alternatives) self(self, alternative);
          break;
      }
    }
  };
  for (const char* name :
       {"find_ball", "kick_ball", "greet_person", "exercise", "look_around"}) {
    visit(visit, Script(name).steps);
  }
  EXPECT_EQ(used, (std::set<std::string>{"if", "if p", "retry", "repeat",
                                         "choose success", "choose duration"}));
}

// Each whole-body primitive is in the library, with its say template and a duration
// prior whose median is within 5 % of the ground truth's kinematic median (the bound
// of NaoLibraryYaml.PrimitivesMatchTheSimulatedBody, which says why; these are within
// 0.13 %).
TEST_F(NaoScriptsTest, NewPrimitivesMatchTheSimulatedBody) {
  const GroundTruth truth{SimulatedNaoOptions{}};
  struct Case {
    const char* example;
    const char* say;
  };
  for (const Case& c :
       {Case{"turn(left)", "turn ?side"}, Case{"walk(closer)", "walk ?heading"},
        Case{"kick(ball)", "kick the ?object"}, Case{"wave(rightarm)", "wave my ?arm"},
        Case{"speak(greeting)", "say my ?utterance"}}) {
    auto match = library_->Find(*Term::Parse(c.example));
    ASSERT_TRUE(match) << c.example;
    const ActionScript& script = *match->script;
    EXPECT_TRUE(script.primitive) << c.example;
    EXPECT_EQ(script.say, c.say);
    ASSERT_TRUE(script.duration_prior) << c.example;
    const double median_s = script.duration_prior->median_s;
    const Signature signature = *Signature::Parse(c.example);
    EXPECT_NEAR(median_s, truth.MedianDurationS(signature, {}), 0.05 * median_s)
        << c.example;
    EXPECT_DOUBLE_EQ(script.duration_prior->spread, 0.3) << c.example;
  }
  // The argument types are closed: the loader refuses what the body refuses.
  for (const char* bad :
       {"turn(up)", "walk(backward)", "kick(person)", "wave(arms)", "speak(poem)"}) {
    EXPECT_FALSE(library_->Find(*Term::Parse(bad))) << bad;
  }
}

// Every primitive of the library, with every member of its argument's type, is one the
// simulated body runs; and every body primitive is in the library.
TEST_F(NaoScriptsTest, LibraryPrimitivesAndBodyPrimitivesAgree) {
  std::set<std::string> library_primitives;
  for (const ActionScript& script : library_->scripts()) {
    if (!script.primitive) continue;
    library_primitives.insert(script.name);
    ASSERT_LE(script.arity(), 1u) << script.name;
    if (script.arity() == 0) {
      EXPECT_TRUE(ParsePrimitive(*Signature::Parse(script.name))) << script.name;
      continue;
    }
    auto members = library_->types().find(script.args[0].type);
    ASSERT_NE(members, library_->types().end()) << script.name;
    for (const Term& member : members->second) {
      const std::string text = script.name + "(" + member.ToString() + ")";
      auto parsed = ParsePrimitive(*Signature::Parse(text));
      EXPECT_TRUE(parsed) << text << ": " << parsed.error().message;
    }
  }
  for (PrimitiveKind kind :
       {PrimitiveKind::kRaise, PrimitiveKind::kLower, PrimitiveKind::kLook,
        PrimitiveKind::kStand, PrimitiveKind::kSit, PrimitiveKind::kDetect,
        PrimitiveKind::kTurn, PrimitiveKind::kWalk, PrimitiveKind::kKick,
        PrimitiveKind::kWave, PrimitiveKind::kSpeak}) {
    EXPECT_TRUE(library_primitives.contains(std::string(ToString(kind))))
        << ToString(kind);
  }
}

// The paper's dance and its beliefs are untouched by the new actions.
TEST_F(NaoScriptsTest, TheDanceIsUnchanged) {
  const ActionScript& dance = Script("dance");
  EXPECT_EQ(
      Texts(dance.steps),
      (std::vector<std::string>{"raise(arms)", "lower(arms)", "look(left)", "look(right)",
                                "look(forward)", "raise(arms)", "lower(arms)"}));
  EXPECT_EQ(JoinTerms(dance.pre, ", "), "down(arms), looking(forward)");
  EXPECT_EQ(JoinTerms(dance.operating, ", "), "standing(?actor)");
  EXPECT_EQ(JoinTerms(dance.post, ", "), "danced(?actor)");
  ASSERT_TRUE(dance.prior);
  EXPECT_DOUBLE_EQ(dance.prior->mean, 0.9);
  EXPECT_DOUBLE_EQ(dance.prior->strength, 5.0);
  EXPECT_EQ(dance.say, "dance");
  EXPECT_EQ(library_->FindByPostCondition(*Term::Parse("danced(self)")).size(), 1u);
  EXPECT_EQ(library_->initial_facts().size(), 5u);
  EXPECT_EQ(library_->robot_name(), "Dempster");
}

}  // namespace
}  // namespace selfassess
