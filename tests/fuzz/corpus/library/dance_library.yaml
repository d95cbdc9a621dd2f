# The paper's Table 1 dance (DESIGN.md section 4): the dialogue tests' library
# (tests/support/dance_library.h) and action_library_test's file to load.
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
