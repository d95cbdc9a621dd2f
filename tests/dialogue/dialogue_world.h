// Test helper for the dialogue suite: the paper's Table 1 dance library as YAML
// (DESIGN.md section 4), and a World wiring a library, a virtual clock, a FakeRobot, a
// performance model and a real GoalManager together.
#ifndef SELFASSESS_TESTS_DIALOGUE_DIALOGUE_WORLD_H_
#define SELFASSESS_TESTS_DIALOGUE_DIALOGUE_WORLD_H_

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <string_view>

#include "goalmgr/clock.h"
#include "goalmgr/goal_manager.h"
#include "model/action_library.h"
#include "model/performance_model.h"
#include "tests/support/fake_robot.h"

namespace selfassess::testing_support {

// Table 1 of the paper: dance (prior mean 0.9, strength 5) over raise / lower / look.
inline constexpr std::string_view kDanceLibrary = R"yaml(
robot:
  name: Dempster
types:
  bodypart: [arms, head]
  direction: [left, right, forward]
beliefs: [down(arms), looking(forward), standing(self)]
actions:
  - name: dance
    args: []
    pre: [down(arms), looking(forward)]
    operating: [standing(?actor)]
    steps: [raise(arms), lower(arms), look(left), look(right), look(forward), raise(arms), lower(arms)]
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
    say: lower my ?part
  - name: look
    args: [?dir:direction]
    primitive: true
    post: [not(looking(?any)), looking(?dir)]
    say: look ?dir
)yaml";

struct World {
  ActionLibrary library;
  VirtualClock clock;
  FakeRobot robot{clock};
  PerformanceModel model;
  std::unique_ptr<GoalManager> manager;
};

// Loads `yaml` and builds a World on it; nullptr (with a test failure naming the
// loader's error) when the library does not load.
inline std::unique_ptr<World> MakeWorld(std::string_view yaml = kDanceLibrary,
                                        std::string_view source = "dance.yaml") {
  auto library = ActionLibrary::LoadString(yaml, source);
  if (!library) {
    ADD_FAILURE() << "library did not load: " << library.error().message;
    return nullptr;
  }
  auto world = std::make_unique<World>();
  world->library = std::move(*library);
  auto beliefs = world->library.MakeInitialBeliefs();
  if (!beliefs) {
    ADD_FAILURE() << "initial beliefs: " << beliefs.error().message;
    return nullptr;
  }
  world->manager = std::make_unique<GoalManager>(world->library, std::move(*beliefs),
                                                 world->model, world->robot, world->clock);
  return world;
}

inline std::unique_ptr<World> MakeWorldFromFile(const std::string& path) {
  auto library = ActionLibrary::LoadFile(path);
  if (!library) {
    ADD_FAILURE() << "library did not load: " << library.error().message;
    return nullptr;
  }
  auto world = std::make_unique<World>();
  world->library = std::move(*library);
  auto beliefs = world->library.MakeInitialBeliefs();
  if (!beliefs) {
    ADD_FAILURE() << "initial beliefs: " << beliefs.error().message;
    return nullptr;
  }
  world->manager = std::make_unique<GoalManager>(world->library, std::move(*beliefs),
                                                 world->model, world->robot, world->clock);
  return world;
}

}  // namespace selfassess::testing_support

#endif  // SELFASSESS_TESTS_DIALOGUE_DIALOGUE_WORLD_H_
