// The executor's control steps (DESIGN.md section 4) run for real through the
// GoalManager: if (by the beliefs or by an observation), retry, repeat, choose, nested
// ones, pause / resume / cancel inside them, and the tree each one grows.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "goalmgr/goal_manager.h"
#include "tests/support/fake_robot.h"
#include "tests/support/recording_observer.h"
#include "tests/support/test_library.h"

namespace selfassess {
namespace {

using testing::ElementsAre;
using testing::HasSubstr;
using testing_support::FakeRobot;
using testing_support::RecordingObserver;

Term T(std::string_view text) { return *Term::Parse(text); }

constexpr std::string_view kControlLibraryYaml = R"(robot:
  name: Dempster
types:
  direction: [left, right, forward]
  thing: [door, person, ball]
beliefs: [looking(forward), standing(self)]
actions:
  - name: look
    args: [?dir:direction]
    primitive: true
    post: [not(looking(?any)), looking(?dir)]
    say: look ?dir
  - name: detect
    args: [?o:thing]
    primitive: true
    post: [seen(?o)]
    say: detect the ?o
  - name: walk
    primitive: true
    say: walk
  - name: wave
    primitive: true
    say: wave
  - name: kick
    primitive: true
    fail_post: [missed(ball)]
    say: kick the ball
  - name: push
    args: [?x:thing]
    primitive: true
    say: push the ?x
  - name: open
    args: [?x:thing]
    primitive: true
    post: [open(?x)]
    say: open the ?x
  - name: fall
    primitive: true
    post: [not(standing(?actor))]
    say: fall over
  - name: greet
    steps:
      - if: [blocked(door)]
        then: [push(door)]
        else: [open(door)]
      - wave
    say: greet
  - name: greet_if_seen
    steps:
      - if: [seen(person)]
        then: wave
      - walk
    say: greet whoever I have seen
  - name: approach
    steps:
      - look(forward)
      - if: [far(person)]
        p: 0.3
        then: [walk, wave]
        else: [wave]
    say: approach
  - name: approach_seen
    steps:
      - if: [far(person), seen(person)]
        p: 0.5
        then: [walk]
        else: [wave]
    say: approach whoever I see
  - name: score
    steps:
      - retry: kick
        attempts: 3
      - wave
    say: score a goal
  - name: wave_three
    steps:
      - repeat: wave
        times: 3
    say: wave three times
  - name: wave_none
    steps:
      - repeat: [wave]
        times: 0
      - walk
    say: wave no times
  - name: pass_door
    steps:
      - choose:
          - [push(door), walk]
          - [open(door), walk]
    post: [through(door)]
    say: pass the door
  - name: pass_door_persistently
    steps:
      - choose:
          - [open(door)]
          - retry: push(door)
            attempts: 3
    post: [through(door)]
    say: pass the door one way or another
  - name: pass_door_fast
    steps:
      - choose:
          - [push(door), walk]
          - [open(door), walk]
        by: duration
    say: pass the door quickly
  - name: patrol
    steps:
      - repeat:
          - look(left)
          - retry: detect(ball)
            attempts: 2
          - if: [seen(ball)]
            then: [kick]
            else: [wave]
        times: 2
    say: patrol
  - name: tumble
    operating: [standing(?actor)]
    steps:
      - repeat: [wave, fall]
        times: 2
    say: tumble
)";

ActionLibrary LoadControlLibrary() {
  auto library = ActionLibrary::LoadString(kControlLibraryYaml, "control.yaml");
  EXPECT_TRUE(library.has_value()) << library.error().message;
  SELFASSESS_CHECK(library.has_value());
  return std::move(*library);
}

// One goal run to the end over a library of the test's own (`yaml`, reported as
// `name`), with its initial beliefs, a fresh robot (1 s per primitive) and no
// experience.
struct OwnLibraryRun {
  OwnLibraryRun(std::string_view yaml, std::string_view name, std::string_view target)
      : library(Load(yaml, name)),
        manager(library, *library.MakeInitialBeliefs(), model, robot, clock),
        id(*manager.Submit(T(target))) {
    manager.RunUntilIdle();
  }
  static ActionLibrary Load(std::string_view yaml, std::string_view name) {
    auto library = ActionLibrary::LoadString(yaml, name);
    EXPECT_TRUE(library.has_value()) << library.error().message;
    SELFASSESS_CHECK(library.has_value());
    return std::move(*library);
  }

  ActionLibrary library;
  VirtualClock clock;
  FakeRobot robot{clock, 1.0};
  PerformanceModel model;
  GoalManager manager;
  GoalId id;
};

class ControlStepsTest : public testing::Test {
 protected:
  ControlStepsTest() : library_(LoadControlLibrary()), robot_(clock_, 1.0) {}

  // Builds the manager over the library's beliefs plus `facts`.
  GoalManager& Manager(const std::vector<std::string>& facts = {},
                       GoalManagerOptions options = {}) {
    BeliefStore beliefs = *library_.MakeInitialBeliefs();
    for (const std::string& fact : facts) EXPECT_TRUE(beliefs.Assert(T(fact)));
    manager_ = std::make_unique<GoalManager>(library_, std::move(beliefs), model_, robot_,
                                             clock_, std::move(options));
    manager_->AddObserver(&observer_);
    return *manager_;
  }

  GoalId SubmitOrDie(std::string_view target) {
    auto id = manager_->Submit(T(target));
    EXPECT_TRUE(id.has_value()) << id.error().message;
    return id.value_or(0);
  }

  GoalStatus StatusOf(GoalId id) { return manager_->GetGoal(id)->status; }

  ExecutionTree TreeOf(GoalId id) {
    auto tree = manager_->TreeOf(id);
    EXPECT_TRUE(tree.has_value());
    return tree.value_or(ExecutionTree());
  }

  // The first node (in creation order) with this label, or kNoNode.
  static NodeId FindLabel(const ExecutionTree& tree, std::string_view label) {
    for (const ExecutionNode& node : tree.nodes()) {
      if (node.label == label) return node.id;
    }
    return kNoNode;
  }
  // The index-th step child of `id`. A test failure when there is none; `id` itself is
  // returned then, so that the assertions that follow fail instead of crashing.
  static NodeId StepChild(const ExecutionTree& tree, NodeId id, std::size_t index) {
    std::vector<NodeId> steps = tree.StepChildren(id);
    if (index < steps.size()) return steps[index];
    ADD_FAILURE() << "node " << id << " has " << steps.size() << " steps, not "
                  << index + 1;
    return id;
  }
  // The labels, or action texts, of a node's step children.
  static std::vector<std::string> StepTexts(const ExecutionTree& tree, NodeId id) {
    std::vector<std::string> texts;
    for (NodeId child : tree.StepChildren(id)) {
      const ExecutionNode& node = tree.node(child);
      texts.push_back(node.kind == ExecutionNode::Kind::kControl
                          ? node.label
                          : node.action.ToString());
    }
    return texts;
  }
  static bool HasAction(const ExecutionTree& tree, std::string_view action) {
    return std::any_of(
        tree.nodes().begin(), tree.nodes().end(), [&](const ExecutionNode& node) {
          return node.kind == ExecutionNode::Kind::kAction && node.action == T(action);
        });
  }

  const CellStats* Cells(std::string_view signature) {
    const SignatureCells* cells = model_.Find(*Signature::Parse(signature));
    return cells ? &cells->total : nullptr;
  }

  void RecordRuns(std::string_view signature, Outcome outcome, int count,
                  double duration_s) {
    for (int i = 0; i < count; ++i) {
      ASSERT_TRUE(model_.Record(
          Observation{*Signature::Parse(signature), {}, outcome, duration_s}));
    }
  }

  std::vector<std::string> SignatureKeys() const {
    std::vector<std::string> keys;
    for (const Signature& signature : model_.Signatures())
      keys.push_back(signature.key());
    return keys;
  }

  int ExecutionsOf(std::string_view signature) {
    return static_cast<int>(
        std::count_if(observer_.executions.begin(), observer_.executions.end(),
                      [&](const Observation& observation) {
                        return observation.signature.key() == signature;
                      }));
  }

  ActionLibrary library_;
  VirtualClock clock_;
  FakeRobot robot_;
  PerformanceModel model_;
  RecordingObserver observer_;
  std::unique_ptr<GoalManager> manager_;
};

// ---- if ------------------------------------------------------------------------------

TEST_F(ControlStepsTest, IfDecidedByTheBeliefsTakesTheThenBranch) {
  Manager({"blocked(door)"});
  GoalId id = SubmitOrDie("greet");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("push(door)", "wave"));
  EXPECT_TRUE(robot_.observed().empty()) << "an if without p: is not observed";
  ExecutionTree tree = TreeOf(id);
  EXPECT_THAT(StepTexts(tree, tree.root()), ElementsAre("if", "wave"));
  NodeId if_node = StepChild(tree, tree.root(), 0);
  const ExecutionNode& node = tree.node(if_node);
  EXPECT_EQ(node.kind, ExecutionNode::Kind::kControl);
  EXPECT_EQ(node.status, ActionStatus::kSucceeded);
  EXPECT_EQ(node.action,
            Term::String(library_.FindByName("greet", 0)->steps[0].ToString()));
  ASSERT_EQ(node.children.size(), 2u);
  const ExecutionNode& check = tree.node(node.children[0]);
  EXPECT_EQ(check.kind, ExecutionNode::Kind::kCondition);
  EXPECT_EQ(check.label, "if");
  EXPECT_EQ(check.status, ActionStatus::kSucceeded);
  EXPECT_THAT(check.conditions, ElementsAre(T("blocked(door)")));
  EXPECT_THAT(StepTexts(tree, if_node), ElementsAre("push(door)"));
  EXPECT_FALSE(HasAction(tree, "open(door)")) << "the branch not taken creates no nodes";
  EXPECT_THAT(node.justification.text, HasSubstr("blocked(door) held (by the beliefs)"));
  EXPECT_EQ(model_.Find(*Signature::Parse("blocked(door)")), nullptr);
}

TEST_F(ControlStepsTest, IfDecidedByTheBeliefsTakesTheElseBranch) {
  Manager();
  GoalId id = SubmitOrDie("greet");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("open(door)", "wave"));
  ExecutionTree tree = TreeOf(id);
  NodeId if_node = StepChild(tree, tree.root(), 0);
  EXPECT_THAT(StepTexts(tree, if_node), ElementsAre("open(door)"));
  const ExecutionNode& check = tree.node(tree.node(if_node).children[0]);
  EXPECT_EQ(check.status, ActionStatus::kFailed);
  EXPECT_EQ(check.justification.reason, Justification::Reason::kConditionFalse);
  EXPECT_EQ(check.justification.condition, T("blocked(door)"));
  EXPECT_FALSE(HasAction(tree, "push(door)"));
  EXPECT_TRUE(*manager_->Beliefs().Holds(T("open(door)")))
      << "the else branch's post applied";
}

TEST_F(ControlStepsTest, AFalseIfWithoutElseSucceedsAtOnce) {
  Manager();
  GoalId id = SubmitOrDie("greet_if_seen");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("walk"));
  ExecutionTree tree = TreeOf(id);
  NodeId if_node = StepChild(tree, tree.root(), 0);
  EXPECT_EQ(tree.node(if_node).status, ActionStatus::kSucceeded);
  EXPECT_TRUE(tree.StepChildren(if_node).empty());
  EXPECT_THAT(tree.node(if_node).justification.text, HasSubstr("no else branch"));
}

TEST_F(ControlStepsTest, AnObservedConditionThatHoldsIsRecordedAndAsserted) {
  Manager();
  robot_.SetObservation("far(person)", true);
  GoalId id = SubmitOrDie("approach");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("look(forward)", "walk", "wave"));
  EXPECT_THAT(robot_.observed(), ElementsAre("far(person)"));
  const CellStats* far = Cells("far(person)");
  ASSERT_NE(far, nullptr) << "the observation is recorded like an action";
  EXPECT_EQ(far->successes, 1.0);
  EXPECT_EQ(far->failures, 0.0);
  EXPECT_EQ(ExecutionsOf("far(person)"), 1);
  for (const Observation& observation : observer_.executions) {
    if (observation.signature.key() == "far(person)") {
      EXPECT_EQ(observation.outcome, Outcome::kSuccess);
      EXPECT_DOUBLE_EQ(*observation.duration_s, 0.0);
    }
  }
  EXPECT_TRUE(*manager_->Beliefs().Holds(T("far(person)")))
      << "asserted into the beliefs";
  ExecutionTree tree = TreeOf(id);
  NodeId if_node = StepChild(tree, tree.root(), 1);
  EXPECT_THAT(StepTexts(tree, if_node), ElementsAre("walk", "wave"));
  EXPECT_THAT(tree.node(tree.node(if_node).children[0]).justification.text,
              HasSubstr("observed by the robot"));
}

TEST_F(ControlStepsTest, AnObservedConditionOverridesTheBeliefsAndIsRetracted) {
  Manager({"far(person)"});  // believed, but the robot sees otherwise
  robot_.SetObservation("far(person)", false);
  GoalId id = SubmitOrDie("approach");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("look(forward)", "wave"));
  const CellStats* far = Cells("far(person)");
  ASSERT_NE(far, nullptr);
  EXPECT_EQ(far->failures, 1.0);
  EXPECT_EQ(far->successes, 0.0);
  EXPECT_FALSE(*manager_->Beliefs().Holds(T("far(person)")))
      << "retracted from the beliefs";
}

TEST_F(ControlStepsTest, AnUnobservableConditionIsDecidedByTheBeliefsAndNotRecorded) {
  Manager({"far(person)"});
  GoalId id = SubmitOrDie("approach");  // FakeRobot::Observe answers nullopt
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.observed(), ElementsAre("far(person)")) << "the robot was asked";
  EXPECT_THAT(robot_.calls(), ElementsAre("look(forward)", "walk", "wave"));
  EXPECT_EQ(model_.Find(*Signature::Parse("far(person)")), nullptr);
  EXPECT_EQ(ExecutionsOf("far(person)"), 0);
  ExecutionTree tree = TreeOf(id);
  NodeId if_node = StepChild(tree, tree.root(), 1);
  EXPECT_THAT(tree.node(tree.node(if_node).children[0]).justification.text,
              HasSubstr("by the beliefs"));
}

TEST_F(ControlStepsTest, AnObservedConjunctionIsRecordedAsAnd) {
  Manager({"seen(person)"});
  robot_.SetObservation("far(person)", true);
  robot_.SetObservation("seen(person)", false);
  GoalId id = SubmitOrDie("approach_seen");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.observed(), ElementsAre("far(person)", "seen(person)"));
  EXPECT_THAT(robot_.calls(), ElementsAre("wave"));
  const CellStats* both = Cells("and(far(person),seen(person))");
  ASSERT_NE(both, nullptr);
  EXPECT_EQ(both->failures, 1.0);
  EXPECT_EQ(model_.Find(*Signature::Parse("far(person)")), nullptr)
      << "a conjunction is recorded as one signature";
  BeliefStore beliefs = manager_->Beliefs();
  EXPECT_TRUE(*beliefs.Holds(T("far(person)")));
  EXPECT_FALSE(*beliefs.Holds(T("seen(person)")));
}

TEST_F(ControlStepsTest, APartlyObservedConjunctionFallsBackToTheBeliefs) {
  Manager({"far(person)", "seen(person)"});
  robot_.SetObservation("far(person)", false);  // seen(person) stays unobservable
  GoalId id = SubmitOrDie("approach_seen");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("walk")) << "the beliefs say both hold";
  EXPECT_EQ(model_.size(), 2u) << "walk and approach_seen; nothing for the condition";
  EXPECT_EQ(model_.Find(*Signature::Parse("and(far(person),seen(person))")), nullptr);
  EXPECT_TRUE(*manager_->Beliefs().Holds(T("far(person)")))
      << "nothing asserted or retracted";
}

// Regression: an if whose condition cannot be evaluated (the beliefs' resolution depth
// runs out) used to fail as kPreconditionFailed; it fails with kConditionError.
TEST(ControlStepsIf, AConditionThatCannotBeEvaluatedFailsTheIfWithAConditionError) {
  constexpr std::string_view kYaml = R"yaml(robot:
  name: Dempster
beliefs: [standing(self)]
rules: ["endless(?x) :- endless(?x)"]
actions:
  - name: wave
    primitive: true
    say: wave
  - name: wave_if_endless
    steps:
      - if: [endless(door)]
        then: [wave]
    say: wave if the door is endless
  - name: wave_when_endless
    pre: [endless(door)]
    steps: [wave]
    say: wave when the door is endless
)yaml";
  OwnLibraryRun run(kYaml, "endless.yaml", "wave_if_endless");
  GoalManager& manager = run.manager;
  const FakeRobot& robot = run.robot;
  const GoalId id = run.id;
  EXPECT_EQ(manager.GetGoal(id)->status, GoalStatus::kFailed);
  EXPECT_TRUE(robot.calls().empty());
  auto tree = manager.TreeOf(id);
  ASSERT_TRUE(tree);
  const ExecutionNode& if_node = tree->node(tree->StepChildren(tree->root()).front());
  EXPECT_EQ(if_node.status, ActionStatus::kFailed);
  EXPECT_EQ(if_node.justification.reason, Justification::Reason::kConditionError);
  EXPECT_THAT(if_node.justification.text, HasSubstr("could not be evaluated"));
  ASSERT_FALSE(if_node.children.empty());
  const ExecutionNode& check = tree->node(if_node.children.front());
  EXPECT_EQ(check.label, "if");
  EXPECT_EQ(check.justification.reason, Justification::Reason::kConditionError);
  EXPECT_EQ(ToString(Justification::Reason::kConditionError), "condition-error");

  // A pre-condition check that cannot be evaluated: the check node says so; the action
  // still fails because its pre-condition was not established.
  GoalId guarded = *manager.Submit(T("wave_when_endless"));
  manager.RunUntilIdle();
  EXPECT_EQ(manager.GetGoal(guarded)->status, GoalStatus::kFailed);
  auto guarded_tree = manager.TreeOf(guarded);
  ASSERT_TRUE(guarded_tree);
  const ExecutionNode& root = guarded_tree->node(guarded_tree->root());
  EXPECT_EQ(root.justification.reason, Justification::Reason::kPreconditionFailed);
  ASSERT_FALSE(root.children.empty());
  const ExecutionNode& pre = guarded_tree->node(root.children.back());
  EXPECT_EQ(pre.label, "pre");
  EXPECT_EQ(pre.justification.reason, Justification::Reason::kConditionError);
  EXPECT_THAT(pre.justification.text, HasSubstr("could not be evaluated"));
}

// ---- retry ---------------------------------------------------------------------------

TEST_F(ControlStepsTest, RetrySucceedsOnTheSecondAttempt) {
  Manager();
  robot_.QueueOutcome("kick", Outcome::kFailure, 0.5, "the ball rolled away");
  GoalId id = SubmitOrDie("score");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("kick", "kick", "wave"));
  ExecutionTree tree = TreeOf(id);
  NodeId retry = StepChild(tree, tree.root(), 0);
  EXPECT_EQ(tree.node(retry).label, "retry 3");
  EXPECT_EQ(tree.node(retry).status, ActionStatus::kSucceeded);
  EXPECT_THAT(tree.node(retry).justification.text, HasSubstr("attempt 2 of 3 succeeded"));
  EXPECT_THAT(StepTexts(tree, retry), ElementsAre("attempt 1", "attempt 2"));
  std::vector<NodeId> attempts = tree.StepChildren(retry);
  ASSERT_EQ(attempts.size(), 2u);
  EXPECT_EQ(tree.node(attempts[0]).status, ActionStatus::kFailed);
  EXPECT_EQ(tree.node(attempts[1]).status, ActionStatus::kSucceeded);
  EXPECT_THAT(StepTexts(tree, attempts[0]), ElementsAre("kick"));
  EXPECT_THAT(StepTexts(tree, attempts[1]), ElementsAre("kick"));
  EXPECT_EQ(Cells("kick")->failures, 1.0);
  EXPECT_EQ(Cells("kick")->successes, 1.0);
  EXPECT_THAT(SignatureKeys(), ElementsAre("kick", "score", "wave"))
      << "control and group nodes are not executions";
  EXPECT_TRUE(*manager_->Beliefs().Holds(T("missed(ball)")))
      << "the failed attempt's failure post-conditions stay applied";
}

TEST_F(ControlStepsTest, RetryFailsWhenEveryAttemptFails) {
  Manager();
  for (int i = 0; i < 3; ++i) {
    robot_.QueueOutcome("kick", Outcome::kFailure, 0.5, "the ball rolled away");
  }
  GoalId id = SubmitOrDie("score");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kFailed);
  EXPECT_THAT(robot_.calls(), ElementsAre("kick", "kick", "kick"));
  ExecutionTree tree = TreeOf(id);
  NodeId retry = StepChild(tree, tree.root(), 0);
  EXPECT_EQ(tree.node(retry).status, ActionStatus::kFailed);
  EXPECT_EQ(
      tree.node(retry).justification.text,
      "all 3 attempts failed; the last: step 1 (kick) failed: the ball rolled away");
  EXPECT_EQ(tree.StepChildren(retry).size(), 3u);
  NodeId wave = StepChild(tree, tree.root(), 1);
  EXPECT_EQ(tree.node(wave).status, ActionStatus::kCanceled);
  EXPECT_EQ(tree.node(wave).justification.reason, Justification::Reason::kNotRun);
  EXPECT_THAT(manager_->GetGoal(id)->justification, HasSubstr("all 3 attempts failed"));
  EXPECT_EQ(Cells("kick")->failures, 3.0);
  EXPECT_EQ(Cells("score")->failures, 1.0);
}

// ---- repeat --------------------------------------------------------------------------

TEST_F(ControlStepsTest, RepeatRunsItsBodyExactlyNTimes) {
  Manager();
  GoalId id = SubmitOrDie("wave_three");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_EQ(robot_.CallCount("wave"), 3);
  EXPECT_EQ(Cells("wave")->successes, 3.0);
  EXPECT_EQ(ExecutionsOf("wave"), 3);
  ExecutionTree tree = TreeOf(id);
  NodeId repeat = StepChild(tree, tree.root(), 0);
  EXPECT_EQ(tree.node(repeat).label, "repeat 3");
  EXPECT_THAT(StepTexts(tree, repeat), ElementsAre("run 1", "run 2", "run 3"));
  EXPECT_THAT(tree.node(repeat).justification.text, HasSubstr("all 3 runs succeeded"));
  EXPECT_EQ(tree.node(StepChild(tree, StepChild(tree, repeat, 2), 0)).depth,
            3);  // wave_three > repeat > run > wave
}

TEST_F(ControlStepsTest, RepeatZeroTimesSucceedsAtOnce) {
  Manager();
  GoalId id = SubmitOrDie("wave_none");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("walk"));
  ExecutionTree tree = TreeOf(id);
  NodeId repeat = StepChild(tree, tree.root(), 0);
  EXPECT_EQ(tree.node(repeat).status, ActionStatus::kSucceeded);
  EXPECT_TRUE(tree.node(repeat).children.empty());
}

TEST_F(ControlStepsTest, RepeatStopsAtTheFirstFailedRun) {
  Manager();
  robot_.QueueOutcome("wave", Outcome::kSuccess, 1.0);
  robot_.QueueOutcome("wave", Outcome::kFailure, 1.0, "the arm is stuck");
  GoalId id = SubmitOrDie("wave_three");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kFailed);
  EXPECT_EQ(robot_.CallCount("wave"), 2);
  ExecutionTree tree = TreeOf(id);
  NodeId repeat = StepChild(tree, tree.root(), 0);
  EXPECT_THAT(StepTexts(tree, repeat), ElementsAre("run 1", "run 2"));
  EXPECT_THAT(tree.node(repeat).justification.text,
              HasSubstr("run 2 of 3 failed: step 1 (wave) failed: the arm is stuck"));
  EXPECT_EQ(Cells("wave")->successes, 1.0);
  EXPECT_EQ(Cells("wave")->failures, 1.0);
}

// ---- choose --------------------------------------------------------------------------

TEST_F(ControlStepsTest, ChooseBySuccessTakesTheFirstOnATie) {
  Manager();
  GoalId id = SubmitOrDie("pass_door");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("push(door)", "walk"));
  ExecutionTree tree = TreeOf(id);
  NodeId choose = StepChild(tree, tree.root(), 0);
  EXPECT_EQ(tree.node(choose).label, "choose by success");
  EXPECT_THAT(StepTexts(tree, choose), ElementsAre("alternative 1"));
}

TEST_F(ControlStepsTest, ChooseBySuccessTakesTheAlternativeWithBetterExperience) {
  RecordRuns("push(door)", Outcome::kFailure, 6, 1.0);
  RecordRuns("push(door)", Outcome::kSuccess, 2, 1.0);
  RecordRuns("open(door)", Outcome::kSuccess, 8, 1.0);
  Manager();
  GoalId id = SubmitOrDie("pass_door");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("open(door)", "walk"));
  ExecutionTree tree = TreeOf(id);
  NodeId choose = StepChild(tree, tree.root(), 0);
  EXPECT_THAT(StepTexts(tree, choose), ElementsAre("alternative 2"));
  NodeId group = StepChild(tree, choose, 0);
  EXPECT_THAT(StepTexts(tree, group), ElementsAre("open(door)", "walk"));
  EXPECT_FALSE(HasAction(tree, "push(door)"));
  // walk has no data: 0.5 in both products. push(door) Beta(3, 7) 0.3; open(door) 0.9.
  EXPECT_THAT(tree.node(choose).justification.text,
              HasSubstr("alternative 2 of 2 (by success: 0.15 vs 0.45)"));
}

// The choice is the plan assessment's: a retry inside an alternative counts with its
// attempts, 1 - (1 - p)^3, not as an unknown step.
TEST_F(ControlStepsTest, ChooseBySuccessAssessesControlStepsInsideAnAlternative) {
  RecordRuns("open(door)", Outcome::kSuccess, 7, 1.0);  // Beta(8, 2): 0.8
  RecordRuns("open(door)", Outcome::kFailure, 1, 1.0);
  RecordRuns("push(door)", Outcome::kSuccess, 3, 1.0);  // Beta(4, 4): 0.5
  RecordRuns("push(door)", Outcome::kFailure, 3, 1.0);
  Manager();
  GoalId id = SubmitOrDie("pass_door_persistently");
  manager_->RunUntilIdle();
  ExecutionTree tree = TreeOf(id);
  NodeId choose = StepChild(tree, tree.root(), 0);
  EXPECT_THAT(StepTexts(tree, choose), ElementsAre("alternative 2"));
  // E[1 - (1 - p)^3] for p ~ Beta(4, 4): 1 - E[(1 - p)^3] = 1 - (4 * 5 * 6) / (8 * 9 * 10)
  // = 1 - 1/6 = 0.8333.
  EXPECT_THAT(tree.node(choose).justification.text,
              HasSubstr("alternative 2 of 2 (by success: 0.80 vs 0.83)"));
}

// A state goal goes to the achiever the plan assessment rates highest, control steps
// included: with no experience, pass_door is max(0.5 * 0.5, 0.5 * 0.5) = 0.25 and
// pass_door_persistently max(0.5, 1 - E[(1 - p)^3]) = max(0.5, 1 - 1/4) = 0.75.
TEST_F(ControlStepsTest, AStateGoalGoesToTheAchieverWithTheBestAssessedPlan) {
  Manager();
  GoalId id = SubmitOrDie("through(door)");
  EXPECT_EQ(manager_->GetGoal(id)->action, T("pass_door_persistently"));
}

TEST_F(ControlStepsTest, ChooseByDurationTakesTheFasterAlternative) {
  RecordRuns("push(door)", Outcome::kSuccess, 5, 8.0);
  RecordRuns("open(door)", Outcome::kSuccess, 5, 2.0);
  Manager();
  GoalId id = SubmitOrDie("pass_door_fast");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("open(door)", "walk"));
  ExecutionTree tree = TreeOf(id);
  NodeId choose = StepChild(tree, tree.root(), 0);
  EXPECT_EQ(tree.node(choose).label, "choose by duration");
  EXPECT_THAT(tree.node(choose).justification.text,
              HasSubstr("alternative 2 of 2 (by duration: "));
}

// An alternative that never succeeds in the ranking's simulation has no time given
// success: its figure reads "unknown", not "inf s".
TEST(ControlStepsChoose, AnAlternativeThatNeverSucceedsHasAnUnknownTime) {
  constexpr std::string_view kYaml = R"yaml(robot:
  name: Dempster
actions:
  - name: jam
    primitive: true
    prior: {mean: 0.000001, strength: 1000000}  # the ranges' ends: p ~ 1e-6
    say: jam
  - name: walk
    primitive: true
    say: walk
  - name: leave
    steps:
      - choose:
          - [jam]
          - [walk]
        by: duration
    say: leave
)yaml";
  OwnLibraryRun run(kYaml, "jam.yaml", "leave");
  auto tree = run.manager.TreeOf(run.id);
  ASSERT_TRUE(tree);
  const NodeId choose = tree->StepChildren(tree->root()).front();
  EXPECT_THAT(tree->node(choose).justification.text,
              HasSubstr("alternative 2 of 2 (by duration: unknown vs "));
  EXPECT_THAT(tree->node(choose).justification.text, Not(HasSubstr("inf")));
}

TEST_F(ControlStepsTest, ACustomChooseCallbackIsHonoured) {
  RecordRuns("push(door)", Outcome::kSuccess, 8, 1.0);  // the default would pick push
  GoalManagerOptions options;
  int calls = 0;
  options.choose_alternative = [&](const Step& step, const Bindings& bindings,
                                   const Context& context) {
    ++calls;
    EXPECT_EQ(step.kind, Step::Kind::kChoose);
    EXPECT_EQ(step.alternatives.size(), 2u);
    EXPECT_EQ(bindings.at("actor"), T("self"));
    EXPECT_EQ(context, (Context{}));
    return 1;
  };
  Manager({}, std::move(options));
  GoalId id = SubmitOrDie("pass_door");
  manager_->RunUntilIdle();
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("open(door)", "walk"));
  ExecutionTree tree = TreeOf(id);
  NodeId choose = StepChild(tree, tree.root(), 0);
  EXPECT_THAT(
      tree.node(choose).justification.text,
      HasSubstr("alternative 2 of 2 (chosen by the choose_alternative callback)"));
}

TEST_F(ControlStepsTest, AChoiceOutOfRangeFailsTheChooseStep) {
  GoalManagerOptions options;
  options.choose_alternative = [](const Step&, const Bindings&, const Context&) {
    return 7;
  };
  Manager({}, std::move(options));
  GoalId id = SubmitOrDie("pass_door");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kFailed);
  EXPECT_TRUE(robot_.calls().empty());
  EXPECT_THAT(manager_->GetGoal(id)->justification,
              HasSubstr("alternative 8 was chosen"));
}

TEST_F(ControlStepsTest, AFailedAlternativeFailsTheChooseStep) {
  Manager();
  robot_.QueueOutcome("walk", Outcome::kFailure, 1.0, "the floor is wet");
  GoalId id = SubmitOrDie("pass_door");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kFailed);
  EXPECT_THAT(robot_.calls(), ElementsAre("push(door)", "walk"));
  EXPECT_THAT(
      manager_->GetGoal(id)->justification,
      HasSubstr("alternative 1 of 2 (by success: 0.25 vs 0.25) failed: step 2 (walk) "
                "failed: the floor is wet"));
}

// ---- nesting, operating conditions
// -----------------------------------------------------

TEST_F(ControlStepsTest, NestedControlStepsRunAndGrowTheTree) {
  Manager();
  robot_.QueueOutcome("detect(ball)", Outcome::kFailure, 1.0, "too dark");
  GoalId id = SubmitOrDie("patrol");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("look(left)", "detect(ball)", "detect(ball)",
                                          "kick", "look(left)", "detect(ball)", "kick"));
  ExecutionTree tree = TreeOf(id);
  NodeId repeat = StepChild(tree, tree.root(), 0);
  std::vector<NodeId> runs = tree.StepChildren(repeat);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_THAT(StepTexts(tree, runs[0]), ElementsAre("look(left)", "retry 2", "if"));
  NodeId retry = StepChild(tree, runs[0], 1);
  EXPECT_THAT(StepTexts(tree, retry), ElementsAre("attempt 1", "attempt 2"));
  NodeId detect = StepChild(tree, StepChild(tree, retry, 1), 0);
  EXPECT_EQ(tree.node(detect).action, T("detect(ball)"));
  EXPECT_EQ(tree.node(detect).depth,
            5);  // patrol > repeat > run > retry > attempt > detect
  EXPECT_THAT(StepTexts(tree, StepChild(tree, runs[1], 1)), ElementsAre("attempt 1"));
  EXPECT_EQ(Cells("kick")->successes, 2.0);
  EXPECT_EQ(Cells("detect(ball)")->trials(), 3.0);
}

TEST_F(ControlStepsTest, OperatingConditionsAreWatchedInsideControlSteps) {
  Manager();
  GoalId id = SubmitOrDie("tumble");
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kFailed);
  EXPECT_THAT(robot_.calls(), ElementsAre("wave", "fall")) << "run 2 never starts";
  EXPECT_THAT(manager_->GetGoal(id)->justification, HasSubstr("standing(self)"));
  ExecutionTree tree = TreeOf(id);
  NodeId repeat = StepChild(tree, tree.root(), 0);
  EXPECT_EQ(tree.node(repeat).status, ActionStatus::kFailed);
  EXPECT_EQ(tree.node(repeat).justification.reason,
            Justification::Reason::kOperatingConditionFailed);
  EXPECT_EQ(Cells("tumble")->failures, 1.0);
  EXPECT_THAT(SignatureKeys(), ElementsAre("fall", "tumble", "wave"));
}

// A script `slump` whose operating condition fails inside a repeat, after `looks`
// look(left) steps: its tree has looks + 7 nodes when the condition is checked.
std::string SlumpLibraryYaml(int looks) {
  std::string yaml(kControlLibraryYaml);
  yaml +=
      "  - name: slump\n"
      "    operating: [standing(?actor)]\n"
      "    fail_post: [slumped(?actor)]\n"
      "    steps:\n";
  for (int i = 0; i < looks; ++i) yaml += "      - look(left)\n";
  yaml += "      - repeat: [fall]\n        times: 2\n    say: slump\n";
  return yaml;
}

// Regression: the check of a violated operating condition adds a node, which can move
// the tree's nodes; the justification of the inner frames used to read the outer
// script's name from the old storage ("the operating condition standing(self) of
// stopped holding"). The prefix lengths put the new node on several growth boundaries
// of the node vector (8 and 16 nodes).
TEST(ControlStepsOperating, TheJustificationSurvivesTheTreeGrowingDuringTheCheck) {
  bool crossed_a_boundary = false;
  for (int looks = 0; looks <= 10; ++looks) {
    SCOPED_TRACE(testing::Message() << looks << " look(left) steps first");
    OwnLibraryRun run(SlumpLibraryYaml(looks), "slump.yaml", "slump");
    GoalManager& manager = run.manager;
    const GoalId id = run.id;
    EXPECT_EQ(manager.GetGoal(id)->status, GoalStatus::kFailed);
    auto tree = manager.TreeOf(id);
    ASSERT_TRUE(tree);
    const NodeId repeat = tree->StepChildren(tree->root()).back();
    const std::vector<NodeId> runs = tree->StepChildren(repeat);
    ASSERT_EQ(runs.size(), 2u);
    for (NodeId inner : {repeat, runs[1]}) {
      EXPECT_EQ(tree->node(inner).status, ActionStatus::kFailed);
      EXPECT_EQ(tree->node(inner).justification.text,
                "the operating condition standing(self) of slump stopped holding");
      EXPECT_EQ(tree->node(inner).justification.condition, T("standing(self)"));
    }
    EXPECT_EQ(tree->node(tree->root()).justification.text,
              "the operating condition standing(self) stopped holding");
    // The last check node is the one added while the frames were unwound.
    const NodeId check = static_cast<NodeId>(tree->size()) - 1;
    EXPECT_EQ(tree->node(check).label, "operating");
    EXPECT_EQ(tree->node(check).parent, tree->root());
    crossed_a_boundary |= check == 8 || check == 16;
  }
  EXPECT_TRUE(crossed_a_boundary);
}

// An inner script interrupted by its outer script's operating condition fails like any
// failed script: its failure post-conditions are applied.
TEST(ControlStepsOperating, InterruptedInnerScriptsGetTheirFailurePostConditions) {
  std::string yaml(kControlLibraryYaml);
  yaml +=
      "  - name: slouch\n"
      "    fail_post: [slouched(?actor)]\n"
      "    steps: [wave, fall, wave]\n"
      "    say: slouch\n"
      "  - name: stand_guard\n"
      "    operating: [standing(?actor)]\n"
      "    fail_post: [off_guard(?actor)]\n"
      "    steps: [slouch, wave]\n"
      "    say: stand guard\n";
  OwnLibraryRun run(yaml, "guard.yaml", "stand_guard");
  GoalManager& manager = run.manager;
  const FakeRobot& robot = run.robot;
  const GoalId id = run.id;
  EXPECT_EQ(manager.GetGoal(id)->status, GoalStatus::kFailed);
  EXPECT_THAT(robot.calls(), ElementsAre("wave", "fall"));
  BeliefStore beliefs = manager.Beliefs();
  EXPECT_TRUE(*beliefs.Holds(T("off_guard(self)")));
  EXPECT_TRUE(*beliefs.Holds(T("slouched(self)")))
      << "the interrupted inner script's fail_post";
  auto tree = manager.TreeOf(id);
  ASSERT_TRUE(tree);
  const NodeId slouch = tree->StepChildren(tree->root()).front();
  EXPECT_EQ(tree->node(slouch).status, ActionStatus::kFailed);
  EXPECT_EQ(tree->node(slouch).justification.reason,
            Justification::Reason::kOperatingConditionFailed);
}

// ---- pause, resume, cancel, introspection
// ----------------------------------------------

TEST_F(ControlStepsTest, PauseInsideARetryAttemptAndResume) {
  Manager();
  robot_.QueueOutcome("kick", Outcome::kFailure, 0.5, "the ball rolled away");
  GoalId id = SubmitOrDie("score");
  ASSERT_TRUE(manager_->RunUntilFinished(T("kick")));  // attempt 1 failed
  ASSERT_TRUE(manager_->Suspend(id));
  ExecutionTree tree = TreeOf(id);
  NodeId retry = StepChild(tree, tree.root(), 0);
  std::vector<NodeId> attempts = tree.StepChildren(retry);
  ASSERT_EQ(attempts.size(), 2u) << "the next attempt starts when the last one fails";
  NodeId second_kick = StepChild(tree, attempts[1], 0);
  EXPECT_EQ(tree.node(second_kick).status, ActionStatus::kPaused);
  auto current = manager_->StepOf(StepLocation::kCurrent, id);
  ASSERT_TRUE(current && current->has_value());
  EXPECT_EQ((*current)->node, retry) << "the top-level step is the retry";
  EXPECT_FALSE(manager_->Step()) << "a suspended goal must not run";
  EXPECT_EQ(robot_.calls().size(), 1u);
  ASSERT_TRUE(manager_->Resume(id));
  EXPECT_EQ(TreeOf(id).node(second_kick).status, ActionStatus::kPending);
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("kick", "kick", "wave"));
  EXPECT_EQ(TreeOf(id).node(second_kick).status, ActionStatus::kSucceeded);
}

TEST_F(ControlStepsTest, PauseBetweenStepsOfAnIfBranch) {
  Manager();
  robot_.SetObservation("far(person)", true);
  GoalId id = SubmitOrDie("approach");
  ASSERT_TRUE(manager_->RunUntilFinished(T("walk")));
  ASSERT_TRUE(manager_->Suspend(id));
  ExecutionTree tree = TreeOf(id);
  NodeId if_node = StepChild(tree, tree.root(), 1);
  NodeId wave = StepChild(tree, if_node, 1);
  EXPECT_EQ(tree.node(wave).status, ActionStatus::kPaused);
  EXPECT_FALSE(manager_->Step());
  ASSERT_TRUE(manager_->Resume(id));
  manager_->RunUntilIdle();
  EXPECT_EQ(StatusOf(id), GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), ElementsAre("look(forward)", "walk", "wave"));
}

TEST_F(ControlStepsTest, CancelInsideARepeat) {
  Manager();
  GoalId id = SubmitOrDie("wave_three");
  ASSERT_TRUE(manager_->RunUntilFinished(T("wave")));
  ASSERT_TRUE(manager_->Cancel(id));
  EXPECT_EQ(StatusOf(id), GoalStatus::kCanceled);
  EXPECT_FALSE(manager_->Step());
  EXPECT_EQ(robot_.CallCount("wave"), 1);
  ExecutionTree tree = TreeOf(id);
  NodeId repeat = StepChild(tree, tree.root(), 0);
  EXPECT_EQ(tree.node(repeat).status, ActionStatus::kCanceled);
  std::vector<NodeId> runs = tree.StepChildren(repeat);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(tree.node(runs[0]).status, ActionStatus::kSucceeded);
  EXPECT_EQ(tree.node(runs[1]).status, ActionStatus::kCanceled);
  EXPECT_EQ(tree.node(StepChild(tree, runs[1], 0)).status, ActionStatus::kCanceled);
  for (const ExecutionNode& node : tree.nodes()) {
    EXPECT_TRUE(IsTerminal(node.status)) << node.label << " " << node.action.ToString();
  }
  EXPECT_EQ(Cells("wave")->successes, 1.0);
  EXPECT_EQ(Cells("wave_three")->canceled, 1.0);
}

TEST_F(ControlStepsTest, ATopLevelControlStepIsTheCurrentStepWhileItsInnerStepsRun) {
  Manager();
  robot_.QueueOutcome("kick", Outcome::kFailure, 0.5);
  GoalId id = SubmitOrDie("score");
  auto step = [&](StepLocation location) -> std::optional<StepInfo> {
    auto info = manager_->StepOf(location, id);
    EXPECT_TRUE(info.has_value());
    return info.value_or(std::nullopt);
  };
  ASSERT_TRUE(step(StepLocation::kCurrent));
  EXPECT_EQ(step(StepLocation::kCurrent)->action, Term::String("retry 3 [kick]"));
  EXPECT_EQ(step(StepLocation::kCurrent)->status, ActionStatus::kPending);
  ASSERT_TRUE(manager_->RunUntilFinished(T("kick")));
  ASSERT_TRUE(step(StepLocation::kCurrent));
  EXPECT_EQ(step(StepLocation::kCurrent)->action, Term::String("retry 3 [kick]"));
  EXPECT_EQ(step(StepLocation::kCurrent)->status, ActionStatus::kRunning);
  EXPECT_FALSE(step(StepLocation::kPrevious));
  ASSERT_TRUE(step(StepLocation::kNext));
  EXPECT_EQ(step(StepLocation::kNext)->action, T("wave"));
  ASSERT_TRUE(manager_->RunUntilFinished(T("kick")));  // attempt 2 succeeded
  ASSERT_TRUE(step(StepLocation::kCurrent));
  EXPECT_EQ(step(StepLocation::kCurrent)->action, T("wave"));
  ASSERT_TRUE(step(StepLocation::kPrevious));
  EXPECT_EQ(step(StepLocation::kPrevious)->status, ActionStatus::kSucceeded);
  EXPECT_EQ(step(StepLocation::kPrevious)->action, Term::String("retry 3 [kick]"));
}

// ---- the dance is unchanged
// ------------------------------------------------------------

TEST(ControlStepsDance, TheDanceRunsStepByStepAsBefore) {
  ActionLibrary library = testing_support::LoadTestLibrary();
  VirtualClock clock;
  FakeRobot robot(clock, 1.0);
  PerformanceModel model;
  GoalManager manager(library, *library.MakeInitialBeliefs(), model, robot, clock);
  GoalId id = *manager.Submit(T("dance"));
  int events = 0;
  while (manager.Step()) ++events;
  EXPECT_EQ(events, 9) << "start the script, seven primitives, finish the script";
  EXPECT_EQ(manager.GetGoal(id)->status, GoalStatus::kSatisfied);
  EXPECT_THAT(robot.calls(),
              ElementsAre("raise(arms)", "lower(arms)", "look(left)", "look(right)",
                          "look(forward)", "raise(arms)", "lower(arms)"));
  auto tree = manager.TreeOf(id);
  ASSERT_TRUE(tree);
  EXPECT_EQ(tree->StepChildren(tree->root()).size(), 7u);
  for (const ExecutionNode& node : tree->nodes()) {
    EXPECT_NE(node.kind, ExecutionNode::Kind::kControl);
    EXPECT_EQ(node.status, ActionStatus::kSucceeded) << node.action.ToString();
  }
  EXPECT_EQ(model.size(), 8u);
}

}  // namespace
}  // namespace selfassess
