// FormatNumber, say templates, English list joins, word splitting and DescribeHow.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dialogue/description.h"
#include "dialogue/conversation.h"
#include "dialogue/say.h"
#include "dialogue/words.h"
#include "model/number_format.h"
#include "tests/dialogue/dialogue_world.h"

namespace selfassess {
namespace {

TEST(FormatNumber, FiveSignificantDigitsNeverExponent) {
  EXPECT_EQ(FormatNumber(0.9), "0.9");
  EXPECT_EQ(FormatNumber(5.5 / 6.0), "0.91667");
  EXPECT_EQ(FormatNumber(0.5), "0.5");
  EXPECT_EQ(FormatNumber(1.0), "1");
  EXPECT_EQ(FormatNumber(0.0), "0");
  EXPECT_EQ(FormatNumber(-0.0), "0");
  EXPECT_EQ(FormatNumber(0.123456), "0.12346");
  EXPECT_EQ(FormatNumber(0.999996), "1");
  EXPECT_EQ(FormatNumber(0.0000123456), "0.000012346");
  EXPECT_EQ(FormatNumber(1e-7), "0.0000001");
  EXPECT_EQ(FormatNumber(123456.7), "123457");
  EXPECT_EQ(FormatNumber(12.5), "12.5");
  EXPECT_EQ(FormatNumber(-0.25), "-0.25");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::denorm_min()).find('e'), std::string::npos);
}

TEST(FillSay, FillsArgumentsAndActorReadsMyself) {
  Bindings bindings{{"part", Term::Constant("arms")}, {"actor", Term::Constant("self")}};
  EXPECT_EQ(FillSay("raise my ?part", bindings), "raise my arms");
  EXPECT_EQ(FillSay("introduce ?actor", bindings), "introduce myself");
  EXPECT_EQ(FillSay("introduce ?actor", {}), "introduce myself");
  EXPECT_EQ(FillSay("raise my ?part", {}), "raise my part");
  EXPECT_EQ(FillSay("wait ?s seconds", {{"s", Term::Number(2.5)}}), "wait 2.5 seconds");
  EXPECT_EQ(FillSay("go to the ?place.", {{"place", Term::Constant("break_room")}}),
            "go to the break room.");
  EXPECT_EQ(FillSay("say ?text", {{"text", Term::String("hi there")}}), "say hi there");
  EXPECT_EQ(FillSay("what? ?", {}), "what? ?");
}

TEST(TermWords, ReadsTermsAsWords) {
  EXPECT_EQ(TermWords(*Term::Parse("jump_rope")), "jump rope");
  EXPECT_EQ(TermWords(*Term::Parse("wave(hand)")), "wave hand");
  EXPECT_EQ(TermWords(*Term::Parse("at(cup,table)")), "at cup table");
  EXPECT_EQ(TermWords(*Term::Parse("?x")), "x");
}

TEST(JoinClauses, EnglishLists) {
  EXPECT_EQ(JoinClauses({}), "");
  EXPECT_EQ(JoinClauses({"I A"}), "I A");
  EXPECT_EQ(JoinClauses({"I A", "I B"}), "I A and I B");
  EXPECT_EQ(JoinClauses({"I A", "I B", "I C"}), "I A, I B, and I C");
  EXPECT_EQ(JoinAlternatives({"I A"}), "I A");
  EXPECT_EQ(JoinAlternatives({"I A", "I B"}), "either I A or I B");
  EXPECT_EQ(JoinAlternatives({"I A", "I B", "I C"}), "either I A, I B, or I C");
  EXPECT_EQ(JoinChoices({}), "");
  EXPECT_EQ(JoinChoices({"a"}), "a");
  EXPECT_EQ(JoinChoices({"a", "b"}), "a or b");
  EXPECT_EQ(JoinChoices({"a", "b", "c"}), "a, b, or c");
}

TEST(AskForMissingArgument, ListsTheValuesOfTheArgumentsType) {
  constexpr std::string_view kYaml = R"yaml(robot:
  name: Dempster
types:
  bodypart: [arms, leftarm, rightarm]
  colour: [red]
  surface: []
actions:
  - name: raise
    args: [?part:bodypart]
    primitive: true
    say: raise my ?part
  - name: paint
    args: [?thing:surface, ?shade:colour]
    primitive: true
    say: paint the ?thing ?shade
  - name: hold_up
    args: [?part:bodypart]
    primitive: true
)yaml";
  auto library = ActionLibrary::LoadString(kYaml, "ask.yaml");
  ASSERT_TRUE(library) << library.error().message;
  auto ask = [&](std::string_view action) {
    return AskForMissingArgument(*library, *Term::Parse(action));
  };
  EXPECT_EQ(ask("raise(?part)"), "Should I raise my arms, my leftarm, or my rightarm?");
  EXPECT_EQ(ask("raise(arms)"), std::nullopt) << "nothing is missing";
  EXPECT_EQ(ask("fly(?x)"), std::nullopt) << "not an action of the library";
  EXPECT_EQ(ask("hold_up(?part)"), "Should I hold up arms, leftarm, or rightarm?")
      << "a template without the argument: the script's name and arguments";
  EXPECT_EQ(ask("paint(?thing, red)"), "To paint, I need to know which thing you mean.")
      << "an open type has no values to list";
  EXPECT_EQ(ask("paint(wall, ?shade)"), "Should I paint the wall red?");
}

TEST(SplitWords, StripsPunctuationButKeepsWrittenTerms) {
  auto words = SplitWords("  Hello,   Dempster!! raise( arms ). \"quoted\" what's  ");
  ASSERT_EQ(words.size(), 5u);
  EXPECT_EQ(words[0].text, "Hello");
  EXPECT_EQ(words[0].lower, "hello");
  EXPECT_EQ(words[1].text, "Dempster");
  EXPECT_EQ(words[2].text, "raise( arms )");
  EXPECT_EQ(words[3].text, "quoted");
  EXPECT_EQ(words[4].text, "what's");
  EXPECT_TRUE(SplitWords("").empty());
  EXPECT_TRUE(SplitWords(" ?! . ,, ").empty());
  EXPECT_EQ(SplitWords("at(cup, table)")[0].text, "at(cup, table)");
}

TEST(TextHelpers, CaseHelpers) {
  EXPECT_EQ(ToLower("DaNcE 1"), "dance 1");
  EXPECT_EQ(Capitalize("dance has ended"), "Dance has ended");
  EXPECT_EQ(Capitalize(""), "");
  EXPECT_TRUE(EqualsIgnoreCase("Dempster", "dEMPSTER"));
  EXPECT_FALSE(EqualsIgnoreCase("Dempster", "Dempsters"));
}

TEST(DescribeHow, ScriptsPrimitivesAndUnknownActions) {
  auto library = ActionLibrary::LoadString(testing_support::DanceLibraryYaml(), "dance.yaml");
  ASSERT_TRUE(library) << library.error().message;
  auto dance = DescribeHow(*library, Term::Constant("dance"));
  ASSERT_TRUE(dance);
  EXPECT_EQ(*dance,
            "To dance, I raise my arms, I lower my arms, I look left, I look right, I look "
            "forward, I raise my arms, and I lower my arms.");
  auto look = DescribeHow(*library, *Term::Parse("look(left)"));
  ASSERT_TRUE(look);
  EXPECT_EQ(*look, "To look left, I just look left: it is one of my basic actions.");
  auto fly = DescribeHow(*library, Term::Constant("fly"));
  ASSERT_FALSE(fly);
  EXPECT_EQ(fly.error().code, ErrorCode::kNotFound);
  EXPECT_FALSE(DescribeHow(*library, *Term::Parse("look(up)")));  // not a direction
  EXPECT_EQ(SayAction(*library, *Term::Parse("raise(head)")), "raise my head");
  EXPECT_EQ(SayAction(*library, Term::Constant("jump_rope")), "jump rope");
}

TEST(DescribeSteps, ShortListsAndRepeatOnce) {
  auto library = ActionLibrary::LoadString(R"yaml(
robot: {name: R}
actions:
  - name: two
    args: []
    steps: [look(left), look(right)]
    say: look around
  - name: one
    args: []
    steps:
      - repeat: look(left)
        times: 1
    say: glance
  - {name: look, args: [?dir], primitive: true, say: look ?dir}
)yaml",
                                           "short.yaml");
  ASSERT_TRUE(library) << library.error().message;
  auto two = DescribeHow(*library, Term::Constant("two"));
  ASSERT_TRUE(two);
  EXPECT_EQ(*two, "To look around, I look left and I look right.");
  auto one = DescribeHow(*library, Term::Constant("one"));
  ASSERT_TRUE(one);
  EXPECT_EQ(*one, "To glance, I look left once.");
}

}  // namespace
}  // namespace selfassess
