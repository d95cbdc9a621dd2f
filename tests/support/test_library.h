// A small action library for unit tests: the paper's Table 1 dance plus scripts that
// exercise failures, operating conditions, nesting and composition.
#ifndef SELFASSESS_TESTS_SUPPORT_TEST_LIBRARY_H_
#define SELFASSESS_TESTS_SUPPORT_TEST_LIBRARY_H_

#include <string_view>

#include "model/action_library.h"

namespace selfassess::testing_support {

inline constexpr std::string_view kTestLibraryYaml = R"(robot:
  name: Dempster
types:
  bodypart: [arms, leftarm, rightarm]
  direction: [left, right, forward, up, down]
beliefs: [down(arms), looking(forward), standing(self)]
actions:
  - name: dance
    pre: [down(arms), looking(forward)]
    operating: [standing(?actor)]
    steps: [raise(arms), lower(arms), look(left), look(right), look(forward), raise(arms), lower(arms)]
    post: [danced(?actor)]
    fail_post: [tired(?actor)]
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
  - name: fall
    primitive: true
    post: [not(standing(?actor))]
    say: fall over
  - name: stand
    primitive: true
    post: [standing(?actor)]
    say: stand up
  - name: stumble
    operating: [standing(?actor)]
    steps: [raise(arms), fall, lower(arms)]
    say: stumble
  - name: wave
    steps: [raise(arms), lower(arms)]
    post: [waved(?actor)]
    say: wave
  - name: wave_twice
    steps: [wave, wave]
    say: wave twice
)";

// REQUIRES: the library loads (a test failure otherwise).
inline ActionLibrary LoadTestLibrary() {
  auto library = ActionLibrary::LoadString(kTestLibraryYaml, "test.yaml");
  SELFASSESS_CHECK(library.has_value());
  return std::move(*library);
}

}  // namespace selfassess::testing_support

#endif  // SELFASSESS_TESTS_SUPPORT_TEST_LIBRARY_H_
