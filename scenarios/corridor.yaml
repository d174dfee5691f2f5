# A corridor with two rooms off it; the instruction picks the second door.
format: testbench/v1
name: corridor
description: Along the corridor, through the second door, stop by the bookshelf.
seed: 3

world:
  rooms:
    - {name: corridor, min: [0, 0], max: [14, 2]}
    - {name: lab, min: [3, 2], max: [8, 7]}
    - {name: storage, min: [8, 2], max: [14, 7]}
  doors:
    - {at: [5, 2], width: 1.0}
    - {at: [11, 2], width: 1.0, leaf: true}
  objects:
    - {class: plant, at: [0.35, 1.65]}
    - {class: picture, at: [7.0, 0.07]}
    - {class: trash_can, at: [13.6, 0.3]}
    - {class: desk, at: [5.5, 6.6], yaw: 180}
    - {class: chair, at: [5.5, 5.9], yaw: 180}
    - {class: cabinet, at: [3.3, 4.5], yaw: 270}
    - {class: cabinet, at: [9.0, 6.7], yaw: 180}
    - {class: bookshelf, at: [13.775, 5.0], yaw: 90}

robot:
  model: hexmove_trigger_a
  start: {at: [1, 1], yaw: 0}

instruction: >
  Walk down the corridor and go past the first door on your left.
  Go through the second door and stop next to the bookshelf.

goal:
  at: [12.9, 5.0]
  radius: 1.0

limits:
  time_s: 240

agent:
  kind: gcvln

expect:
  success: true
