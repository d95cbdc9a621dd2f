# The Nao action library (DESIGN.md section 4): the robot Dempster, the paper's Table 1
# dance, and the primitives of the simulated Nao (nao/sim_nao.h). Each primitive's
# duration_prior median is its kinematic duration at the simulator's default
# speed_fraction 0.3 and settle time 0.2 s, from its usual start posture:
#   raise/lower: shoulder pitch 1.45 <-> -1.2 rad at 0.3 * 8.27 rad/s, + 0.2 s = 1.27 s
#   look:        head yaw 0 <-> 1.0 rad at 0.3 * 8.27 rad/s, + 0.2 s           = 0.60 s
#   stand/sit:   two leg segments through the crouch at 0.3 * 6.40 rad/s       = 2.01 s
#   detect:      camera frames and processing                                   = 1.00 s
#   turn:        4 gait steps, hip yaw-pitch 0.35 rad at 0.3 * 4.16 rad/s       = 3.08 s
#   walk:        7 gait steps, knee 0.5 rad at 0.3 * 6.40 rad/s                 = 4.97 s
#   kick:        weight shift, balance, chamber, kick, foot down, centre        = 2.39 s
#   wave:        shoulder pitch 1.45 -> -0.3 rad and back, two forearm strokes  = 2.17 s
#   speak:       text-to-speech of a short sentence                             = 1.50 s
#   grasp:       look down, locate, reach, approach, close, lift (cup)          = 3.07 s
#                (ball 3.03 s, toy 3.13 s: the grip closes to the object's width)
#   release:     lower, open, withdraw, arm back at rest (cup)                  = 1.53 s
# (nao/whole_body_motion.h and nao/manipulation.h have the segments.) The scripts after the primitives use
# every control step: retry (find_ball, kick_ball, pick_up_cup), if with p: and without it
# (greet_person, exercise), choose by success (greet_person) and by duration
# (look_around), repeat (exercise, look_around); kick_ball nests find_ball.
robot:
  name: Dempster

types:
  bodypart: [arms, leftarm, rightarm]
  direction: [left, right, forward, up, down]
  object: [ball, person]
  side: [left, right]
  heading: [forward, closer]
  kickable: [ball]
  arm: [leftarm, rightarm]
  utterance: [greeting, name]
  graspable: [cup, ball, toy]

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

  - name: turn
    args: [?side:side]
    primitive: true
    operating: [standing(?actor)]
    post: [not(detected(?any)), turned(?side)]
    say: turn ?side
    duration_prior: {median_s: 3.08, spread: 0.3}

  - name: walk
    args: [?heading:heading]
    primitive: true
    operating: [standing(?actor)]
    post: [walked(?heading)]
    say: walk ?heading
    duration_prior: {median_s: 4.97, spread: 0.3}

  - name: kick
    args: [?object:kickable]
    primitive: true
    operating: [standing(?actor)]
    post: [not(detected(?object)), struck(?object)]
    say: kick the ?object
    duration_prior: {median_s: 2.39, spread: 0.3}

  - name: wave
    args: [?arm:arm]
    primitive: true
    post: [waved(?arm)]
    say: wave my ?arm
    duration_prior: {median_s: 2.17, spread: 0.3}

  - name: speak
    args: [?utterance:utterance]
    primitive: true
    post: [said(?utterance)]
    say: say my ?utterance
    duration_prior: {median_s: 1.5, spread: 0.3}

  - name: grasp
    args: [?object:graspable]
    primitive: true
    post: [holding(?object)]
    say: pick up the ?object
    duration_prior: {median_s: 3.07, spread: 0.3}

  - name: release
    args: [?object:graspable]
    primitive: true
    post: [not(holding(?object))]
    say: put down the ?object
    duration_prior: {median_s: 1.53, spread: 0.3}

  # A grasp that closes on nothing is tried once more.
  - name: pick_up_cup
    args: []
    steps:
      - retry: grasp(cup)
        attempts: 2
    post: [holding(cup)]
    say: pick up the cup

  # Turn and look until the ball is in view: at most four quarter turns.
  - name: find_ball
    args: []
    operating: [standing(?actor)]
    steps:
      - retry: [turn(left), detect(ball)]
        attempts: 4
    post: [detected(ball)]
    say: find the ball

  # The ball rolls away when struck; kicked(ball), the goal state, is this script's.
  - name: kick_ball
    args: []
    operating: [standing(?actor)]
    steps:
      - find_ball
      - walk(closer)
      - retry: kick(ball)
        attempts: 2
    post: [kicked(ball)]
    say: find and kick the ball

  # Whether the person is far is found out on the way (p: its prior probability).
  - name: greet_person
    args: []
    steps:
      - detect(person)
      - if: [far(person)]
        p: 0.4
        then: [walk(closer)]
      - choose:
          - [wave(rightarm)]
          - [speak(greeting)]
        by: success
      - speak(name)
    post: [greeted(person)]
    say: greet the person

  # Arm exercises, then up on its feet if it did them sitting (decided by beliefs).
  - name: exercise
    args: []
    pre: [down(arms)]
    steps:
      - repeat: [raise(arms), lower(arms)]
        times: 3
      - if: [sitting(self)]
        then: [stand]
    post: [exercised(?actor)]
    say: exercise

  # A look around, the quicker way: a head sweep or a full turn on the spot.
  - name: look_around
    args: []
    steps:
      - choose:
          - [look(left), look(right), look(forward)]
          - repeat: turn(left)
            times: 4
        by: duration
    post: [looked_around(?actor)]
    say: look around
