// The ground truth of grasp(object) and release(object), each factor of
// nao/ground_truth.h's model as documented, and their entries in the Nao action
// library (nao/library/nao.yaml): the graspable type, the say templates, the duration
// priors against the kinematics, and the pick_up_cup script that retries the grasp.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "model/action_library.h"
#include "nao/ground_truth.h"
#include "nao/manipulation.h"
#include "nao/sim_nao.h"
#include "tests/nao/nao_test_support.h"

namespace selfassess {
namespace {

using nao_test_support::Sig;
using nao_test_support::Ctx;

class ManipulationTruthTest : public nao_test_support::GroundTruthTest {};

TEST_F(ManipulationTruthTest, EmptyContextValues) {
  EXPECT_DOUBLE_EQ(P("grasp(cup)"), 0.85);
  EXPECT_DOUBLE_EQ(P("grasp(ball)"), 0.90);
  EXPECT_DOUBLE_EQ(P("grasp(toy)"), 0.80);
  for (const char* text : {"release(cup)", "release(ball)", "release(toy)"}) {
    EXPECT_DOUBLE_EQ(P(text), 0.99) << text;
  }
}

TEST_F(ManipulationTruthTest, ClutterMakesTheObjectSlip) {
  EXPECT_DOUBLE_EQ(P("grasp(cup)", {"clutter=low"}), 0.85);
  EXPECT_DOUBLE_EQ(P("grasp(cup)", {"clutter=medium"}), 0.85 * 0.9);
  EXPECT_DOUBLE_EQ(P("grasp(cup)", {"clutter=high"}), 0.85 * 0.7);
  EXPECT_DOUBLE_EQ(P("grasp(ball)", {"clutter=high"}), 0.90 * 0.7);
  EXPECT_DOUBLE_EQ(P("release(cup)", {"clutter=high"}), 0.99);
}

TEST_F(ManipulationTruthTest, ItMustSeeTheObject) {
  EXPECT_DOUBLE_EQ(P("grasp(toy)", {"light=bright"}), 0.80);
  EXPECT_DOUBLE_EQ(P("grasp(toy)", {"light=dim"}), 0.80 * 0.9);
  EXPECT_DOUBLE_EQ(P("grasp(toy)", {"light=dark"}), 0.80 * 0.6);
  EXPECT_DOUBLE_EQ(P("release(toy)", {"light=dark"}), 0.99);
}

TEST_F(ManipulationTruthTest, BatteryLowersAndSlowsBothAsEveryMotion) {
  const Context low = Ctx({"battery=0.15"});
  for (const char* text : {"grasp(cup)", "release(cup)"}) {
    EXPECT_NEAR(truth_.SuccessProbability(Sig(text), low) /
                    truth_.SuccessProbability(Sig(text), {}),
                0.75, 1e-12)
        << text;
    EXPECT_NEAR(truth_.SlowdownFactor(Sig(text), low), 1.75, 1e-12) << text;
    EXPECT_NEAR(truth_.DurationLogSd(Sig(text), low), 0.15, 1e-12) << text;
    EXPECT_DOUBLE_EQ(P(text, {"battery=0.5"}), P(text)) << text;
  }
  EXPECT_NEAR(P("grasp(ball)", {"battery=0"}), 0.90 * 0.5, 1e-12);
}

TEST_F(ManipulationTruthTest, TheFloorDoesNotMatter) {
  const Context grass = Ctx({"floor=grass"});
  EXPECT_DOUBLE_EQ(truth_.SuccessProbability(Sig("grasp(cup)"), grass), 0.85);
  EXPECT_DOUBLE_EQ(truth_.SlowdownFactor(Sig("grasp(cup)"), grass), 1.0);
  EXPECT_DOUBLE_EQ(truth_.DurationLogSd(Sig("grasp(cup)"), grass), 0.1);
  EXPECT_DOUBLE_EQ(truth_.SlowdownFactor(Sig("grasp(cup)"), Ctx({"light=dark"})), 1.0);
}

TEST_F(ManipulationTruthTest, FactorsMultiply) {
  EXPECT_NEAR(P("grasp(toy)", {"battery=0.15", "clutter=medium", "light=dark"}),
              0.80 * 0.9 * 0.6 * 0.75, 1e-12);
  EXPECT_NEAR(P("grasp(cup)", {"clutter=high", "light=dim", "floor=tile"}),
              0.85 * 0.7 * 0.9, 1e-12);
}

TEST_F(ManipulationTruthTest, MediansAreTheKinematicDurations) {
  const JointState rest = RestPosture(PrimitiveTargets{}, true);
  EXPECT_EQ(truth_.CanonicalStart(Sig("grasp(cup)")), rest);
  // The figures nao/library/nao.yaml quotes, to two decimals: half a unit, 0.005.
  EXPECT_NEAR(truth_.MedianDurationS(Sig("grasp(cup)"), {}), 3.07, 0.005);
  EXPECT_NEAR(truth_.MedianDurationS(Sig("grasp(ball)"), {}), 3.03, 0.005);
  EXPECT_NEAR(truth_.MedianDurationS(Sig("grasp(toy)"), {}), 3.13, 0.005);
  // release starts where a successful grasp of the same object ends.
  const JointState holding = truth_.CanonicalStart(Sig("release(cup)"));
  EXPECT_DOUBLE_EQ(holding.angle(Joint::kRHand), GripOpeningOf("cup"));
  EXPECT_DOUBLE_EQ(holding.angle(Joint::kRShoulderPitch), kGraspLiftShoulderPitchRad);
  // nao.yaml's figure, to two decimals.
  EXPECT_NEAR(truth_.MedianDurationS(Sig("release(cup)"), {}), 1.53, 0.005);
  EXPECT_NEAR(truth_.MedianDurationS(Sig("grasp(cup)"), Ctx({"battery=0.15"})),
              1.75 * truth_.MedianDurationS(Sig("grasp(cup)"), {}), 1e-12);
  // From rest, release has further to lower the arm first.
  EXPECT_GT(truth_.MedianDurationS(Sig("release(cup)"), {}, rest),
            truth_.MedianDurationS(Sig("release(cup)"), {}));
}

TEST(ManipulationTruth, MisconfiguredLookDownNeverGrasps) {
  SimulatedNaoOptions options;
  options.targets.look_down_pitch_rad = 0.8;  // beyond HeadPitch's 0.5149
  GroundTruth truth(options);
  EXPECT_DOUBLE_EQ(truth.SuccessProbability(Sig("grasp(cup)"), {}), 0.0);
  EXPECT_DOUBLE_EQ(truth.MedianDurationS(Sig("grasp(cup)"), {}), 0.0);
  EXPECT_DOUBLE_EQ(truth.SuccessProbability(Sig("release(cup)"), {}), 0.99);
}

// The library side: grasp(cup) and release(cup) are library primitives the simulated
// body runs, so `selfassess record 'grasp(cup)' ...` and `query 'grasp(cup)'` work.
class ManipulationLibraryTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto loaded = ActionLibrary::LoadFile(std::string(SELFASSESS_SOURCE_DIR) +
                                          "/nao/library/nao.yaml");
    ASSERT_TRUE(loaded) << loaded.error().message;
    library_ = new ActionLibrary(std::move(*loaded));
  }
  static void TearDownTestSuite() {
    delete library_;
    library_ = nullptr;
  }

  static const ActionLibrary* library_;
};

const ActionLibrary* ManipulationLibraryTest::library_ = nullptr;

TEST_F(ManipulationLibraryTest, GraspAndReleaseAreLibraryPrimitives) {
  auto graspable = library_->types().find("graspable");
  ASSERT_NE(graspable, library_->types().end());
  std::vector<std::string> members;
  for (const Term& member : graspable->second) members.push_back(member.ToString());
  EXPECT_EQ(members, (std::vector<std::string>{"cup", "ball", "toy"}));

  auto grasp = library_->Find(*Term::Parse("grasp(cup)"));
  ASSERT_TRUE(grasp);
  EXPECT_TRUE(grasp->script->primitive);
  EXPECT_EQ(grasp->script->say, "pick up the ?object");
  EXPECT_EQ(JoinTerms(grasp->script->post, ", "), "holding(?object)");
  auto release = library_->Find(*Term::Parse("release(cup)"));
  ASSERT_TRUE(release);
  EXPECT_TRUE(release->script->primitive);
  EXPECT_EQ(release->script->say, "put down the ?object");
  EXPECT_EQ(JoinTerms(release->script->post, ", "), "not(holding(?object))");
  EXPECT_FALSE(library_->Find(*Term::Parse("grasp(table)")));  // graspable is closed
  EXPECT_FALSE(library_->Find(*Term::Parse("release(person)")));

  VirtualClock clock;
  SimulatedNao nao(clock);
  EXPECT_TRUE(nao.CanExecute(Sig("grasp(cup)")));
  EXPECT_TRUE(nao.CanExecute(Sig("release(cup)")));
  EXPECT_FALSE(nao.CanExecute(Sig("grasp(table)")));
}

// Each duration_prior median is within 5 % of the ground truth's kinematic median: one
// prior serves every object, the cup's (3.07 s and 1.53 s), 1.8 % and 3.7 % off the
// toy's grasp and release (NaoLibraryYaml.PrimitivesMatchTheSimulatedBody says more).
TEST_F(ManipulationLibraryTest, DurationPriorsMatchTheKinematics) {
  const GroundTruth truth{SimulatedNaoOptions{}};
  for (const char* text : {"grasp(cup)", "grasp(ball)", "grasp(toy)", "release(cup)",
                           "release(ball)", "release(toy)"}) {
    auto match = library_->Find(*Term::Parse(text));
    ASSERT_TRUE(match) << text;
    ASSERT_TRUE(match->script->duration_prior) << text;
    const double median_s = match->script->duration_prior->median_s;
    EXPECT_NEAR(median_s, truth.MedianDurationS(Sig(text), {}), 0.05 * median_s) << text;
    EXPECT_DOUBLE_EQ(match->script->duration_prior->spread, 0.3) << text;
  }
}

TEST_F(ManipulationLibraryTest, PickUpCupRetriesTheGraspOnce) {
  const ActionScript* script = library_->FindByName("pick_up_cup", 0);
  ASSERT_NE(script, nullptr);
  EXPECT_FALSE(script->primitive);
  EXPECT_EQ(script->say, "pick up the cup");
  ASSERT_EQ(script->steps.size(), 1u);
  const Step& retry = script->steps[0];
  ASSERT_EQ(retry.kind, Step::Kind::kRetry);
  EXPECT_EQ(retry.attempts, 2);
  EXPECT_EQ(retry.ToString(), "retry 2 [grasp(cup)]");
  // holding(cup) is reached by the primitive or by the script; the selector picks the
  // one more likely to succeed.
  std::vector<std::string> achievers;
  for (const ScriptMatch& match :
       library_->FindByPostCondition(*Term::Parse("holding(cup)"))) {
    achievers.push_back(match.script->name);
  }
  EXPECT_EQ(achievers, (std::vector<std::string>{"grasp", "pick_up_cup"}));
}

}  // namespace
}  // namespace selfassess
