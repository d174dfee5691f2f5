# A living room arranged round a fireplace: two armchairs face it with a gap between them.
format: testbench/v1
name: living_room_weave
description: Between the two armchairs, stop in front of the fireplace.
seed: 25

world:
  rooms:
    - {name: living_room, min: [0, 0], max: [7, 6]}
    - {name: hallway, min: [-1.5, 1], max: [0, 5]}
  doors:
    - {at: [0, 3], width: 1.2}
  objects:
    - {class: armchair, at: [3.2, 1.9], yaw: 90}
    - {class: armchair, at: [3.2, 4.1], yaw: 90}
    - {class: rug, at: [4.8, 3.0], size: [2.0, 2.6, 0.01]}
    - {class: fireplace, at: [6.7, 3.0], yaw: 90}
    - {class: sofa, at: [3.2, 5.5], yaw: 180}
    - {class: tv, at: [3.2, 0.3]}
    - {class: lamp, at: [0.4, 5.6]}
    - {class: bookshelf, at: [6.77, 5.3], yaw: 90}
    - {class: plant, at: [6.6, 0.4]}
    - {class: picture, at: [6.93, 3.0], yaw: 90}
    - {class: cabinet, at: [-1.2, 4.3], yaw: 270}

robot:
  model: hexmove_trigger_a
  start: {at: [0.9, 3.0], yaw: 0}

instruction: >
  Walk in between the two armchairs and stop in front of the fireplace.

goal:
  at: [5.5, 3.0]
  radius: 1.0

limits:
  time_s: 120

expect:
  success: true
