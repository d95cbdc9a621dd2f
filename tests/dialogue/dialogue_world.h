// Test helper for the dialogue suite: a World wiring a library (by default the paper's
// Table 1 dance, tests/support/dance_library.h), a virtual clock, a FakeRobot, a
// performance model, a real GoalManager and the SelfAssessment over it together.
#ifndef SELFASSESS_TESTS_DIALOGUE_DIALOGUE_WORLD_H_
#define SELFASSESS_TESTS_DIALOGUE_DIALOGUE_WORLD_H_

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <string_view>

#include "goalmgr/clock.h"
#include "goalmgr/goal_manager.h"
#include "goalmgr/self_assessment.h"
#include "model/action_library.h"
#include "model/performance_model.h"
#include "tests/support/dance_library.h"
#include "tests/support/fake_robot.h"

namespace selfassess::testing_support {

struct World {
  ActionLibrary library;
  VirtualClock clock;
  FakeRobot robot{clock};
  PerformanceModel model;
  std::unique_ptr<GoalManager> manager;
  std::unique_ptr<SelfAssessment> assessment;
};

// A World on `library`; nullptr (with a test failure naming the loader's error) when
// the library did not load.
inline std::unique_ptr<World> MakeWorldOf(Result<ActionLibrary> library) {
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
  world->assessment = std::make_unique<SelfAssessment>(*world->manager);
  return world;
}

// A World on the library `yaml` (`source` names it in messages); the dance by default.
inline std::unique_ptr<World> MakeWorld(std::string_view yaml = {},
                                        std::string_view source = "dance.yaml") {
  const std::string text = yaml.empty() ? DanceLibraryYaml() : std::string(yaml);
  return MakeWorldOf(ActionLibrary::LoadString(text, source));
}

inline std::unique_ptr<World> MakeWorldFromFile(const std::string& path) {
  return MakeWorldOf(ActionLibrary::LoadFile(path));
}

}  // namespace selfassess::testing_support

#endif  // SELFASSESS_TESTS_DIALOGUE_DIALOGUE_WORLD_H_
