# The Nao action library (DESIGN.md section 4): the robot Dempster, the paper's Table 1
# dance, and the primitives of the simulated Nao (nao/sim_nao.h). Each primitive's
# duration_prior median is its kinematic duration at the simulator's default
# speed_fraction 0.3 and settle time 0.2 s, from its usual start posture:
#   raise/lower: shoulder pitch 1.45 <-> -1.2 rad at 0.3 * 8.27 rad/s, + 0.2 s = 1.27 s
#   look:        head yaw 0 <-> 1.0 rad at 0.3 * 8.27 rad/s, + 0.2 s           = 0.60 s
#   stand/sit:   two leg segments through the crouch at 0.3 * 6.40 rad/s       = 2.01 s
#   detect:      camera frames and processing                                   = 1.00 s
robot:
  name: Dempster

types:
  bodypart: [arms, leftarm, rightarm]
  direction: [left, right, forward, up, down]
  object: [ball, person]

# The world at the start: Table 1's pre-conditions (arms down, head straight) and its
# operating condition (standing).
beliefs: [down(arms), down(leftarm), down(rightarm), looking(forward), standing(self)]

rules:
  - "ready(?x) :- standing(?x), down(arms), looking(forward)"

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
    duration_prior: {median_s: 1.27, spread: 0.3}

  - name: lower
    args: [?part:bodypart]
    primitive: true
    post: [not(up(?part)), down(?part)]
    say: lower my ?part
    duration_prior: {median_s: 1.27, spread: 0.3}

  - name: look
    args: [?dir:direction]
    primitive: true
    post: [not(looking(?any)), looking(?dir)]
    say: look ?dir
    duration_prior: {median_s: 0.6, spread: 0.3}

  - name: stand
    args: []
    primitive: true
    post: [not(sitting(?actor)), standing(?actor)]
    say: stand up
    duration_prior: {median_s: 2.0, spread: 0.3}

  - name: sit
    args: []
    primitive: true
    post: [not(standing(?actor)), sitting(?actor)]
    say: sit down
    duration_prior: {median_s: 2.0, spread: 0.3}

  - name: detect
    args: [?object:object]
    primitive: true
    post: [detected(?object)]
    say: look for the ?object
    duration_prior: {median_s: 1.0, spread: 0.3}
