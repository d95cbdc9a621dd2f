// The Nao action library file and the demo script: parsed directly with yaml-cpp, then
// through the ActionLibrary loader, and checked against the simulated body.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "model/action_library.h"
#include "nao/ground_truth.h"
#include "nao/motion.h"

namespace selfassess {
namespace {

const std::string kLibraryPath =
    std::string(SELFASSESS_SOURCE_DIR) + "/nao/library/nao.yaml";
const std::string kScriptPath = std::string(SELFASSESS_SOURCE_DIR) + "/nao/demo.script";

// yaml-cpp 0.7 ends a plain scalar at '?' inside a flow collection, so
// [standing(?actor)] -- valid YAML 1.2 and the format of DESIGN.md section 4 -- is an
// "unknown token" to it. Like the ActionLibrary loader, the test hides each '?' that
// starts a variable behind a control byte before parsing and restores it in scalars.
constexpr char kQuestion = '\x01';

YAML::Node LoadLibraryYaml() {
  std::ifstream file(kLibraryPath);
  std::stringstream text;
  text << file.rdbuf();
  std::string yaml = text.str();
  EXPECT_EQ(yaml.find(kQuestion), std::string::npos);
  for (std::size_t i = 0; i + 1 < yaml.size(); ++i) {
    if (yaml[i] == '?' && std::isalpha(static_cast<unsigned char>(yaml[i + 1]))) {
      yaml[i] = kQuestion;
    }
  }
  return YAML::Load(yaml);
}

std::string Str(const YAML::Node& node) {
  std::string text = node.as<std::string>();
  std::replace(text.begin(), text.end(), kQuestion, '?');
  return text;
}

std::vector<std::string> Strs(const YAML::Node& node) {
  std::vector<std::string> texts;
  for (const YAML::Node& item : node) texts.push_back(Str(item));
  return texts;
}

YAML::Node FindAction(const YAML::Node& root, const std::string& name) {
  for (const YAML::Node& action : root["actions"]) {
    if (Str(action["name"]) == name) return action;
  }
  return YAML::Node();
}

TEST(NaoLibraryYaml, ParsesWithTheDanceOfTable1) {
  YAML::Node root;
  ASSERT_NO_THROW(root = LoadLibraryYaml());
  EXPECT_EQ(Str(root["robot"]["name"]), "Dempster");
  const YAML::Node dance = FindAction(root, "dance");
  ASSERT_TRUE(dance.IsMap());
  const std::vector<std::string> expected = {
      "raise(arms)",   "lower(arms)", "look(left)", "look(right)",
      "look(forward)", "raise(arms)", "lower(arms)"};
  EXPECT_EQ(Strs(dance["steps"]), expected);
  EXPECT_EQ(Strs(dance["pre"]),
            (std::vector<std::string>{"down(arms)", "looking(forward)"}));
  EXPECT_EQ(Strs(dance["operating"]), std::vector<std::string>{"standing(?actor)"});
  EXPECT_EQ(Strs(dance["post"]), std::vector<std::string>{"danced(?actor)"});
  EXPECT_DOUBLE_EQ(dance["prior"]["mean"].as<double>(), 0.9);
  EXPECT_DOUBLE_EQ(dance["prior"]["strength"].as<double>(), 5.0);
  EXPECT_EQ(Str(dance["say"]), "dance");
  EXPECT_EQ(Strs(root["types"]["bodypart"]),
            (std::vector<std::string>{"arms", "leftarm", "rightarm"}));
  EXPECT_EQ(Strs(root["types"]["direction"]),
            (std::vector<std::string>{"left", "right", "forward", "up", "down"}));
  EXPECT_EQ(Strs(root["beliefs"]),
            (std::vector<std::string>{"down(arms)", "down(leftarm)", "down(rightarm)",
                                      "looking(forward)", "standing(self)"}));
}

TEST(NaoLibraryYaml, SayTemplatesGiveThePapersDescription) {
  const YAML::Node root = LoadLibraryYaml();
  EXPECT_EQ(Str(FindAction(root, "raise")["say"]), "raise my ?part");
  EXPECT_EQ(Str(FindAction(root, "lower")["say"]), "lower my ?part");
  EXPECT_EQ(Str(FindAction(root, "look")["say"]), "look ?dir");
  EXPECT_EQ(Str(FindAction(root, "stand")["say"]), "stand up");
  EXPECT_EQ(Str(FindAction(root, "sit")["say"]), "sit down");
  EXPECT_EQ(Str(FindAction(root, "detect")["say"]), "look for the ?object");
}

// Every primitive of the library is one the simulated body runs, and its
// duration_prior median is within 5 % of the ground truth's kinematic median. Why 5 %:
// each prior is the kinematic median from the action's usual start, rounded (stand
// and sit 2.0 s for 2.014 s: 0.7 %), and one prior serves every argument of an action
// (grasp's 3.07 s is the cup's, 1.8 % off the toy's; release's 1.53 s is 3.7 % off
// the toy's). 5 % in log seconds is a sixth of the priors' spread 0.3.
TEST(NaoLibraryYaml, PrimitivesMatchTheSimulatedBody) {
  const YAML::Node root = LoadLibraryYaml();
  const GroundTruth truth{SimulatedNaoOptions{}};
  const std::pair<const char*, const char*> examples[] = {
      {"raise", "raise(arms)"}, {"lower", "lower(arms)"}, {"look", "look(left)"},
      {"stand", "stand"},       {"sit", "sit"},           {"detect", "detect(ball)"}};
  for (const auto& [name, example] : examples) {
    const YAML::Node action = FindAction(root, name);
    ASSERT_TRUE(action.IsMap()) << name;
    EXPECT_TRUE(action["primitive"].as<bool>()) << name;
    const Signature signature = *Signature::Parse(example);
    ASSERT_TRUE(ParsePrimitive(signature)) << example;
    const double median_s = action["duration_prior"]["median_s"].as<double>();
    EXPECT_NEAR(median_s, truth.MedianDurationS(signature, {}), 0.05 * median_s) << name;
    EXPECT_DOUBLE_EQ(action["duration_prior"]["spread"].as<double>(), 0.3) << name;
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
