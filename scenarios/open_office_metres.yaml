# An open-plan office with desks along the walls and an empty middle.
format: testbench/v1
name: open_office_metres
description: Stated distances in metres, a turn between them, no landmark at all.
seed: 27

world:
  rooms:
    - {name: open_office, min: [0, 0], max: [9, 7]}
    - {name: hallway, min: [-2.5, 0], max: [0, 7]}   # behind the door: the door leads somewhere
  doors:
    - {at: [0, 1.5], width: 1.0}
  objects:
    - {class: desk, at: [2.0, 6.6], yaw: 180}
    - {class: chair, at: [2.0, 5.95], yaw: 180}
    - {class: desk, at: [4.0, 6.6], yaw: 180}
    - {class: chair, at: [4.0, 5.95], yaw: 180}
    - {class: desk, at: [6.0, 6.6], yaw: 180}
    - {class: chair, at: [6.0, 5.95], yaw: 180}
    - {class: bookshelf, at: [8.77, 4.5], yaw: 90}
    - {class: bookshelf, at: [8.77, 3.5], yaw: 90}
    - {class: plant, at: [8.6, 0.4]}
    - {class: trash_can, at: [7.5, 6.7]}
    - {class: cabinet, at: [4.0, 0.3]}
    - {class: cabinet, at: [5.0, 0.3]}
    - {class: picture, at: [3.0, 0.07], size: [1.2, 0.03, 0.8], id: whiteboard}

robot:
  model: hexmove_trigger_a
  start: {at: [1.5, 1.5], yaw: 0}

instruction: >
  Go straight for 4 meters, turn left and walk 2 meters, then stop.

goal:
  at: [5.5, 3.5]
  radius: 1.0

limits:
  time_s: 120

expect:
  success: true
