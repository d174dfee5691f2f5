# A kitchen opening onto a dining room through a wide doorway without a door.
format: testbench/v1
name: kitchen
description: Across the kitchen and through the opening to the far end of the dining table.
seed: 5

world:
  rooms:
    - {name: kitchen, min: [0, 0], max: [6, 5]}
    - {name: dining_room, min: [6, 0], max: [10, 5]}
  doors:
    - {at: [6, 2.5], width: 1.6}
  objects:
    - {class: refrigerator, at: [0.45, 4.5], yaw: 180}
    - {class: sink, at: [1.7, 4.65], yaw: 180}
    - {class: counter, at: [3.0, 4.6], yaw: 180}
    - {class: trash_can, at: [4.3, 4.7]}
    - {class: rug, at: [8.0, 2.5], size: [2.6, 2.0, 0.01]}
    - {class: table, at: [8.0, 2.5]}
    - {class: chair, at: [7.6, 1.75]}
    - {class: chair, at: [8.4, 1.75]}
    - {class: chair, at: [7.6, 3.25], yaw: 180}
    - {class: chair, at: [8.4, 3.25], yaw: 180}
    - {class: lamp, at: [9.6, 4.6]}

robot:
  model: hexmove_trigger_a
  start: {at: [1, 2.5], yaw: 0}

instruction: >
  Walk straight across the kitchen with the counter and the fridge on your left,
  go through the wide opening into the dining room and stop at the far end of the table.

goal:
  at: [9.3, 2.5]
  radius: 1.0

agent:
  kind: gcvln

# A known failure (README): on its seed GC-VLN stops beside the table's far end, 1.1 m from
# the goal (radius 1.0 m). No `expect` until it passes.
