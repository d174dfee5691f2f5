# Two rooms: an office with two desks and a meeting room with a table and a TV.
format: testbench/v1
name: office
description: From the office into the meeting room, stop in front of the TV.
seed: 11

world:
  rooms:
    - {name: office, min: [0, 0], max: [6, 5]}
    - {name: meeting_room, min: [6, 0], max: [10, 5]}
  doors:
    - {at: [6, 4], width: 1.0, leaf: true}
  objects:
    - {class: desk, at: [1.5, 4.3]}
    - {class: chair, at: [1.5, 3.6], yaw: 180, id: desk_chair}
    - {class: desk, at: [4.0, 4.3]}
    - {class: chair, at: [4.0, 3.6], yaw: 180}
    - {class: bookshelf, at: [0.25, 2.0], yaw: 270}
    - {class: trash_can, at: [2.75, 4.65]}
    - {class: plant, at: [5.6, 0.4]}
    - {class: table, at: [8.0, 2.5], yaw: 90}
    - {class: chair, at: [7.3, 2.5], yaw: 270}
    - {class: chair, at: [8.7, 2.5], yaw: 90}
    - {class: tv, at: [8.0, 0.3]}
    - {class: picture, at: [3.0, 0.07], id: whiteboard, size: [1.2, 0.03, 0.8]}

robot:
  model: hexmove_trigger_a
  start: {at: [1.5, 1.5], yaw: 90}

instruction: >
  Head for the door on the right side of the office and go into the meeting room.
  Walk past the table and stop in front of the TV.

goal:
  at: [8.0, 1.15]
  radius: 1.0

agent:
  kind: gcvln

expect:
  success: true
