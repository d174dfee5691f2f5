# Two offices furnished alike, their doors facing each other across a corridor:
# only the turn tells them apart.
format: testbench/v1
name: corridor_two_doors
description: Two look-alike doors face each other; the right-hand one leads to the goal.
seed: 22

world:
  rooms:
    - {name: corridor, min: [0, 4], max: [9, 5.4]}
    - {name: office_north, min: [3, 5.4], max: [7, 9]}
    - {name: office_south, min: [3, 0], max: [7, 4]}
  doors:
    - {at: [5, 4], width: 1.0, leaf: true}
    - {at: [5, 5.4], width: 1.0, leaf: true}
  objects:
    - {class: desk, at: [5, 0.4]}
    - {class: chair, at: [5, 1.05], yaw: 180}
    - {class: cabinet, at: [3.3, 2.0], yaw: 270}
    - {class: plant, at: [6.6, 3.6]}
    - {class: desk, at: [5, 8.6], yaw: 180}
    - {class: chair, at: [5, 7.95]}
    - {class: cabinet, at: [6.7, 7.4], yaw: 90}
    - {class: plant, at: [3.4, 5.8]}
    - {class: trash_can, at: [8.7, 5.1]}
    - {class: picture, at: [2.0, 5.33]}

robot:
  model: hexmove_trigger_a
  start: {at: [1, 4.7], yaw: 0}

instruction: >
  Walk along the corridor and turn right through the open door. Wait next to the desk.

goal:
  at: [5.0, 1.9]
  radius: 1.5

limits:
  time_s: 150

expect:
  success: true
