# Three bedrooms alike on the right of a hallway, two doors on its left: an ordinal.
format: testbench/v1
name: hallway_second_door
description: Down the hallway, into the second door on the right, to the foot of the bed.
seed: 23

world:
  rooms:
    - {name: hallway, min: [0, 4], max: [13, 5.5]}
    - {name: bedroom_1, min: [0, 0], max: [4.3, 4]}
    - {name: bedroom_2, min: [4.3, 0], max: [8.6, 4]}
    - {name: bedroom_3, min: [8.6, 0], max: [13, 4]}
    - {name: bathroom, min: [0, 5.5], max: [4, 9]}
    - {name: living_room, min: [4, 5.5], max: [13, 9]}
  doors:
    - {at: [3.3, 4], width: 1.0, leaf: true}
    - {at: [7.6, 4], width: 1.0, leaf: true}
    - {at: [11.9, 4], width: 1.0, leaf: true}
    - {at: [2.2, 5.5], width: 0.9}
    - {at: [6.0, 5.5], width: 1.2}
  objects:
    - {class: bed, at: [2.15, 1.1], yaw: 90}
    - {class: cabinet, at: [0.4, 0.5], yaw: 270, size: [0.5, 0.45, 0.6]}
    - {class: bed, at: [6.45, 1.1], yaw: 90}
    - {class: cabinet, at: [4.7, 0.5], yaw: 270, size: [0.5, 0.45, 0.6]}
    - {class: cabinet, at: [8.25, 2.0], yaw: 90, size: [1.2, 0.6, 2.0], id: wardrobe}
    - {class: bed, at: [10.8, 1.1], yaw: 90}
    - {class: cabinet, at: [9.0, 0.5], yaw: 270, size: [0.5, 0.45, 0.6]}
    - {class: desk, at: [12.6, 2.5], yaw: 90}
    - {class: toilet, at: [0.5, 8.5], yaw: 270}
    - {class: sink, at: [3.65, 8.0], yaw: 90}
    - {class: sofa, at: [8.5, 8.5], yaw: 180}
    - {class: tv, at: [8.5, 6.0]}
    - {class: plant, at: [12.6, 5.1]}
    - {class: picture, at: [9.5, 5.43]}

robot:
  model: hexmove_trigger_a
  start: {at: [0.8, 4.75], yaw: 0}

instruction: >
  Walk straight down the hallway and go into the second door on your right.
  Stop at the foot of the bed.

goal:
  at: [6.45, 2.8]
  radius: 1.5

limits:
  time_s: 180

expect:
  success: true
