# There is no piano in this flat: the agent must search within its budget and give up.
# The goal marks the study's far corner, where nothing the instruction names can be;
# a run that stops there by chance would be a false success.
format: testbench/v1
name: living_room_no_piano
description: The object named does not exist anywhere; expect a clean give-up (search_bound).
seed: 38

world:
  rooms:
    - {name: living_room, min: [0, 0], max: [6, 5]}
    - {name: study, min: [6, 0], max: [9, 5]}
  doors:
    - {at: [6, 3.5], width: 1.0, leaf: true}
  objects:
    - {class: sofa, at: [3.0, 4.5], yaw: 180}
    - {class: tv, at: [3.0, 0.3]}
    - {class: table, at: [3.0, 2.4], size: [1.0, 0.6, 0.45], id: coffee_table}
    - {class: armchair, at: [0.6, 2.4], yaw: 270}
    - {class: lamp, at: [5.6, 4.6]}
    - {class: desk, at: [8.6, 3.5], yaw: 90}
    - {class: chair, at: [8.0, 3.5], yaw: 270}
    - {class: bookshelf, at: [7.5, 4.77], yaw: 180}

robot:
  model: hexmove_trigger_a
  start: {at: [1.2, 1.0], yaw: 0}

instruction: >
  Walk over to the piano and stand next to it.

goal:
  at: [8.3, 0.8]
  radius: 1.0

limits:
  time_s: 150

expect:
  success: false
  stop_reason: search_bound
