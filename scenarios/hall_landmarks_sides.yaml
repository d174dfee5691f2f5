# A long entrance hall with a bookshelf on one side and a plant on the other,
# ending in a door to the dining room.
format: testbench/v1
name: hall_landmarks_sides
description: Landmarks on the right and the left along a hall, through the door at its end, by the table.
seed: 31

world:
  rooms:
    - {name: hall, min: [0, 0], max: [10, 2.4]}
    - {name: dining_room, min: [10, -1.5], max: [15, 4]}
  doors:
    - {at: [10, 1.2], width: 1.0, leaf: true}
  objects:
    - {class: bookshelf, at: [2.6, 0.25]}
    - {class: plant, at: [3.4, 2.05]}
    - {class: picture, at: [7.5, 2.33], yaw: 180}
    - {class: cabinet, at: [0.3, 0.6], yaw: 270, size: [0.8, 0.4, 1.0], id: shoe_cabinet}
    - {class: table, at: [12.5, 1.2]}
    - {class: chair, at: [12.15, 0.55]}
    - {class: chair, at: [12.85, 0.55]}
    - {class: chair, at: [12.15, 1.85], yaw: 180}
    - {class: chair, at: [12.85, 1.85], yaw: 180}
    - {class: cabinet, at: [14.7, 1.2], yaw: 90, size: [1.6, 0.5, 0.9], id: sideboard}
    - {class: lamp, at: [14.6, 3.6]}
    - {class: plant, at: [10.4, -1.1]}

robot:
  model: hexmove_trigger_a
  start: {at: [1, 1.2], yaw: 0}

instruction: >
  Walk down the hall with the bookshelf on your right and the plant on your left,
  and go through the door at the end. Stop by the table.

goal:
  at: [11.3, 1.2]
  radius: 1.5

limits:
  time_s: 180

expect:
  success: true
