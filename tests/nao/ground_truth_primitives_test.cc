// The ground truth of the whole-body and speech primitives (turn, walk, kick, wave,
// speak) and of the world observations: each factor of nao/ground_truth.h's model as
// documented, and the kick's dependence on seeing the ball.
#include <gtest/gtest.h>

#include <cmath>

#include "nao/ground_truth.h"
#include "tests/nao/nao_test_support.h"

namespace selfassess {
namespace {

using nao_test_support::Sig;
using nao_test_support::Ctx;

class NewPrimitiveTruthTest : public nao_test_support::GroundTruthTest {};

TEST_F(NewPrimitiveTruthTest, EmptyContextValues) {
  EXPECT_DOUBLE_EQ(P("turn(left)"), 0.97);
  EXPECT_DOUBLE_EQ(P("turn(right)"), 0.97);
  EXPECT_DOUBLE_EQ(P("walk(forward)"), 0.96);
  EXPECT_DOUBLE_EQ(P("walk(closer)"), 0.96);
  // The kick sees the ball with q = 0.95 * 0.9 and otherwise connects 30 % as often.
  const double q_ball = 0.95 * 0.9;
  EXPECT_NEAR(P("kick(ball)"), 0.92 * (0.3 + 0.7 * q_ball), 1e-12);
  // 0.92 * 0.8985 = 0.82662, the 0.827 nao/ground_truth.h quotes to three decimals.
  EXPECT_NEAR(P("kick(ball)"), 0.827, 0.0005);
  EXPECT_DOUBLE_EQ(P("wave(leftarm)"), 0.99);
  EXPECT_DOUBLE_EQ(P("wave(rightarm)"), 0.99);
  EXPECT_DOUBLE_EQ(P("speak(greeting)"), 0.998);
  EXPECT_DOUBLE_EQ(P("speak(name)"), 0.998);
}

TEST_F(NewPrimitiveTruthTest, GrassAndTileAreWorseForTurnWalkAndKick) {
  for (const char* text : {"turn(left)", "walk(forward)", "walk(closer)", "kick(ball)"}) {
    const double carpet = P(text, {"floor=carpet"});
    const double tile = P(text, {"floor=tile"});
    const double grass = P(text, {"floor=grass"});
    EXPECT_GT(carpet, tile) << text;
    EXPECT_GT(tile, grass) << text;
    EXPECT_GT(truth_.SlowdownFactor(Sig(text), Ctx({"floor=grass"})), 1.0) << text;
    EXPECT_GT(truth_.DurationLogSd(Sig(text), Ctx({"floor=grass"})), 0.1) << text;
  }
  EXPECT_DOUBLE_EQ(P("turn(left)", {"floor=tile"}), 0.97 * 0.93);
  EXPECT_DOUBLE_EQ(P("walk(forward)", {"floor=grass"}), 0.96 * 0.80);
  EXPECT_NEAR(truth_.SlowdownFactor(Sig("walk(forward)"), Ctx({"floor=tile"})), 1.1,
              1e-12);
  EXPECT_DOUBLE_EQ(truth_.SlowdownFactor(Sig("kick(ball)"), Ctx({"floor=tile"})), 1.0);
  // Waving and speaking do not care about the floor.
  EXPECT_DOUBLE_EQ(P("wave(rightarm)", {"floor=grass"}), 0.99);
  EXPECT_DOUBLE_EQ(P("speak(name)", {"floor=grass"}), 0.998);
}

TEST_F(NewPrimitiveTruthTest, GrassAndLowBatteryAreWorstForTheKick) {
  const double q_ball_grass = 0.95 * 0.9 * 0.9;  // the ball hides in grass, too
  EXPECT_NEAR(P("kick(ball)", {"floor=grass"}), 0.92 * 0.70 * (0.3 + 0.7 * q_ball_grass),
              1e-12);
  EXPECT_LT(P("kick(ball)", {"floor=grass"}), 0.6);
  // The kick's battery factor (1 - 0.8 deficit) is steeper than the walk's (1 - 0.5).
  const double kick_ratio = P("kick(ball)", {"battery=0.1"}) / P("kick(ball)");
  const double walk_ratio = P("walk(forward)", {"battery=0.1"}) / P("walk(forward)");
  EXPECT_NEAR(kick_ratio, 1.0 - 0.8 * (0.2 / 0.3), 1e-12);
  EXPECT_NEAR(walk_ratio, 1.0 - 0.5 * (0.2 / 0.3), 1e-12);
  EXPECT_NEAR(P("kick(ball)", {"battery=0"}) / P("kick(ball)"), 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(P("kick(ball)", {"battery=0.5"}), P("kick(ball)"));
}

// The kick aims at the ball it sees: wherever detection is harder, so is the kick, by
// exactly the documented factor 0.3 + 0.7 * q_ball.
TEST_F(NewPrimitiveTruthTest, KickFailsMoreWhereTheBallIsHardToSee) {
  for (std::vector<std::string> context : {std::vector<std::string>{},
                                           {"light=dim"},
                                           {"light=dark"},
                                           {"clutter=high"},
                                           {"clutter=medium", "light=dim"}}) {
    const Context ctx = Ctx(context);
    const double q_ball = truth_.DetectionProbability("ball", ctx);
    EXPECT_NEAR(truth_.SuccessProbability(Sig("kick(ball)"), ctx),
                0.92 * (0.3 + 0.7 * q_ball), 1e-12)
        << ctx.ToString();
  }
  EXPECT_LT(P("kick(ball)", {"light=dark"}), P("kick(ball)", {"light=dim"}));
  EXPECT_LT(P("kick(ball)", {"light=dim"}), P("kick(ball)"));
  EXPECT_LT(P("kick(ball)", {"light=dark"}), 0.5);
  // A world where the ball is never in view: only blind kicks, 30 % of the balance.
  SimulatedNaoOptions options;
  options.world.ball_visible_probability = 0.0;
  GroundTruth hidden(options);
  EXPECT_NEAR(hidden.SuccessProbability(Sig("kick(ball)"), {}), 0.92 * 0.3, 1e-12);
}

TEST_F(NewPrimitiveTruthTest, ClutterHurtsWalkAndWaveButNotTurnOrSpeech) {
  EXPECT_DOUBLE_EQ(P("walk(forward)", {"clutter=medium"}), 0.96 * 0.97);
  EXPECT_DOUBLE_EQ(P("walk(forward)", {"clutter=high"}), 0.96 * 0.88);
  EXPECT_DOUBLE_EQ(P("wave(leftarm)", {"clutter=medium"}), 0.99 * 0.97);
  EXPECT_DOUBLE_EQ(P("wave(leftarm)", {"clutter=high"}), 0.99 * 0.85);
  EXPECT_DOUBLE_EQ(P("turn(right)", {"clutter=high"}), 0.97);
  EXPECT_DOUBLE_EQ(P("speak(greeting)", {"clutter=high"}), 0.998);
}

TEST_F(NewPrimitiveTruthTest, WalkingCloserNeedsToSeeWhereItGoes) {
  EXPECT_DOUBLE_EQ(P("walk(closer)", {"light=dim"}), 0.96 * 0.95);
  EXPECT_DOUBLE_EQ(P("walk(closer)", {"light=dark"}), 0.96 * 0.75);
  EXPECT_DOUBLE_EQ(P("walk(forward)", {"light=dark"}), 0.96);
  EXPECT_DOUBLE_EQ(P("turn(left)", {"light=dark"}), 0.97);
}

TEST_F(NewPrimitiveTruthTest, BatteryLowersAndSlowsEveryMotionButNotSpeech) {
  const Context low = Ctx({"battery=0.15"});
  for (const char* text : {"turn(left)", "walk(closer)", "wave(rightarm)"}) {
    EXPECT_NEAR(truth_.SuccessProbability(Sig(text), low) /
                    truth_.SuccessProbability(Sig(text), {}),
                0.75, 1e-12)
        << text;
  }
  for (const char* text :
       {"turn(left)", "walk(closer)", "wave(rightarm)", "kick(ball)"}) {
    EXPECT_NEAR(truth_.SlowdownFactor(Sig(text), low), 1.75, 1e-12) << text;
    EXPECT_NEAR(truth_.DurationLogSd(Sig(text), low), 0.15, 1e-12) << text;
  }
  EXPECT_DOUBLE_EQ(truth_.SuccessProbability(Sig("speak(name)"), low), 0.998);
  EXPECT_DOUBLE_EQ(truth_.SlowdownFactor(Sig("speak(name)"), low), 1.0);
  EXPECT_DOUBLE_EQ(truth_.DurationLogSd(Sig("speak(name)"), low), 0.1);
  EXPECT_DOUBLE_EQ(truth_.SlowdownFactor(Sig("speak(name)"), Ctx({"light=dark"})), 1.0);
}

TEST_F(NewPrimitiveTruthTest, FactorsMultiply) {
  EXPECT_NEAR(
      P("walk(closer)", {"battery=0.15", "clutter=high", "floor=tile", "light=dark"}),
      0.96 * 0.93 * 0.88 * 0.75 * 0.75, 1e-12);
  EXPECT_NEAR(
      truth_.SlowdownFactor(Sig("turn(left)"), Ctx({"battery=0.15", "floor=grass"})),
      1.75 * 1.3, 1e-12);
  EXPECT_NEAR(
      truth_.DurationLogSd(Sig("kick(ball)"), Ctx({"battery=0.15", "floor=grass"})),
      0.1 * 1.5 * 1.5, 1e-12);
}

TEST_F(NewPrimitiveTruthTest, MediansAreTheKinematicDurationsFromStanding) {
  const Context empty;
  // The figures nao/library/nao.yaml quotes, to two decimals: half a unit, 0.005.
  EXPECT_NEAR(truth_.MedianDurationS(Sig("turn(left)"), empty), 3.08, 0.005);
  EXPECT_NEAR(truth_.MedianDurationS(Sig("turn(right)"), empty), 3.08, 0.005);
  EXPECT_NEAR(truth_.MedianDurationS(Sig("walk(forward)"), empty), 4.97, 0.005);
  EXPECT_NEAR(truth_.MedianDurationS(Sig("walk(closer)"), empty), 4.97, 0.005);
  EXPECT_NEAR(truth_.MedianDurationS(Sig("kick(ball)"), empty), 2.39, 0.005);
  EXPECT_NEAR(truth_.MedianDurationS(Sig("wave(leftarm)"), empty), 2.17, 0.005);
  EXPECT_DOUBLE_EQ(truth_.MedianDurationS(Sig("speak(greeting)"), empty), 1.5);
  EXPECT_NEAR(truth_.MedianDurationS(Sig("walk(forward)"), Ctx({"floor=grass"})),
              1.3 * truth_.MedianDurationS(Sig("walk(forward)"), empty), 1e-12);
  for (const char* text :
       {"turn(left)", "walk(forward)", "kick(ball)", "wave(rightarm)", "speak(name)"}) {
    EXPECT_EQ(truth_.CanonicalStart(Sig(text)), RestPosture(PrimitiveTargets{}, true))
        << text;
  }
  // From sitting a walk is rejected outright: no duration.
  const JointState sitting = RestPosture(PrimitiveTargets{}, false);
  EXPECT_DOUBLE_EQ(truth_.MedianDurationS(Sig("walk(forward)"), empty, sitting), 0.0);
  EXPECT_GT(truth_.MedianDurationS(Sig("wave(leftarm)"), empty, sitting), 2.0);
}

// far(person) from a measured distance that is twice as noisy in the dark; detection
// observations follow the detect model, so the dark lowers them.
TEST_F(NewPrimitiveTruthTest, ObservationsDependOnTheContext) {
  auto observe = [this](const char* condition, std::vector<std::string> context) {
    return *truth_.ObservationProbability(*Term::Parse(condition),
                                          Ctx(std::move(context)));
  };
  const double near_bright = observe("near(person)", {});
  const double near_dark = observe("near(person)", {"light=dark"});
  EXPECT_NEAR(near_dark, 0.5 * std::erfc(-std::log(0.75) / 0.2 / std::sqrt(2.0)), 1e-12);
  EXPECT_GT(near_dark, near_bright);  // more often mistaken for near
  EXPECT_LT(observe("far(person)", {"light=dark"}), observe("far(person)", {}));
  EXPECT_NEAR(observe("far(person)", {"light=dark"}), 1.0 - near_dark, 1e-12);
  EXPECT_DOUBLE_EQ(observe("near(person)", {"light=dim"}), near_bright);
  EXPECT_LT(observe("detected(ball)", {"light=dark"}), 0.25);
  EXPECT_LT(observe("detected(person)", {"light=dark"}), observe("detected(person)", {}));
  EXPECT_DOUBLE_EQ(observe("detected(ball)", {"floor=grass"}), 0.95 * 0.9 * 0.9);

  // A person 1 m away is near; far away, far whatever the light.
  SimulatedNaoOptions options;
  options.world.person_distance_m = 1.0;
  GroundTruth close(options);
  EXPECT_GT(*close.ObservationProbability(*Term::Parse("near(person)"), {}), 0.99);
  options.world.person_distance_m = 5.0;
  GroundTruth far(options);
  EXPECT_GT(*far.ObservationProbability(*Term::Parse("far(person)"), Ctx({"light=dark"})),
            0.99);
}

}  // namespace
}  // namespace selfassess
