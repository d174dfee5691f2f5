# An office with an island desk and a low filing cabinet as a divider; reception beyond.
format: testbench/v1
name: office_weave_desk_cabinet
description: Between two different objects (a desk and a cabinet), out the door, near the plant.
seed: 34

world:
  rooms:
    - {name: office, min: [0, 0], max: [6, 5]}
    - {name: reception, min: [6, 0], max: [10, 5]}
  doors:
    - {at: [6, 2.5], width: 1.0, leaf: true}
  objects:
    - {class: desk, at: [3.0, 1.6]}
    - {class: chair, at: [3.0, 1.0], id: desk_chair}
    - {class: cabinet, at: [3.0, 3.5], size: [1.2, 0.45, 0.9], id: filing_cabinet}
    - {class: bookshelf, at: [0.23, 4.2], yaw: 270}
    - {class: trash_can, at: [0.3, 0.3]}
    - {class: picture, at: [3.0, 4.93], yaw: 180}
    - {class: plant, at: [9.6, 4.6]}
    - {class: sofa, at: [8.0, 0.5]}
    - {class: table, at: [8.0, 1.5], size: [1.0, 0.5, 0.45], id: coffee_table}
    - {class: counter, at: [7.5, 3.9], size: [1.6, 0.6, 1.1], id: reception_desk}

robot:
  model: hexmove_trigger_a
  start: {at: [0.9, 2.5], yaw: 0}

instruction: >
  Walk between the desk and the cabinet, then go out the door and wait near the plant.

goal:
  at: [9.0, 3.5]
  radius: 1.5

limits:
  time_s: 150

expect:
  success: true
