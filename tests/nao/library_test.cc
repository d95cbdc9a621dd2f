// The Nao action library file and the demo script: parsed directly as YAML (the
// loader's own YAML parser, model/yaml_document.h, without the loader's reading and
// checks), then through the ActionLibrary loader, and checked against the simulated body.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "model/action_library.h"
#include "model/yaml_document.h"
#include "model/yaml_flow_escape.h"
#include "nao/ground_truth.h"
#include "nao/motion.h"

namespace selfassess {
namespace {

using internal::FlowEscapes;
using internal::YamlDocument;
using internal::YamlNode;

const std::string kLibraryPath =
    std::string(SELFASSESS_SOURCE_DIR) + "/nao/library/nao.yaml";
const std::string kScriptPath = std::string(SELFASSESS_SOURCE_DIR) + "/nao/demo.script";

// The parsed file. [standing(?actor)] and [at(?x, y)] -- valid YAML 1.2 and the format
// of DESIGN.md section 4 -- are no term text to a YAML parser in a flow list, so, like the
// ActionLibrary loader, the text is hidden by FlowEscapes before parsing and its scalars
// restored after. Held in a unique_ptr: node handles point at the document.
std::unique_ptr<YamlDocument> LoadLibraryYaml() {
  std::ifstream file(kLibraryPath);
  std::stringstream text;
  text << file.rdbuf();
  const std::string yaml = text.str();
  const FlowEscapes escapes(yaml);
  auto document = YamlDocument::Parse(escapes.Hide(yaml), kLibraryPath);
  if (!document) {
    ADD_FAILURE() << document.error().message;
    return nullptr;
  }
  auto held = std::make_unique<YamlDocument>(std::move(*document));
  escapes.Restore(held->mutable_scalar_bytes());
  return held;
}

// Member `key` of a mapping; nothing when `node` is no mapping or has no such key.
YamlNode Get(YamlNode node, std::string_view key) {
  if (!node.IsMapping()) return YamlNode();
  for (std::size_t i = 0; i < node.size(); ++i) {
    if (node.key(i).scalar() == key) return node.value(i);
  }
  return YamlNode();
}

std::string Str(YamlNode node) { return std::string(node.scalar()); }

double Number(YamlNode node) { return std::stod(Str(node)); }

std::vector<std::string> Strs(YamlNode node) {
  std::vector<std::string> texts;
  if (node.IsScalar()) texts.push_back(Str(node));  // a condition on its own
  for (std::size_t i = 0; node.IsSequence() && i < node.size(); ++i) {
    texts.push_back(Str(node.item(i)));
  }
  return texts;
}

YamlNode FindAction(YamlNode root, const std::string& name) {
  const YamlNode actions = Get(root, "actions");
  for (std::size_t i = 0; actions.IsSequence() && i < actions.size(); ++i) {
    if (Str(Get(actions.item(i), "name")) == name) return actions.item(i);
  }
  return YamlNode();
}

TEST(NaoLibraryYaml, ParsesWithTheDanceOfTable1) {
  const auto document = LoadLibraryYaml();
  ASSERT_NE(document, nullptr);
  const YamlNode root = document->root();
  EXPECT_EQ(Str(Get(Get(root, "robot"), "name")), "Dempster");
  const YamlNode dance = FindAction(root, "dance");
  ASSERT_TRUE(dance.IsMapping());
  const std::vector<std::string> expected = {
      "raise(arms)",   "lower(arms)", "look(left)", "look(right)",
      "look(forward)", "raise(arms)", "lower(arms)"};
  EXPECT_EQ(Strs(Get(dance, "steps")), expected);
  EXPECT_EQ(Strs(Get(dance, "pre")),
            (std::vector<std::string>{"down(arms)", "looking(forward)"}));
  EXPECT_EQ(Strs(Get(dance, "operating")), std::vector<std::string>{"standing(?actor)"});
  EXPECT_EQ(Strs(Get(dance, "post")), std::vector<std::string>{"danced(?actor)"});
  EXPECT_DOUBLE_EQ(Number(Get(Get(dance, "prior"), "mean")), 0.9);
  EXPECT_DOUBLE_EQ(Number(Get(Get(dance, "prior"), "strength")), 5.0);
  EXPECT_EQ(Str(Get(dance, "say")), "dance");
  const YamlNode types = Get(root, "types");
  EXPECT_EQ(Strs(Get(types, "bodypart")),
            (std::vector<std::string>{"arms", "leftarm", "rightarm"}));
  EXPECT_EQ(Strs(Get(types, "direction")),
            (std::vector<std::string>{"left", "right", "forward", "up", "down"}));
  EXPECT_EQ(Strs(Get(root, "beliefs")),
            (std::vector<std::string>{"down(arms)", "down(leftarm)", "down(rightarm)",
                                      "looking(forward)", "standing(self)"}));
}

TEST(NaoLibraryYaml, SayTemplatesGiveThePapersDescription) {
  const auto document = LoadLibraryYaml();
  ASSERT_NE(document, nullptr);
  const YamlNode root = document->root();
  EXPECT_EQ(Str(Get(FindAction(root, "raise"), "say")), "raise my ?part");
  EXPECT_EQ(Str(Get(FindAction(root, "lower"), "say")), "lower my ?part");
  EXPECT_EQ(Str(Get(FindAction(root, "look"), "say")), "look ?dir");
  EXPECT_EQ(Str(Get(FindAction(root, "stand"), "say")), "stand up");
  EXPECT_EQ(Str(Get(FindAction(root, "sit"), "say")), "sit down");
  EXPECT_EQ(Str(Get(FindAction(root, "detect"), "say")), "look for the ?object");
}

// Every primitive of the library is one the simulated body runs, and its
// duration_prior median is within 5 % of the ground truth's kinematic median. Why 5 %:
// each prior is the kinematic median from the action's usual start, rounded (stand
// and sit 2.0 s for 2.014 s: 0.7 %), and one prior serves every argument of an action
// (grasp's 3.07 s is the cup's, 1.8 % off the toy's; release's 1.53 s is 3.7 % off
// the toy's). 5 % in log seconds is a sixth of the priors' spread 0.3.
TEST(NaoLibraryYaml, PrimitivesMatchTheSimulatedBody) {
  const auto document = LoadLibraryYaml();
  ASSERT_NE(document, nullptr);
  const YamlNode root = document->root();
  const GroundTruth truth{SimulatedNaoOptions{}};
  const std::pair<const char*, const char*> examples[] = {
      {"raise", "raise(arms)"}, {"lower", "lower(arms)"}, {"look", "look(left)"},
      {"stand", "stand"},       {"sit", "sit"},           {"detect", "detect(ball)"}};
  for (const auto& [name, example] : examples) {
    const YamlNode action = FindAction(root, name);
    ASSERT_TRUE(action.IsMapping()) << name;
    EXPECT_EQ(Str(Get(action, "primitive")), "true") << name;
    const Signature signature = *Signature::Parse(example);
    ASSERT_TRUE(ParsePrimitive(signature)) << example;
    const double median_s = Number(Get(Get(action, "duration_prior"), "median_s"));
    EXPECT_NEAR(median_s, truth.MedianDurationS(signature, {}), 0.05 * median_s) << name;
    EXPECT_DOUBLE_EQ(Number(Get(Get(action, "duration_prior"), "spread")), 0.3) << name;
  }
}

TEST(NaoLibrary, LoadsThroughTheActionLibrary) {
  auto library = ActionLibrary::LoadFile(kLibraryPath);
  ASSERT_TRUE(library) << library.error().message;
  EXPECT_EQ(library->robot_name(), "Dempster");
  const std::vector<ScriptMatch> matches =
      library->FindByPostCondition(*Term::Parse("danced(self)"));
  ASSERT_EQ(matches.size(), 1u);
  const ActionScript& dance = *matches[0].script;
  EXPECT_EQ(dance.name, "dance");
  ASSERT_EQ(dance.steps.size(), 7u);
  const char* expected[] = {"raise(arms)",   "lower(arms)", "look(left)", "look(right)",
                            "look(forward)", "raise(arms)", "lower(arms)"};
  for (std::size_t i = 0; i < dance.steps.size(); ++i) {
    EXPECT_EQ(dance.steps[i].kind, Step::Kind::kAction);
    EXPECT_EQ(dance.steps[i].action.ToString(), expected[i]);
  }
  ASSERT_TRUE(dance.prior);
  EXPECT_DOUBLE_EQ(dance.prior->mean, 0.9);
  EXPECT_DOUBLE_EQ(dance.prior->strength, 5.0);

  auto raise = library->Find(*Term::Parse("raise(arms)"));
  ASSERT_TRUE(raise);
  EXPECT_EQ(raise->script->say, "raise my ?part");
  EXPECT_FALSE(library->Find(*Term::Parse("raise(tail)")));  // bodypart is closed
  EXPECT_EQ(library->initial_facts().size(), 5u);

  // The say templates of the steps give the paper's description (DESIGN.md section 6),
  // filling each ?variable with its binding: what the dialogue module will print.
  std::vector<std::string> clauses;
  for (const Step& step : dance.steps) {
    auto match = library->Find(step.action);
    ASSERT_TRUE(match) << step.action.ToString();
    std::string clause = match->script->say;
    for (const auto& [variable, value] : match->bindings) {
      const std::string placeholder = "?" + variable;
      for (std::size_t at = clause.find(placeholder); at != std::string::npos;
           at = clause.find(placeholder)) {
        clause.replace(at, placeholder.size(),
                       Substitute(value, match->bindings).ToString());
      }
    }
    clauses.push_back("I " + clause);
  }
  std::string description = "To " + dance.say + ", ";
  for (std::size_t i = 0; i < clauses.size(); ++i) {
    if (i > 0) description += i + 1 == clauses.size() ? ", and " : ", ";
    description += clauses[i];
  }
  description += ".";
  EXPECT_EQ(
      description,
      "To dance, I raise my arms, I lower my arms, I look left, I look right, I look "
      "forward, I raise my arms, and I lower my arms.");

  // Every primitive carries the duration prior the estimators start from.
  for (const ActionScript& script : library->scripts()) {
    if (!script.primitive) continue;
    EXPECT_TRUE(script.duration_prior) << script.name;
  }
}

TEST(NaoDemoScript, HoldsThePapersHumanLinesAndDirectives) {
  std::ifstream file(kScriptPath);
  ASSERT_TRUE(file) << kScriptPath;
  std::vector<std::string> lines;  // Human lines and directives, in order
  int comments = 0;
  for (std::string line; std::getline(file, line);) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      ++comments;
      continue;
    }
    lines.push_back(line);
  }
  const std::vector<std::string> expected = {
      "Human: Hello Dempster.",
      "Human: Do you know how to dance?",
      "Human: Describe how to dance.",
      "Human: What is the probability that you can dance?",
      "Human: Please dance.",
      "@after look(left)",
      "Human: Pause.",
      "Human: What is the current step of dance?",
      "Human: What is the previous step of dance?",
      "Human: What is the next step of dance?",
      "Human: Resume.",
      "@wait done",
      "Human: What is the probability that you can dance?",
  };
  EXPECT_EQ(lines, expected);
  EXPECT_GE(comments, 3);
  std::ifstream again(kScriptPath);
  std::stringstream text;
  text << again.rdbuf();
  for (const char* part : {"priori", "situ", "posteriori"}) {
    EXPECT_NE(text.str().find(part), std::string::npos) << part;
  }
}

}  // namespace
}  // namespace selfassess
