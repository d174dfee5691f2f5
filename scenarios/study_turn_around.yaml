# A study off a long hallway: the robot faces the desk, the way out is behind it.
format: testbench/v1
name: study_turn_around
description: Turn around, out of the study, left down the hallway to the stairs.
seed: 21

world:
  rooms:
    - {name: hallway, min: [2.5, 0], max: [4, 9]}
    - {name: study, min: [4, 5], max: [8, 9]}
    - {name: bathroom, min: [4, 1.5], max: [7, 5]}
  doors:
    - {at: [4, 7], width: 1.0, leaf: true}
    - {at: [4, 3.9], width: 0.9}
  objects:
    - {class: desk, at: [7.6, 7], yaw: 90}
    - {class: chair, at: [7.0, 7], yaw: 270, id: desk_chair}
    - {class: bookshelf, at: [5.6, 8.75], yaw: 180}
    - {class: armchair, at: [7.4, 5.6]}
    - {class: lamp, at: [7.6, 8.6]}
    - {class: picture, at: [6.0, 5.07]}
    - {class: staircase, at: [3.25, 1.6]}
    - {class: plant, at: [3.25, 8.6]}
    - {class: bathtub, at: [5.0, 2.0]}
    - {class: toilet, at: [6.6, 2.0], yaw: 0}
    - {class: sink, at: [6.65, 4.0], yaw: 90}

robot:
  model: hexmove_trigger_a
  start: {at: [6.2, 7], yaw: 0}

instruction: >
  Turn around and walk out of the study. Turn left and go down the hallway,
  and stop when you get to the stairs.

goal:
  at: [3.25, 3.8]
  radius: 1.5

limits:
  time_s: 180

expect:
  success: true
