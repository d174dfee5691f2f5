# A music room: an upright piano against the far side wall, a reading corner.
format: testbench/v1
name: music_room_feet
description: About ten feet straight ahead, then left to the piano.
seed: 28

world:
  rooms:
    - {name: music_room, min: [0, 0], max: [7, 5]}
    - {name: hallway, min: [-2.5, 0], max: [0, 5]}   # behind the door: the door leads somewhere
  doors:
    - {at: [0, 2.5], width: 1.0}
  objects:
    - {class: piano, at: [4.0, 4.6], yaw: 180}
    - {class: chair, at: [4.0, 3.95], id: piano_stool, size: [0.6, 0.35, 0.5]}
    - {class: armchair, at: [0.8, 4.3], yaw: 180}
    - {class: lamp, at: [1.6, 4.6]}
    - {class: bookshelf, at: [6.77, 2.5], yaw: 90}
    - {class: rug, at: [4.5, 2.0], size: [2.4, 1.6, 0.01]}
    - {class: plant, at: [6.6, 0.4]}
    - {class: picture, at: [4.0, 0.07]}

robot:
  model: hexmove_trigger_a
  start: {at: [0.8, 2.5], yaw: 0}

instruction: >
  Go straight ahead about ten feet, then turn left and stop beside the piano.

goal:
  at: [4.9, 3.7]
  radius: 1.5

limits:
  time_s: 120

expect:
  success: true
