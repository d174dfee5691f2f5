# A sitting room with the fireplace on one end wall and a piano on the other.
format: testbench/v1
name: fireplace_piano_front_back
description: Fireplace behind, piano in front; stop at the lamp beside the piano.
seed: 32

world:
  rooms:
    - {name: sitting_room, min: [0, 0], max: [8, 6]}
  doors:
    - {at: [4, 0], width: 1.0}
  objects:
    - {class: fireplace, at: [0.3, 3.0], yaw: 270}
    - {class: piano, at: [7.65, 3.0], yaw: 90}
    - {class: lamp, at: [7.6, 4.3]}
    - {class: sofa, at: [4.0, 5.5], yaw: 180}
    - {class: table, at: [4.0, 4.4], size: [1.0, 0.6, 0.45], id: coffee_table}
    - {class: armchair, at: [1.2, 5.3], yaw: 225}
    - {class: bookshelf, at: [6.0, 0.25]}
    - {class: plant, at: [0.4, 0.4]}
    - {class: rug, at: [4.0, 3.0], size: [3.0, 2.0, 0.01]}
    - {class: picture, at: [0.07, 4.5], yaw: 270}

robot:
  model: hexmove_trigger_a
  start: {at: [1.4, 3.0], yaw: 0}

instruction: >
  With the fireplace behind you, walk across the room with the piano in front of you
  and stop at the lamp beside it.

goal:
  at: [6.8, 4.2]
  radius: 1.0

limits:
  time_s: 120

expect:
  success: true
