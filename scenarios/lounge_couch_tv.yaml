# An entrance hall opening into a living room whose couch faces the television.
format: testbench/v1
name: lounge_couch_tv
description: Into the living room, past the couch, stop in front of the television.
seed: 26

world:
  rooms:
    - {name: entrance_hall, min: [0, 1.5], max: [3, 3.5]}
    - {name: living_room, min: [3, 0], max: [10, 6]}
  doors:
    - {at: [3, 2.5], width: 1.1}
  objects:
    - {class: sofa, at: [5.5, 2.0], yaw: 270}
    - {class: table, at: [7.2, 2.0], yaw: 90, size: [1.0, 0.5, 0.45], id: coffee_table}
    - {class: tv, at: [9.7, 2.0], yaw: 90}
    - {class: armchair, at: [8.0, 5.2], yaw: 180}
    - {class: lamp, at: [4.5, 5.6]}
    - {class: plant, at: [9.6, 5.6]}
    - {class: bookshelf, at: [3.25, 5.0], yaw: 270}
    - {class: rug, at: [7.0, 2.0], size: [2.4, 2.0, 0.01]}
    - {class: cabinet, at: [0.3, 2.5], yaw: 270, size: [1.0, 0.4, 0.9], id: shoe_cabinet}
    - {class: picture, at: [6.5, 5.93], yaw: 180}

robot:
  model: hexmove_trigger_a
  start: {at: [1.0, 2.5], yaw: 0}

instruction: >
  Go into the living room and walk past the couch. Stop in front of the television.

goal:
  at: [8.5, 2.0]
  radius: 1.0

limits:
  time_s: 150

expect:
  success: true
