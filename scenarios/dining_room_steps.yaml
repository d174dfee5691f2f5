# A dining room: a table with four chairs in the middle, a bookcase on the far wall.
format: testbench/v1
name: dining_room_steps
description: Five steps forward, right past the table, stop in front of the bookcase.
seed: 29

world:
  rooms:
    - {name: dining_room, min: [0, 0], max: [8, 7]}
    - {name: kitchen, min: [-4, 3.5], max: [0, 7]}
  doors:
    - {at: [0, 5.3], width: 1.2}
  objects:
    - {class: table, at: [4.75, 3.4]}
    - {class: chair, at: [4.4, 2.6]}
    - {class: chair, at: [5.1, 2.6]}
    - {class: chair, at: [4.4, 4.2], yaw: 180}
    - {class: chair, at: [5.1, 4.2], yaw: 180}
    - {class: bookshelf, at: [4.75, 0.25]}
    - {class: cabinet, at: [7.7, 3.4], yaw: 90, size: [1.6, 0.5, 0.9], id: sideboard}
    - {class: plant, at: [0.4, 0.4]}
    - {class: lamp, at: [7.6, 6.6]}
    - {class: picture, at: [4.75, 6.93], yaw: 180}
    - {class: counter, at: [-2.0, 6.65], yaw: 180}
    - {class: refrigerator, at: [-3.55, 6.55], yaw: 180}

robot:
  model: hexmove_trigger_a
  start: {at: [1.0, 5.3], yaw: 0}

instruction: >
  Take five steps forward, turn right and walk past the table. Stop in front of the bookcase.

goal:
  at: [4.75, 1.2]
  radius: 1.0

limits:
  time_s: 150

expect:
  success: true
