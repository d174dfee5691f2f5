# A flat: bedroom and bathroom on one side of a hallway, kitchen and living room on the other.
format: testbench/v1
name: kitchen_across_hall
description: Out of the bedroom, across the hallway into the kitchen, wait by the fridge.
seed: 24

world:
  rooms:
    - {name: bedroom, min: [0, 0], max: [5, 4]}
    - {name: bathroom, min: [5, 0], max: [8, 4]}
    - {name: hallway, min: [0, 4], max: [11, 5.4]}
    - {name: kitchen, min: [0, 5.4], max: [5.5, 9.4]}
    - {name: living_room, min: [5.5, 5.4], max: [11, 9.4]}
  doors:
    - {at: [3.5, 4], width: 1.0, leaf: true}
    - {at: [6.5, 4], width: 0.9, leaf: true}
    - {at: [3.5, 5.4], width: 1.1}
    - {at: [8, 5.4], width: 1.2}
  objects:
    - {class: bed, at: [0.9, 2.0], yaw: 90}
    - {class: cabinet, at: [0.35, 3.5], yaw: 270, size: [0.5, 0.45, 0.6]}
    - {class: cabinet, at: [4.65, 1.2], yaw: 90, size: [1.2, 0.6, 2.0], id: wardrobe}
    - {class: rug, at: [2.6, 2.0], size: [1.6, 1.2, 0.01]}
    - {class: toilet, at: [7.6, 0.45], yaw: 0}
    - {class: sink, at: [7.65, 2.5], yaw: 90}
    - {class: bathtub, at: [5.9, 1.6], yaw: 90}
    - {class: refrigerator, at: [5.0, 9.0], yaw: 180}
    - {class: counter, at: [3.4, 9.05], yaw: 180}
    - {class: sink, at: [2.1, 9.1], yaw: 180, id: kitchen_sink}
    - {class: table, at: [1.3, 7.2], yaw: 90, size: [1.2, 0.8, 0.75]}
    - {class: chair, at: [0.55, 7.2], yaw: 270}
    - {class: chair, at: [2.05, 7.2], yaw: 90}
    - {class: trash_can, at: [5.2, 5.8]}
    - {class: sofa, at: [8.2, 8.9], yaw: 180}
    - {class: tv, at: [8.2, 6.4]}
    - {class: armchair, at: [10.4, 8.0]}
    - {class: plant, at: [10.6, 4.7]}
    - {class: picture, at: [1.5, 5.33]}

robot:
  model: hexmove_trigger_a
  start: {at: [2.8, 1.6], yaw: 90}

instruction: >
  Leave the bedroom, cross the hall into the kitchen and wait by the fridge.

goal:
  at: [4.9, 8.1]
  radius: 1.5

limits:
  time_s: 180

expect:
  success: true
