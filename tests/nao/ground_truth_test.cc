#include "nao/ground_truth.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/nao/nao_test_support.h"

namespace selfassess {
namespace {

using nao_test_support::Sig;
using nao_test_support::Ctx;

class GroundTruthTest : public testing::Test {
 protected:
  GroundTruth truth_{SimulatedNaoOptions{}};
};

TEST_F(GroundTruthTest, EmptyContextMatchesTheDemo) {
  const Context empty;
  for (const char* text :
       {"raise(arms)", "raise(leftarm)", "lower(arms)", "lower(rightarm)", "look(left)",
        "look(right)", "look(forward)", "look(up)", "look(down)"}) {
    EXPECT_DOUBLE_EQ(truth_.SuccessProbability(Sig(text), empty), 0.995) << text;
  }
  EXPECT_DOUBLE_EQ(truth_.SuccessProbability(Sig("stand"), empty), 0.98);
  EXPECT_DOUBLE_EQ(truth_.SuccessProbability(Sig("sit"), empty), 0.98);
  EXPECT_DOUBLE_EQ(truth_.SuccessProbability(Sig("detect(ball)"), empty), 0.95 * 0.9);
  EXPECT_DOUBLE_EQ(truth_.SuccessProbability(Sig("detect(person)"), empty), 0.97);
  EXPECT_DOUBLE_EQ(truth_.SlowdownFactor(Sig("raise(arms)"), empty), 1.0);
  EXPECT_DOUBLE_EQ(truth_.DurationLogSd(Sig("raise(arms)"), empty), 0.1);
}

TEST_F(GroundTruthTest, DetectionNeedsLight) {
  const Signature ball = Sig("detect(ball)");
  const double bright = truth_.SuccessProbability(ball, Ctx({"light=bright"}));
  const double dim = truth_.SuccessProbability(ball, Ctx({"light=dim"}));
  const double dark = truth_.SuccessProbability(ball, Ctx({"light=dark"}));
  EXPECT_LT(dark, dim);
  EXPECT_LT(dim, bright);
  EXPECT_LT(dark, 0.3);
  EXPECT_GT(truth_.SlowdownFactor(ball, Ctx({"light=dark"})), 1.0);
  // Light does not matter to motions.
  EXPECT_DOUBLE_EQ(truth_.SuccessProbability(Sig("raise(arms)"), Ctx({"light=dark"})),
                   0.995);
}

TEST_F(GroundTruthTest, ClutterHurtsArmsAndDetectionButNotTheHead) {
  const double low = truth_.SuccessProbability(Sig("raise(arms)"), Ctx({"clutter=low"}));
  const double medium =
      truth_.SuccessProbability(Sig("raise(arms)"), Ctx({"clutter=medium"}));
  const double high =
      truth_.SuccessProbability(Sig("raise(arms)"), Ctx({"clutter=high"}));
  EXPECT_GT(low, medium);
  EXPECT_GT(medium, high);
  EXPECT_GT(high, 0.85);  // "a bit"
  EXPECT_LT(truth_.SuccessProbability(Sig("detect(person)"), Ctx({"clutter=high"})),
            truth_.SuccessProbability(Sig("detect(person)"), Ctx({"clutter=low"})));
  EXPECT_DOUBLE_EQ(truth_.SuccessProbability(Sig("look(left)"), Ctx({"clutter=high"})),
                   0.995);
}

TEST_F(GroundTruthTest, GrassIsWorseForStandAndSit) {
  for (const char* text : {"stand", "sit"}) {
    const double carpet = truth_.SuccessProbability(Sig(text), Ctx({"floor=carpet"}));
    const double tile = truth_.SuccessProbability(Sig(text), Ctx({"floor=tile"}));
    const double grass = truth_.SuccessProbability(Sig(text), Ctx({"floor=grass"}));
    EXPECT_GT(carpet, tile) << text;
    EXPECT_GT(tile, grass) << text;
    EXPECT_GT(truth_.SlowdownFactor(Sig(text), Ctx({"floor=grass"})), 1.0);
    EXPECT_GT(truth_.DurationLogSd(Sig(text), Ctx({"floor=grass"})), 0.1);
  }
  EXPECT_DOUBLE_EQ(truth_.SuccessProbability(Sig("raise(arms)"), Ctx({"floor=grass"})),
                   0.995);
}

TEST_F(GroundTruthTest, LowBatteryLowersSuccessAndSlowsMotions) {
  const Signature raise = Sig("raise(arms)");
  const Context low = Ctx({"battery=0.1"});
  const Context full = Ctx({"battery=0.9"});
  EXPECT_LT(truth_.SuccessProbability(raise, low),
            truth_.SuccessProbability(raise, full));
  EXPECT_DOUBLE_EQ(truth_.SuccessProbability(raise, full), 0.995);
  EXPECT_DOUBLE_EQ(truth_.SuccessProbability(raise, Ctx({"battery=0.3"})), 0.995);
  EXPECT_NEAR(truth_.SuccessProbability(raise, Ctx({"battery=0"})), 0.995 * 0.5, 1e-12);
  EXPECT_LT(truth_.SuccessProbability(Sig("stand"), low),
            truth_.SuccessProbability(Sig("stand"), full));
  EXPECT_GT(truth_.MedianDurationS(raise, low), truth_.MedianDurationS(raise, full));
  EXPECT_NEAR(truth_.SlowdownFactor(raise, low), 1.0 + 1.5 * (0.2 / 0.3), 1e-12);
  EXPECT_GT(truth_.DurationLogSd(raise, low), truth_.DurationLogSd(raise, full));
}

TEST_F(GroundTruthTest, FactorsMultiply) {
  const Context bad = Ctx({"battery=0.15", "clutter=high"});
  EXPECT_NEAR(truth_.SuccessProbability(Sig("raise(arms)"), bad), 0.995 * 0.93 * 0.75,
              1e-12);
}

TEST_F(GroundTruthTest, MedianDurationIsKinematicFromTheCanonicalStart) {
  const Context empty;
  EXPECT_NEAR(truth_.MedianDurationS(Sig("raise(arms)"), empty),
              2.65 / (0.3 * 8.26797) + 0.2, 1e-12);
  EXPECT_NEAR(truth_.MedianDurationS(Sig("lower(arms)"), empty),
              2.65 / (0.3 * 8.26797) + 0.2, 1e-12);
  EXPECT_NEAR(truth_.MedianDurationS(Sig("look(forward)"), empty),
              1.0 / (0.3 * 8.26797) + 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(truth_.MedianDurationS(Sig("detect(ball)"), empty), 1.0);
  EXPECT_GT(truth_.MedianDurationS(Sig("stand"), empty), 1.8);
  // From a state where nothing has to move only the settle time remains.
  const JointState rest = RestPosture(PrimitiveTargets{}, true);
  EXPECT_DOUBLE_EQ(truth_.MedianDurationS(Sig("look(forward)"), empty, rest), 0.2);
}

TEST_F(GroundTruthTest, PersonFarAwayIsHardToDetect) {
  SimulatedNaoOptions options;
  options.world.person_distance_m = 6.0;
  GroundTruth far(options);
  EXPECT_LT(far.SuccessProbability(Sig("detect(person)"), {}),
            truth_.SuccessProbability(Sig("detect(person)"), {}));
}

TEST_F(GroundTruthTest, ObservationProbabilities) {
  auto term = [](const char* text) { return *Term::Parse(text); };
  EXPECT_DOUBLE_EQ(*truth_.ObservationProbability(term("detected(ball)"), {}),
                   0.95 * 0.9);
  // Person at 2 m, threshold 1.5 m, log-sd 0.1: near = Phi(log(0.75) / 0.1) ~ 0.0020.
  const double near = *truth_.ObservationProbability(term("near(person)"), {});
  EXPECT_NEAR(near, 0.5 * std::erfc(-std::log(0.75) / 0.1 / std::sqrt(2.0)), 1e-12);
  EXPECT_LT(near, 0.01);
  EXPECT_NEAR(*truth_.ObservationProbability(term("far(person)"), {}), 1.0 - near, 1e-12);
  EXPECT_FALSE(truth_.ObservationProbability(term("detected(unicorn)"), {}));
  EXPECT_FALSE(truth_.ObservationProbability(term("near(ball)"), {}));
  EXPECT_FALSE(truth_.ObservationProbability(term("raining"), {}));
}

TEST_F(GroundTruthTest, TargetOutsideLimitsNeverSucceeds) {
  SimulatedNaoOptions options;
  options.targets.look_yaw_rad = 2.5;
  GroundTruth truth(options);
  EXPECT_DOUBLE_EQ(truth.SuccessProbability(Sig("look(left)"), {}), 0.0);
  EXPECT_DOUBLE_EQ(truth.SuccessProbability(Sig("look(up)"), {}), 0.995);
}

TEST(GroundTruth, ValidatesContextValues) {
  EXPECT_TRUE(GroundTruth::ValidateContext({}));
  EXPECT_TRUE(GroundTruth::ValidateContext(Ctx(
      {"floor=grass", "clutter=medium", "light=dim", "battery=0.5", "room=kitchen"})));
  for (const char* bad : {"floor=ice", "clutter=extreme", "light=3", "battery=1.5",
                          "battery=-0.1", "battery=low"}) {
    auto result = GroundTruth::ValidateContext(Ctx({bad}));
    ASSERT_FALSE(result) << bad;
    EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument);
    const std::string name(bad, std::string_view(bad).find('='));
    EXPECT_NE(result.error().message.find(name), std::string::npos)
        << result.error().message;
  }
}

}  // namespace
}  // namespace selfassess
