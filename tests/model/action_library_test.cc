#include "model/action_library.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <string_view>

namespace selfassess {
namespace {

using testing::HasSubstr;

Term T(std::string_view text) { return *Term::Parse(text); }

// The example of the format, with every control step kind (nested lists included).
constexpr std::string_view kExample = R"yaml(robot:
  name: Dempster
types:
  bodypart: [arms, leftarm, rightarm, head]
  direction: [left, right, forward, up, down]
  object: []
beliefs: [down(arms), looking(forward), standing(self), open(door)]
rules: ["reachable(?x) :- open(?x)"]
actions:
  - name: dance
    args: []
    pre: [down(arms), looking(forward)]
    operating: [standing(?actor)]
    steps: [raise(arms), lower(arms), look(left)]
    post: [danced(?actor)]
    fail_post: []
    prior: {mean: 0.9, strength: 5}
    say: dance
  - name: raise
    args: [?part:bodypart]
    primitive: true
    post: [not(down(?part)), up(?part)]
    say: raise my ?part
    duration_prior: {median_s: 1.0, spread: 0.3}
  - name: lower
    args: [?part:bodypart]
    primitive: true
    post: [not(up(?part)), down(?part)]
  - name: look
    args: [?dir:direction]
    primitive: true
    post: [not(looking(?any)), looking(?dir)]
    say: look ?dir
  - {name: push, args: [?thing:object], primitive: true}
  - {name: open, args: [?thing:object], primitive: true}
  - {name: break, args: [?thing:object], primitive: true}
  - {name: grasp, args: [?thing:object], primitive: true}
  - {name: walk, args: [?where], primitive: true}
  - {name: step, args: [?dir:direction], primitive: true}
  - name: errand
    args: [?thing:object]
    steps:
      - look(left)
      - if: [blocked(door)]
        p: 0.3
        then: [push(door)]
        else: [open(door)]
      - retry: grasp(?thing)
        attempts: 3
      - choose:
          - [open(door), walk(through)]
          - [break(door), walk(through)]
        by: duration
      - repeat: step(forward)
        times: 4
      - if: blocked(door)
        then:
          - retry:
              - push(door)
              - repeat: [step(forward)]
                times: 0
            attempts: 2
      - choose:
          - open(door)
          - - break(door)
            - walk(through)
)yaml";

ActionLibrary LoadExample() {
  auto library = ActionLibrary::LoadString(kExample, "example.yaml");
  if (!library) ADD_FAILURE() << library.error().message;
  return library ? std::move(*library) : ActionLibrary();
}

// 1-based line and column of the first occurrence of `needle` in `text`.
std::pair<int, int> PositionOf(std::string_view text, std::string_view needle) {
  std::size_t offset = text.find(needle);
  EXPECT_NE(offset, std::string_view::npos) << needle;
  std::string_view before = text.substr(0, offset);
  int line = 1 + static_cast<int>(std::count(before.begin(), before.end(), '\n'));
  std::size_t line_start = before.rfind('\n');
  int column = static_cast<int>(
      line_start == std::string_view::npos ? offset + 1 : offset - line_start);
  return {line, column};
}

// A small library whose first action is `first` (which starts on line 4, column 5), then
// the primitives raise/1 (typed bodypart) and look/1 (untyped), then types:.
std::string Library(std::string_view first) {
  return "robot:\n  name: R\nactions:\n" + std::string(first) +
         "  - name: raise\n"
         "    args: [?part:bodypart]\n"
         "    primitive: true\n"
         "  - name: look\n"
         "    args: [?dir]\n"
         "    primitive: true\n"
         "types:\n"
         "  bodypart: [arms, head]\n";
}

Error LoadError(const std::string& yaml) {
  auto library = ActionLibrary::LoadString(yaml, "lib.yaml");
  EXPECT_FALSE(library) << "loaded although it should not:\n" << yaml;
  return library ? Error{} : library.error();
}

// ---------------------------------------------------------------------------- loading

TEST(ActionLibrary, LoadsRobotTypesBeliefsAndRules) {
  ActionLibrary library = LoadExample();
  EXPECT_EQ(library.robot_name(), "Dempster");
  ASSERT_EQ(library.types().size(), 2u);  // object: [] is declared open, so not listed
  EXPECT_EQ(library.types().at("bodypart"),
            (std::vector<Term>{T("arms"), T("leftarm"), T("rightarm"), T("head")}));
  EXPECT_EQ(library.types().at("direction").size(), 5u);
  EXPECT_EQ(library.initial_facts(),
            (std::vector<Term>{T("down(arms)"), T("looking(forward)"),
                               T("standing(self)"), T("open(door)")}));
  ASSERT_EQ(library.initial_rules().size(), 1u);
  EXPECT_EQ(library.initial_rules()[0].head, T("reachable(?x)"));
  EXPECT_EQ(library.initial_rules()[0].body, std::vector<Term>{T("open(?x)")});
  EXPECT_EQ(library.scripts().size(), 11u);
}

TEST(ActionLibrary, LoadsScriptFieldsPriorsAndSay) {
  ActionLibrary library = LoadExample();
  const ActionScript* dance = library.FindByName("dance", 0);
  ASSERT_NE(dance, nullptr);
  EXPECT_FALSE(dance->primitive);
  EXPECT_EQ(dance->pre, (std::vector<Term>{T("down(arms)"), T("looking(forward)")}));
  EXPECT_EQ(dance->operating, std::vector<Term>{T("standing(?actor)")});
  EXPECT_EQ(dance->post, std::vector<Term>{T("danced(?actor)")});
  EXPECT_TRUE(dance->fail_post.empty());
  ASSERT_EQ(dance->steps.size(), 3u);
  EXPECT_EQ(dance->steps[0].kind, Step::Kind::kAction);
  EXPECT_EQ(dance->steps[0].action, T("raise(arms)"));
  EXPECT_EQ(dance->steps[2].action, T("look(left)"));
  ASSERT_TRUE(dance->prior.has_value());
  EXPECT_DOUBLE_EQ(dance->prior->mean, 0.9);
  EXPECT_DOUBLE_EQ(dance->prior->strength, 5.0);
  EXPECT_FALSE(dance->duration_prior.has_value());
  EXPECT_EQ(dance->say, "dance");

  const ActionScript* raise = library.FindByName("raise", 1);
  ASSERT_NE(raise, nullptr);
  EXPECT_TRUE(raise->primitive);
  EXPECT_TRUE(raise->steps.empty());
  ASSERT_EQ(raise->args.size(), 1u);
  EXPECT_EQ(raise->args[0].variable, "part");
  EXPECT_EQ(raise->args[0].type, "bodypart");
  EXPECT_EQ(raise->post, (std::vector<Term>{T("not(down(?part))"), T("up(?part)")}));
  EXPECT_EQ(raise->say, "raise my ?part");
  EXPECT_FALSE(raise->prior.has_value());
  ASSERT_TRUE(raise->duration_prior.has_value());
  EXPECT_DOUBLE_EQ(raise->duration_prior->median_s, 1.0);
  EXPECT_DOUBLE_EQ(raise->duration_prior->spread, 0.3);
  EXPECT_EQ(raise->Head(), T("raise(?part)"));

  // say defaults to the name; an argument without a type has an empty type.
  EXPECT_EQ(library.FindByName("lower", 1)->say, "lower");
  EXPECT_EQ(library.FindByName("walk", 1)->args[0].type, "");
}

TEST(ActionLibrary, LoadsControlStepsOfEveryKind) {
  ActionLibrary library = LoadExample();
  const ActionScript* errand = library.FindByName("errand", 1);
  ASSERT_NE(errand, nullptr);
  ASSERT_EQ(errand->steps.size(), 7u);

  const Step& if_step = errand->steps[1];
  ASSERT_EQ(if_step.kind, Step::Kind::kIf);
  EXPECT_EQ(if_step.conditions, std::vector<Term>{T("blocked(door)")});
  ASSERT_TRUE(if_step.p.has_value());
  EXPECT_DOUBLE_EQ(*if_step.p, 0.3);
  ASSERT_EQ(if_step.then_steps.size(), 1u);
  EXPECT_EQ(if_step.then_steps[0].action, T("push(door)"));
  ASSERT_EQ(if_step.else_steps.size(), 1u);
  EXPECT_EQ(if_step.else_steps[0].action, T("open(door)"));

  const Step& retry = errand->steps[2];
  ASSERT_EQ(retry.kind, Step::Kind::kRetry);
  EXPECT_EQ(retry.attempts, 3);
  ASSERT_EQ(retry.body.size(), 1u);
  EXPECT_EQ(retry.body[0].action, T("grasp(?thing)"));

  const Step& choose = errand->steps[3];
  ASSERT_EQ(choose.kind, Step::Kind::kChoose);
  EXPECT_EQ(choose.by, ChooseBy::kDuration);
  ASSERT_EQ(choose.alternatives.size(), 2u);
  ASSERT_EQ(choose.alternatives[1].size(), 2u);
  EXPECT_EQ(choose.alternatives[1][0].action, T("break(door)"));
  EXPECT_EQ(choose.alternatives[1][1].action, T("walk(through)"));

  const Step& repeat = errand->steps[4];
  ASSERT_EQ(repeat.kind, Step::Kind::kRepeat);
  EXPECT_EQ(repeat.times, 4);
  ASSERT_EQ(repeat.body.size(), 1u);
  EXPECT_EQ(repeat.body[0].action, T("step(forward)"));
}

TEST(ActionLibrary, LoadsNestedControlStepsAndDefaults) {
  ActionLibrary library = LoadExample();
  const ActionScript* errand = library.FindByName("errand", 1);
  ASSERT_NE(errand, nullptr);
  ASSERT_EQ(errand->steps.size(), 7u);

  // if: a single condition string, no p:, no else:.
  const Step& if_step = errand->steps[5];
  ASSERT_EQ(if_step.kind, Step::Kind::kIf);
  EXPECT_EQ(if_step.conditions, std::vector<Term>{T("blocked(door)")});
  EXPECT_FALSE(if_step.p.has_value());
  EXPECT_TRUE(if_step.else_steps.empty());
  ASSERT_EQ(if_step.then_steps.size(), 1u);
  const Step& retry = if_step.then_steps[0];
  ASSERT_EQ(retry.kind, Step::Kind::kRetry);
  EXPECT_EQ(retry.attempts, 2);
  ASSERT_EQ(retry.body.size(), 2u);
  EXPECT_EQ(retry.body[0].action, T("push(door)"));
  const Step& repeat = retry.body[1];
  ASSERT_EQ(repeat.kind, Step::Kind::kRepeat);
  EXPECT_EQ(repeat.times, 0);
  ASSERT_EQ(repeat.body.size(), 1u);
  EXPECT_EQ(repeat.body[0].action, T("step(forward)"));

  // choose: by defaults to success; an alternative may be a single step.
  const Step& choose = errand->steps[6];
  ASSERT_EQ(choose.kind, Step::Kind::kChoose);
  EXPECT_EQ(choose.by, ChooseBy::kSuccess);
  ASSERT_EQ(choose.alternatives.size(), 2u);
  ASSERT_EQ(choose.alternatives[0].size(), 1u);
  EXPECT_EQ(choose.alternatives[0][0].action, T("open(door)"));
  ASSERT_EQ(choose.alternatives[1].size(), 2u);
  EXPECT_EQ(choose.alternatives[1][1].action, T("walk(through)"));
}

TEST(ActionLibrary, StepsAndScriptsCarryTheirSourceLocation) {
  ActionLibrary library = LoadExample();
  const ActionScript* dance = library.FindByName("dance", 0);
  ASSERT_NE(dance, nullptr);
  // "    steps: [raise(arms), lower(arms), look(left)]" is line 14; lower(arms) at
  // column 26.
  EXPECT_EQ(dance->steps[1].location.file, "example.yaml");
  EXPECT_EQ(dance->steps[1].location.line, 14);
  EXPECT_EQ(dance->steps[1].location.column, 26);
  EXPECT_EQ(dance->steps[1].location.ToString(), "example.yaml:14:26");
  // "  - name: dance" is line 10: the mapping starts at its first key, column 5.
  EXPECT_EQ(dance->location.line, 10);
  EXPECT_EQ(dance->location.column, 5);

  const ActionScript* errand = library.FindByName("errand", 1);
  ASSERT_NE(errand, nullptr);
  auto [if_line, if_column] = PositionOf(kExample, "if: [blocked(door)]");
  EXPECT_EQ(errand->steps[1].location.line, if_line);
  EXPECT_EQ(errand->steps[1].location.column, if_column);
  auto [push_line, push_column] =
      PositionOf(kExample, "push(door)\n              - repeat");
  const Step& nested_push = errand->steps[5].then_steps[0].body[0];
  EXPECT_EQ(nested_push.location.line, push_line);
  EXPECT_EQ(nested_push.location.column, push_column);
}

TEST(ActionLibrary, VariablesInFlowListsAndQuotedScalarsParse) {
  // Regression: yaml-cpp 0.7 rejected '?' inside flow collections, libyaml reads a
  // leading one as a key (model/yaml_flow_escape.h).
  auto library = ActionLibrary::LoadString(R"yaml(robot: {name: R}
actions:
  - name: hold
    args: [?thing, "?place:spot"]
    pre: [free(?actor), 'at(?thing, ?place)']
    post: [holding(?actor, ?thing)]
    say: "hold ?thing at ?place"
    primitive: true
  - {name: fetch, args: [?x], steps: [hold(?x, table)]}
)yaml",
                                           "vars.yaml");
  ASSERT_TRUE(library) << library.error().message;
  const ActionScript* hold = library->FindByName("hold", 2);
  ASSERT_NE(hold, nullptr);
  EXPECT_EQ(hold->args[1].variable, "place");
  EXPECT_EQ(hold->args[1].type, "spot");  // open type: there is no types: section
  EXPECT_EQ(hold->pre, (std::vector<Term>{T("free(?actor)"), T("at(?thing,?place)")}));
  EXPECT_EQ(hold->say, "hold ?thing at ?place");
  EXPECT_EQ(library->FindByName("fetch", 1)->steps[0].action, T("hold(?x,table)"));
}

// The stand-ins FlowEscapes hides '?' and ',' behind ('$', '^', ...) may occur in the
// text: the next free ones are taken. A UTF-8 byte order mark and CRLF line ends are
// read as an editor writes them, and columns stay bytes from the start of the line.
TEST(ActionLibrary, LoadsWithStandInsInTheTextABomAndCrlf) {
  auto library = ActionLibrary::LoadString(
      "\xEF\xBB\xBFrobot: {name: R}\r\n"
      "actions:\r\n"
      "  - {name: pay, args: [?who, ?sum:money], primitive: true, say: \"pay $5 ^2 ?who\"}\r\n"
      "  - {name: all, say: \"\xC3\xA9 all\", args: [?x], steps: [pay(?x, ten), \"pay(?x, "
      "\xC3\xA9), x\"]}\r\n",
      "crlf.yaml");
  ASSERT_FALSE(library);  // the second step is no term: the error shows where it is
  EXPECT_THAT(library.error().message, HasSubstr("crlf.yaml:4:66: actions[1].steps[1]:"));
  auto loaded = ActionLibrary::LoadString(
      "\xEF\xBB\xBFrobot: {name: R}\r\n"
      "actions:\r\n"
      "  - {name: pay, args: [?who, ?sum:money], primitive: true, say: \"pay $5 ^2 ?who\"}\r\n"
      "  - {name: all, say: \"\xC3\xA9 all\", args: [?x], steps: [pay(?x, ten)]}\r\n",
      "crlf.yaml");
  ASSERT_TRUE(loaded) << loaded.error().message;
  const ActionScript* pay = loaded->FindByName("pay", 2);
  ASSERT_NE(pay, nullptr);
  EXPECT_EQ(pay->args[1].type, "money");
  EXPECT_EQ(pay->say, "pay $5 ^2 ?who");
  const ActionScript* all = loaded->FindByName("all", 1);
  ASSERT_NE(all, nullptr);
  EXPECT_EQ(all->steps[0].action, T("pay(?x,ten)"));
  EXPECT_EQ(all->steps[0].location.ToString(), "crlf.yaml:4:52");
}

// libyaml refuses control characters (yaml-cpp read them into the text): the error
// names the byte.
TEST(ActionLibrary, RejectsControlCharactersAtTheirPlace) {
  Error error = LoadError("robot:\n  name: R\x07\nactions: []\n");
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(error.message, HasSubstr("lib.yaml:2:10: YAML syntax error: control "
                                       "characters are not allowed (#x07)"));
}

TEST(ActionLibrary, LoadsFromFile) {
  auto library = ActionLibrary::LoadFile(SELFASSESS_SOURCE_DIR
                                         "/tests/support/testdata/dance_library.yaml");
  ASSERT_TRUE(library) << library.error().message;
  EXPECT_EQ(library->robot_name(), "Dempster");
  const ActionScript* dance = library->FindByName("dance", 0);
  ASSERT_NE(dance, nullptr);
  EXPECT_EQ(dance->steps.size(), 7u);
  EXPECT_THAT(dance->steps[0].location.file, HasSubstr("dance_library.yaml"));
}

// ---------------------------------------------------------------------------- lookups

TEST(ActionLibrary, FindByNameUsesNameAndArity) {
  ActionLibrary library = LoadExample();
  EXPECT_NE(library.FindByName("raise", 1), nullptr);
  EXPECT_EQ(library.FindByName("raise", 0), nullptr);
  EXPECT_EQ(library.FindByName("fly", 0), nullptr);
  EXPECT_TRUE(library.HasActionNamed("look"));
  EXPECT_FALSE(library.HasActionNamed("fly"));
}

TEST(ActionLibrary, FindUnifiesArgumentsAndBindsActor) {
  ActionLibrary library = LoadExample();
  auto match = library.Find(T("raise(arms)"));
  ASSERT_TRUE(match.has_value());
  EXPECT_EQ(match->script, library.FindByName("raise", 1));
  EXPECT_EQ(match->bindings.at("part"), T("arms"));
  EXPECT_EQ(match->bindings.at("actor"), T("self"));

  auto dance = library.Find(T("dance"));
  ASSERT_TRUE(dance.has_value());
  EXPECT_EQ(dance->script->name, "dance");
  EXPECT_EQ(dance->bindings.at("actor"), T("self"));

  // A variable in the query leaves the argument open.
  auto open = library.Find(T("raise(?which)"));
  ASSERT_TRUE(open.has_value());
  EXPECT_EQ(Substitute(T("up(?part)"), open->bindings), T("up(?which)"));
}

TEST(ActionLibrary, FindRespectsDeclaredTypes) {
  ActionLibrary library = LoadExample();
  EXPECT_FALSE(library.Find(T("raise(tail)")).has_value());
  EXPECT_FALSE(library.Find(T("look(arms)")).has_value());
  EXPECT_TRUE(library.Find(T("look(left)")).has_value());
  // Open types (walk's untyped ?where, object: []) take anything.
  EXPECT_TRUE(library.Find(T("walk(anywhere)")).has_value());
  EXPECT_TRUE(library.Find(T("grasp(cup)")).has_value());
  EXPECT_FALSE(library.Find(T("raise(arms, head)")).has_value());
  EXPECT_FALSE(library.Find(T("fly(away)")).has_value());
}

TEST(ActionLibrary, FindByPostCondition) {
  ActionLibrary library = LoadExample();
  auto danced = library.FindByPostCondition(T("danced(self)"));
  ASSERT_EQ(danced.size(), 1u);
  EXPECT_EQ(danced[0].script->name, "dance");
  EXPECT_EQ(danced[0].bindings.at("actor"), T("self"));

  // Another actor's dance is not something this robot's actions achieve.
  EXPECT_TRUE(library.FindByPostCondition(T("danced(bob)")).empty());

  auto up = library.FindByPostCondition(T("up(head)"));
  ASSERT_EQ(up.size(), 1u);
  EXPECT_EQ(up[0].script->name, "raise");
  EXPECT_EQ(up[0].bindings.at("part"), T("head"));

  // raise has not(down(?part)): negated post-conditions are ignored, so only lower.
  auto down = library.FindByPostCondition(T("down(arms)"));
  ASSERT_EQ(down.size(), 1u);
  EXPECT_EQ(down[0].script->name, "lower");

  // Typed arguments are respected: no action raises a tail.
  EXPECT_TRUE(library.FindByPostCondition(T("up(tail)")).empty());
}

TEST(ActionLibrary, IsOfType) {
  ActionLibrary library = LoadExample();
  EXPECT_TRUE(library.IsOfType(T("arms"), "bodypart"));
  EXPECT_FALSE(library.IsOfType(T("tail"), "bodypart"));
  EXPECT_TRUE(library.IsOfType(T("cup"), "object"));    // declared open
  EXPECT_TRUE(library.IsOfType(T("cup"), "anything"));  // not declared: open
}

TEST(ActionLibrary, MakeInitialBeliefsHoldsFactsAndRules) {
  ActionLibrary library = LoadExample();
  auto beliefs = library.MakeInitialBeliefs();
  ASSERT_TRUE(beliefs) << beliefs.error().message;
  EXPECT_TRUE(*beliefs->Holds(T("down(arms)")));
  EXPECT_TRUE(*beliefs->Holds(T("reachable(door)")));
  EXPECT_FALSE(*beliefs->Holds(T("reachable(window)")));
  EXPECT_EQ(beliefs->facts().size(), 4u);

  BeliefStore::Options bad;
  bad.max_depth = 0;
  auto rejected = library.MakeInitialBeliefs(bad);
  ASSERT_FALSE(rejected);
  EXPECT_EQ(rejected.error().code, ErrorCode::kInvalidArgument);
}

// ---------------------------------------------------------------------------- bad input

TEST(ActionLibrary, TheSmallLibraryHelperLoads) {
  auto library = ActionLibrary::LoadString(Library("  - name: a\n    steps: [look(x)]\n"),
                                           "lib.yaml");
  ASSERT_TRUE(library) << library.error().message;
  EXPECT_EQ(library->scripts().size(), 3u);
}

TEST(ActionLibrary, RejectsMalformedYaml) {
  Error error = LoadError("robot:\n  name: R\nactions: [a\nb: c\n");
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(error.message, HasSubstr("lib.yaml:4:"));
  EXPECT_THAT(error.message, HasSubstr("YAML syntax error"));
}

TEST(ActionLibrary, RejectsUnknownKeys) {
  Error top = LoadError(Library("  - name: a\n    steps: [look(x)]\n") + "extra: 1\n");
  EXPECT_EQ(top.code, ErrorCode::kParse);
  EXPECT_THAT(top.message, HasSubstr("unknown key 'extra'"));

  Error in_action =
      LoadError(Library("  - name: a\n    steps: [look(x)]\n"
                        "    priors: {mean: 0.5, strength: 2}\n"));
  EXPECT_EQ(in_action.code, ErrorCode::kParse);
  EXPECT_THAT(in_action.message,
              HasSubstr("lib.yaml:6:5: actions[0]: unknown key 'priors'"));

  Error in_retry =
      LoadError(Library("  - name: a\n    steps:\n      - retry: look(x)\n"
                        "        atempts: 3\n"));
  EXPECT_EQ(in_retry.code, ErrorCode::kParse);
  EXPECT_THAT(in_retry.message,
              HasSubstr("lib.yaml:7:9: actions[0].steps[0]: unknown key 'atempts'"));
}

TEST(ActionLibrary, RejectsAttemptsZero) {
  Error error =
      LoadError(Library("  - name: a\n    steps:\n      - retry: look(x)\n"
                        "        attempts: 0\n"));
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(error.message, HasSubstr("lib.yaml:7:19: actions[0].steps[0].attempts:"));
  EXPECT_THAT(error.message, HasSubstr("expected an integer from 1 to 10000, got 0"));
}

TEST(ActionLibrary, RejectsAttemptsAndTimesAboveTheCap) {
  // Every assessment simulates each attempt: a count in the billions would hang it.
  Error times =
      LoadError(Library("  - name: a\n    steps:\n      - repeat: [look(x)]\n"
                        "        times: 2000000000\n"));
  EXPECT_EQ(times.code, ErrorCode::kParse);
  EXPECT_THAT(times.message, HasSubstr("lib.yaml:7:16: actions[0].steps[0].times:"));
  EXPECT_THAT(times.message, HasSubstr("expected an integer from 0 to 10000, got 2000000000"));
  Error attempts =
      LoadError(Library("  - name: a\n    steps:\n      - retry: look(x)\n"
                        "        attempts: 10001\n"));
  EXPECT_THAT(attempts.message, HasSubstr("lib.yaml:7:19: actions[0].steps[0].attempts:"));
  EXPECT_THAT(attempts.message, HasSubstr("got 10001"));
  EXPECT_TRUE(ActionLibrary::LoadString(Library("  - name: a\n    steps:\n      - retry: look(x)\n"
                                                "        attempts: 10000\n"),
                                        "lib.yaml"))
      << "the cap itself is allowed";
}

TEST(ActionLibrary, RejectsNegativeTimes) {
  Error error =
      LoadError(Library("  - name: a\n    steps:\n      - repeat: [look(x)]\n"
                        "        times: -1\n"));
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(error.message, HasSubstr("lib.yaml:7:16: actions[0].steps[0].times:"));
  EXPECT_THAT(error.message, HasSubstr("got -1"));
}

TEST(ActionLibrary, RejectsProbabilityOutsideZeroOne) {
  for (std::string_view p : {"1.5", "-0.1", "\"0.5\""}) {
    Error error = LoadError(
        Library("  - name: a\n    steps:\n      - if: [blocked(door)]\n        p: " +
                std::string(p) + "\n        then: [look(x)]\n"));
    EXPECT_EQ(error.code, ErrorCode::kParse) << p;
    EXPECT_THAT(error.message, HasSubstr("lib.yaml:7:12: actions[0].steps[0].p:")) << p;
  }
}

TEST(ActionLibrary, RejectsEmptyChoose) {
  Error error = LoadError(Library("  - name: a\n    steps:\n      - choose: []\n"));
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(error.message, HasSubstr("lib.yaml:6:17: actions[0].steps[0].choose:"));
  EXPECT_THAT(error.message, HasSubstr("at least one alternative"));

  Error empty_alternative =
      LoadError(Library("  - name: a\n    steps:\n      - choose: [[look(x)], []]\n"));
  EXPECT_EQ(empty_alternative.code, ErrorCode::kParse);
  EXPECT_THAT(empty_alternative.message, HasSubstr("actions[0].steps[0].choose[1]:"));
}

TEST(ActionLibrary, RejectsIfWithoutThen) {
  Error error =
      LoadError(Library("  - name: a\n    steps:\n      - if: [blocked(door)]\n"
                        "        else: [look(x)]\n"));
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(
      error.message,
      HasSubstr("lib.yaml:6:9: actions[0].steps[0]: missing required field 'then'"));
}

TEST(ActionLibrary, RejectsPriorMeanOutOfRange) {
  Error error = LoadError(Library(
      "  - name: a\n    steps: [look(x)]\n    prior: {mean: 1.5, strength: 2}\n"));
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(
      error.message,
      HasSubstr("lib.yaml:6:19: actions[0].prior.mean: expected a number from 1e-06 to "
                "0.999999, got 1.5"));
}

// The ranges of model/value_ranges.h, where the Beta and log-normal summaries are sound:
// a prior mean of 1e-320 used to abort `query` with Boost's "numeric overflow", a
// strength of 1e20 to print P(p > 0.5) = -124.4, and a duration median of 1e308 to load
// and fail only at query time.
TEST(ActionLibrary, RejectsPriorsOutsideTheirSoundRanges) {
  struct Case {
    std::string prior;
    std::string expected;
  };
  for (const Case& c : std::vector<Case>{
           {"prior: {mean: 1e-320, strength: 5}",
            "actions[0].prior.mean: expected a number from 1e-06 to 0.999999, got 1e-320"},
           {"prior: {mean: 0.9999999, strength: 5}", "got 0.9999999"},
           {"prior: {mean: 0.5, strength: 1e20}",
            "actions[0].prior.strength: expected a number from 0.001 to 1000000, got 1e20"},
           {"prior: {mean: 0.5, strength: 1e-320}", "got 1e-320"},
           {"duration_prior: {median_s: 1e308, spread: 0.3}",
            "actions[0].duration_prior.median_s: expected a number from 0.001 s to "
            "1000000 s, got 1e308"},
           {"duration_prior: {median_s: 1e-320, spread: 0.3}", "got 1e-320"},
           {"duration_prior: {median_s: 1, spread: 50}",
            "actions[0].duration_prior.spread: expected a number from 0.01 to 3, got 50"},
       }) {
    Error error = LoadError(Library("  - name: a\n    steps: [look(x)]\n    " + c.prior + "\n"));
    EXPECT_EQ(error.code, ErrorCode::kParse) << c.prior;
    EXPECT_THAT(error.message, HasSubstr(c.expected)) << c.prior;
  }
  // The bounds themselves are accepted.
  EXPECT_TRUE(ActionLibrary::LoadString(
      Library("  - name: a\n    steps: [look(x)]\n    prior: {mean: 1e-6, strength: 1e6}\n"
              "    duration_prior: {median_s: 1e6, spread: 3}\n"),
      "lib.yaml"));
}

TEST(ActionLibrary, RejectsNegativePriorStrength) {
  Error error = LoadError(Library(
      "  - name: a\n    steps: [look(x)]\n    prior: {mean: 0.5, strength: -1}\n"));
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(error.message, HasSubstr("lib.yaml:6:34: actions[0].prior.strength:"));
  EXPECT_THAT(error.message, HasSubstr("got -1"));
}

TEST(ActionLibrary, RejectsPriorGivenAsString) {
  Error error = LoadError(Library(
      "  - name: a\n    steps: [look(x)]\n    prior: {mean: \"0.5\", strength: 2}\n"));
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(error.message, HasSubstr("lib.yaml:6:19: actions[0].prior.mean: expected a "
                                       "number, got the string"));
}

TEST(ActionLibrary, RejectsNonFinitePrior) {
  Error error = LoadError(Library(
      "  - name: a\n    steps: [look(x)]\n    prior: {mean: 0.5, strength: .inf}\n"));
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(error.message,
              HasSubstr("actions[0].prior.strength: expected a finite number"));
}

TEST(ActionLibrary, RejectsZeroDurationMedian) {
  Error error =
      LoadError(Library("  - name: a\n    steps: [look(x)]\n"
                        "    duration_prior: {median_s: 0, spread: 0.3}\n"));
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(error.message,
              HasSubstr("lib.yaml:6:32: actions[0].duration_prior.median_s:"));
}

// ---------------------------------------------------------------------------- limits
// Issue 12: every hostile library is refused quickly, naming the limit it hit.

// A chain a0 -> a1 -> ... -> a<calls> of scripts, a<calls> primitive.
std::string Chain(int calls) {
  std::string yaml = "robot: {name: R}\nactions:\n";
  for (int i = 0; i < calls; ++i) {
    yaml += "  - {name: a" + std::to_string(i) + ", steps: [a" + std::to_string(i + 1) + "]}\n";
  }
  return yaml + "  - {name: a" + std::to_string(calls) + ", primitive: true}\n";
}

TEST(LibraryLimits, AChainOfScriptsMayBeAsDeepAsThePlanBuilderExpands) {
  EXPECT_TRUE(ActionLibrary::LoadString(Chain(kMaxScriptDepth), "chain.yaml"));
  Error error = LoadError(Chain(kMaxScriptDepth + 1));
  EXPECT_EQ(error.code, ErrorCode::kLimitExceeded);
  EXPECT_THAT(error.message, HasSubstr("lib.yaml:3:5: actions[0]: 'a0/0' runs scripts 33 "
                                       "deep (a0/0 -> a1/0 -> a2/0 -> a3/0 -> a4/0 -> ... -> "
                                       "a33/0), deeper than 32"));
}

// The checks are linear: 20000 chained scripts (> 120 s before, through the recursive
// composition) and 100,000 primitives (41 s before: quadratic duplicate and reference
// checks) load or fail within the test's default timeout with room to spare.
TEST(LibraryLimits, LargeLibrariesLoadInLinearTime) {
  EXPECT_EQ(LoadError(Chain(20000)).code, ErrorCode::kLimitExceeded);
  std::string many = "robot: {name: R}\nactions:\n";
  for (int i = 0; i < 100000; ++i) many += "  - {name: p" + std::to_string(i) + ", primitive: true}\n";
  many += "  - {name: all, steps: [p0, p99999, p5000]}\n";
  auto library = ActionLibrary::LoadString(many, "many.yaml");
  ASSERT_TRUE(library) << library.error().message;
  EXPECT_NE(library->FindByName("p99999", 0), nullptr);
  EXPECT_EQ(library->FindByName("p100000", 0), nullptr);
  EXPECT_TRUE(library->HasActionNamed("all"));
  // A duplicate among them is still found, at the later one.
  Error duplicate = LoadError(many + "  - {name: p7, primitive: true}\n");
  EXPECT_THAT(duplicate.message, HasSubstr("duplicate action 'p7/0': already defined at "
                                           "lib.yaml:10:5 (actions[7])"));
}

TEST(LibraryLimits, AnAliasBombStopsAtTheStepBudget) {
  std::string bomb = "robot: {name: R}\nactions:\n  - {name: p, primitive: true}\n"
                     "  - name: b0\n    steps: &a0 [p, p, p, p, p, p, p, p, p, p]\n";
  for (int i = 1; i < 9; ++i) {
    bomb += "  - name: b" + std::to_string(i) + "\n    steps: &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) {
      bomb += std::string(k ? ", " : "") + "{retry: *a" + std::to_string(i - 1) + ", attempts: 2}";
    }
    bomb += "]\n";
  }
  Error error = LoadError(bomb);
  EXPECT_EQ(error.code, ErrorCode::kLimitExceeded);
  EXPECT_THAT(error.message, HasSubstr("the library has more than 100000 steps (limit steps "
                                       "= 100000; --library-limit steps=N)"));
  LibraryLimits small;
  small.max_steps = 5;
  auto tight = ActionLibrary::LoadString(Library("  - name: a\n    steps: [look(x), look(x), "
                                                 "look(x), look(x), look(x), look(x)]\n"),
                                         "lib.yaml", small);
  ASSERT_FALSE(tight);
  EXPECT_THAT(tight.error().message, HasSubstr("lib.yaml:5:58: actions[0].steps[5]: the "
                                               "library has more than 5 steps"));
}

TEST(LibraryLimits, SizesOfTheFileNamesAndTextsAreBounded) {
  LibraryLimits limits;
  limits.max_file_bytes = 100;
  auto big = ActionLibrary::LoadString(Library("  - name: a\n    steps: [look(x)]\n"),
                                       "lib.yaml", limits);
  ASSERT_FALSE(big);
  EXPECT_EQ(big.error().code, ErrorCode::kLimitExceeded);
  EXPECT_THAT(big.error().message, HasSubstr("lib.yaml: the library has "));
  EXPECT_THAT(big.error().message, HasSubstr("more than 100 (limit file_bytes = 100"));

  Error name = LoadError(Library("  - name: " + std::string(257, 'a') + "\n    steps: [look(x)]\n"));
  EXPECT_EQ(name.code, ErrorCode::kLimitExceeded);
  EXPECT_THAT(name.message, HasSubstr("actions[0].name: a name of 257 bytes is longer than 256 "
                                      "bytes (limit name_bytes = 256"));
  Error text = LoadError(Library("  - name: a\n    steps: [look(x)]\n    say: " +
                                 std::string(5000, 'w') + "\n"));
  EXPECT_EQ(text.code, ErrorCode::kLimitExceeded);
  EXPECT_THAT(text.message, HasSubstr("actions[0].say: a text of 5000 bytes is longer than "
                                      "4096 bytes"));
  LibraryLimits zero;
  zero.max_steps = 0;
  EXPECT_FALSE(ActionLibrary::LoadString(Library(""), "lib.yaml", zero));
}

// Issue 12: a robot name in invalid UTF-8 was accepted and spoken raw; a NUL byte gave
// mojibake; yaml-cpp's depth guard read "YAML syntax error: bad file".
TEST(LibraryLimits, TextThatIsNotUtf8OrTooDeepIsRefusedAtItsPlace) {
  Error invalid = LoadError("robot:\n  name: \"\xff\xfe\"\nactions: []\n");
  EXPECT_EQ(invalid.code, ErrorCode::kParse);
  EXPECT_THAT(invalid.message, HasSubstr("lib.yaml:2:10: byte \\xff is not UTF-8"));
  Error raw_nul = LoadError(std::string("robot:\n  name: R\0x\nactions: []\n", 30));
  EXPECT_THAT(raw_nul.message, HasSubstr("lib.yaml:2:10: a NUL byte"));
  Error escaped_nul = LoadError("robot:\n  name: \"R\\0x\"\nactions:\n  - {name: p, primitive: true}\n");
  EXPECT_THAT(escaped_nul.message, HasSubstr("robot.name: a text holds a NUL byte"));
  Error deep = LoadError("robot: {name: R}\nactions: " + std::string(20000, '[') +
                         std::string(20000, ']') + "\n");
  EXPECT_EQ(deep.code, ErrorCode::kLimitExceeded);
  EXPECT_THAT(deep.message, HasSubstr("the YAML nests deeper than"));
}

TEST(ActionLibrary, RejectsStepNamingUnknownAction) {
  Error error = LoadError(Library("  - name: a\n    steps: [look(x), fly(away)]\n"));
  EXPECT_EQ(error.code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(error.message,
              HasSubstr("lib.yaml:5:22: actions[0].steps[1]: step 'fly(away)' names no "
                        "action of the library (known: a/0, raise/1, look/1)"));

  // The right name with the wrong number of arguments is no action either.
  Error arity =
      LoadError(Library("  - name: a\n    steps:\n      - if: up(arms)\n"
                        "        then: [look(x, y)]\n"));
  EXPECT_EQ(arity.code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(arity.message, HasSubstr("lib.yaml:7:16: actions[0].steps[0].then[0]: step "
                                       "'look(x,y)' names no action"));
}

TEST(ActionLibrary, RejectsUndeclaredVariables) {
  Error step = LoadError(Library("  - name: a\n    steps: [look(?dir)]\n"));
  EXPECT_EQ(step.code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(step.message,
              HasSubstr("lib.yaml:5:13: actions[0].steps[0]: step 'look(?dir)' "
                        "uses ?dir"));

  Error say =
      LoadError(Library("  - name: a\n    args: [?x]\n    steps: [look(?x)]\n"
                        "    say: do ?x with ?y\n"));
  EXPECT_EQ(say.code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(say.message, HasSubstr("lib.yaml:7:10: actions[0].say:"));
  EXPECT_THAT(say.message, HasSubstr("?y"));

  // ?actor is always declared.
  EXPECT_TRUE(ActionLibrary::LoadString(
      Library("  - name: a\n    steps: [look(?actor)]\n    say: make ?actor look\n"),
      "lib.yaml"));
}

TEST(ActionLibrary, RejectsDuplicateActionNamingBothLocations) {
  Error error =
      LoadError(Library("  - name: look\n    args: [?where]\n    primitive: true\n"));
  EXPECT_EQ(error.code, ErrorCode::kInvalidArgument);
  // The second look (line 10) is the duplicate of the first (line 4).
  EXPECT_THAT(error.message,
              HasSubstr("lib.yaml:10:5: actions[2]: duplicate action 'look/1'"));
  EXPECT_THAT(error.message, HasSubstr("lib.yaml:4:5"));

  // Same name, other arity: two different actions.
  EXPECT_TRUE(ActionLibrary::LoadString(
      Library("  - name: look\n    args: [?a, ?b]\n    primitive: true\n"), "lib.yaml"));
}

TEST(ActionLibrary, RejectsNonGroundBelief) {
  Error error = LoadError(Library("  - name: a\n    steps: [look(x)]\n") +
                          "beliefs: [down(arms), at(?x)]\n");
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(error.message,
              HasSubstr("lib.yaml:14:23: beliefs[1]: expected a ground fact"));
}

TEST(ActionLibrary, RejectsMalformedTerms) {
  Error step =
      LoadError(Library("  - name: a\n    steps: [look(x), \"raise(arms x)\"]\n"));
  EXPECT_EQ(step.code, ErrorCode::kParse);
  EXPECT_THAT(
      step.message,
      HasSubstr("lib.yaml:5:22: actions[0].steps[1]: column 12: expected ')' or ','"));

  Error rule = LoadError(Library("  - name: a\n    steps: [look(x)]\n") +
                         "rules: [\"reachable(?x) :- open(?x\"]\n");
  EXPECT_EQ(rule.code, ErrorCode::kParse);
  EXPECT_THAT(rule.message, HasSubstr("lib.yaml:14:9: rules[0]:"));

  Error post =
      LoadError(Library("  - name: a\n    steps: [look(x)]\n    post: [done(]\n"));
  EXPECT_EQ(post.code, ErrorCode::kParse);
  EXPECT_THAT(post.message, HasSubstr("lib.yaml:6:12: actions[0].post[0]: column 6:"));
}

TEST(ActionLibrary, RejectsRuleTheBeliefStoreWouldRefuse) {
  Error error =
      LoadError(Library("  - name: a\n    steps: [look(x)]\n") +
                "rules: [\"up(arms) :- down(head)\", \"not(up(arms)) :- down(arms)\"]\n");
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(error.message, HasSubstr("lib.yaml:14:35: rules[1]:"));
}

TEST(ActionLibrary, MultiArgumentTermsInFlowListsKeepTheirCommas) {
  auto library = ActionLibrary::LoadString(R"yaml(robot: {name: R}
beliefs: [at(cup, table), "near(cup, edge)"]
actions:
  - {name: put, args: [?x, ?y], primitive: true, post: [at(?x, ?y)], say: "put ?x (on, at) ?y"}
)yaml",
                                           "commas.yaml");
  ASSERT_TRUE(library) << library.error().message;
  EXPECT_EQ(library->initial_facts(),
            (std::vector<Term>{T("at(cup,table)"), T("near(cup,edge)")}));
  EXPECT_EQ(library->FindByName("put", 2)->post, std::vector<Term>{T("at(?x,?y)")});
  EXPECT_EQ(library->FindByName("put", 2)->say, "put ?x (on, at) ?y");
  auto match = library->FindByPostCondition(T("at(cup,shelf)"));
  ASSERT_EQ(match.size(), 1u);
  EXPECT_EQ(match[0].bindings.at("y"), T("shelf"));
}

TEST(ActionLibrary, RejectsMissingRequiredFields) {
  Error name = LoadError(Library("  - args: []\n    steps: [look(x)]\n"));
  EXPECT_EQ(name.code, ErrorCode::kParse);
  EXPECT_THAT(name.message,
              HasSubstr("lib.yaml:4:5: actions[0]: missing required field 'name'"));

  Error robot = LoadError("actions: []\n");
  EXPECT_EQ(robot.code, ErrorCode::kParse);
  EXPECT_THAT(robot.message, HasSubstr("lib.yaml:1:1: missing required field 'robot'"));

  Error robot_name = LoadError("robot: {name: \"\"}\nactions: []\n");
  EXPECT_EQ(robot_name.code, ErrorCode::kParse);
  EXPECT_THAT(robot_name.message, HasSubstr("lib.yaml:1:15: robot.name:"));

  Error attempts =
      LoadError(Library("  - name: a\n    steps:\n      - retry: look(x)\n"));
  EXPECT_THAT(attempts.message, HasSubstr("actions[0].steps[0]: missing required field "
                                          "'attempts'"));

  Error empty = LoadError("");
  EXPECT_EQ(empty.code, ErrorCode::kParse);
  EXPECT_THAT(empty.message, HasSubstr("lib.yaml"));
}

TEST(ActionLibrary, RejectsPrimitiveWithStepsAndCompositeWithout) {
  Error primitive =
      LoadError(Library("  - name: a\n    primitive: true\n    steps: [look(x)]\n"));
  EXPECT_EQ(primitive.code, ErrorCode::kParse);
  EXPECT_THAT(primitive.message, HasSubstr("lib.yaml:6:12: actions[0].steps:"));

  Error composite = LoadError(Library("  - name: a\n    post: [done]\n"));
  EXPECT_EQ(composite.code, ErrorCode::kParse);
  EXPECT_THAT(composite.message,
              HasSubstr("lib.yaml:4:5: actions[0]: a non-primitive action "
                        "needs at least one step"));
}

TEST(ActionLibrary, RejectsBadArgumentsAndTypes) {
  Error undeclared =
      LoadError(Library("  - name: a\n    args: [?p:bodyprt]\n"
                        "    primitive: true\n"));
  EXPECT_EQ(undeclared.code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(
      undeclared.message,
      HasSubstr("lib.yaml:5:12: actions[0].args[0]: type 'bodyprt' is not declared"));

  Error malformed =
      LoadError(Library("  - name: a\n    args: [part]\n    primitive: true\n"));
  EXPECT_EQ(malformed.code, ErrorCode::kParse);
  EXPECT_THAT(malformed.message, HasSubstr("lib.yaml:5:12: actions[0].args[0]: expected "
                                           "?variable or ?variable:type"));

  Error twice =
      LoadError(Library("  - name: a\n    args: [?p, ?p]\n    primitive: true\n"));
  EXPECT_THAT(twice.message, HasSubstr("actions[0].args[1]: argument ?p given twice"));

  Error bad_name = LoadError(Library("  - name: 9lives\n    primitive: true\n"));
  EXPECT_EQ(bad_name.code, ErrorCode::kParse);
  EXPECT_THAT(bad_name.message,
              HasSubstr("lib.yaml:4:11: actions[0].name: expected a name"));
}

TEST(ActionLibrary, RejectsStepConstantOutsideDeclaredType) {
  Error error =
      LoadError(Library("  - name: a\n    steps: [raise(arms), raise(tail)]\n"));
  EXPECT_EQ(error.code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(error.message,
              HasSubstr("lib.yaml:5:26: actions[0].steps[1]: step "
                        "'raise(tail)': argument 1 (tail) is not a bodypart"));
}

TEST(ActionLibrary, RejectsBadControlStepShapes) {
  Error two_kinds =
      LoadError(Library("  - name: a\n    steps:\n      - retry: look(x)\n"
                        "        repeat: look(x)\n        attempts: 2\n"));
  EXPECT_EQ(two_kinds.code, ErrorCode::kParse);
  EXPECT_THAT(two_kinds.message,
              HasSubstr("lib.yaml:6:9: actions[0].steps[0]: a control step "
                        "has exactly one of"));

  Error no_kind = LoadError(Library("  - name: a\n    steps:\n      - iff: up(arms)\n"));
  EXPECT_THAT(no_kind.message,
              HasSubstr("actions[0].steps[0]: a control step needs one of"));
  EXPECT_THAT(no_kind.message, HasSubstr("'iff'"));

  Error by =
      LoadError(Library("  - name: a\n    steps:\n      - choose: [look(x)]\n"
                        "        by: speed\n"));
  EXPECT_THAT(by.message,
              HasSubstr("lib.yaml:7:13: actions[0].steps[0].by: expected success "
                        "or duration, got 'speed'"));

  Error number_step = LoadError(Library("  - name: a\n    steps: [42]\n"));
  EXPECT_THAT(number_step.message,
              HasSubstr("actions[0].steps[0]: expected an action term"));
}

TEST(ActionLibrary, RejectsActionThatRunsItself) {
  Error error =
      LoadError(Library("  - name: a\n    steps:\n      - look(x)\n"
                        "      - if: tired\n        then: [a]\n"));
  EXPECT_EQ(error.code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(error.message,
              HasSubstr("lib.yaml:8:16: actions[0].steps[1].then[0]: step 'a' "
                        "makes an action run itself (a/0 -> a/0)"));
}

TEST(ActionLibrary, RejectsActionsThatRunEachOther) {
  Error error =
      LoadError(Library("  - {name: a, steps: [look(x), b]}\n"
                        "  - {name: b, steps: [a]}\n"));
  EXPECT_EQ(error.code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(error.message,
              HasSubstr("lib.yaml:5:23: actions[1].steps[0]: step 'a' makes "
                        "an action run itself (a/0 -> b/0 -> a/0)"));
}

TEST(ActionLibrary, RejectsDuplicateYamlKey) {
  Error error = LoadError(Library("  - name: a\n    steps: [look(x)]\n    name: b\n"));
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(error.message,
              HasSubstr("lib.yaml:6:5: actions[0]: key 'name' given twice"));
}

TEST(ActionLibrary, RejectsCyclicAliasWithoutHanging) {
  Error error =
      LoadError(Library("  - name: a\n    steps: &loop\n      - retry: *loop\n"
                        "        attempts: 2\n"));
  EXPECT_EQ(error.code, ErrorCode::kParse);
  EXPECT_THAT(error.message, HasSubstr("nested deeper than"));
}

TEST(ActionLibrary, UnreadableFileIsAnIoError) {
  auto missing = ActionLibrary::LoadFile("/nonexistent/selfassess/lib.yaml");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::kIo);
  EXPECT_THAT(missing.error().message, HasSubstr("/nonexistent/selfassess/lib.yaml"));

  auto directory = ActionLibrary::LoadFile(SELFASSESS_SOURCE_DIR "/tests/model");
  ASSERT_FALSE(directory);
  EXPECT_EQ(directory.error().code, ErrorCode::kIo);
}

TEST(ActionLibrary, FileErrorsNameThePath) {
  std::string path = SELFASSESS_SOURCE_DIR "/tests/model/testdata/bad_prior.yaml";
  auto library = ActionLibrary::LoadFile(path);
  ASSERT_FALSE(library);
  EXPECT_EQ(library.error().code, ErrorCode::kParse);
  EXPECT_THAT(library.error().message,
              HasSubstr(path + ":6:19: actions[0].prior.mean: expected a number from "
                               "1e-06 to 0.999999, got 1.5"));
}

}  // namespace
}  // namespace selfassess
