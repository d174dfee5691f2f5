# A hallway with a bedroom and a bathroom on one side and the living room on the other.
format: testbench/v1
name: bathroom_go_to
description: A REVERIE-style errand with no direction word, in a room out of sight from the start.
seed: 33

world:
  rooms:
    - {name: living_room, min: [0, 0], max: [9, 3]}
    - {name: hallway, min: [0, 3], max: [9, 4.4]}
    - {name: bedroom, min: [0, 4.4], max: [5, 8.4]}
    - {name: bathroom, min: [6, 4.4], max: [9, 7.4]}
  doors:
    - {at: [4.5, 3], width: 1.2}
    - {at: [2.5, 4.4], width: 1.0, leaf: true}
    - {at: [7, 4.4], width: 1.0, leaf: true}
  walls:
    - {from: [5, 4.4], to: [6, 4.4]}
  objects:
    - {class: sink, at: [8.65, 6.0], yaw: 90}
    - {class: toilet, at: [8.6, 5.0], yaw: 90}
    - {class: bathtub, at: [6.95, 6.95]}
    - {class: trash_can, at: [6.3, 4.8]}
    - {class: bed, at: [2.5, 7.5]}
    - {class: cabinet, at: [4.65, 6.0], yaw: 90}
    - {class: lamp, at: [0.4, 8.0]}
    - {class: sofa, at: [3.0, 0.5]}
    - {class: tv, at: [3.0, 2.3], yaw: 180}
    - {class: armchair, at: [6.5, 0.8]}
    - {class: plant, at: [8.6, 2.6]}
    - {class: picture, at: [5.8, 3.07]}

robot:
  model: hexmove_trigger_a
  start: {at: [0.9, 3.7], yaw: 0}

instruction: >
  Go to the bathroom at the end of the hall and wipe the sink.

goal:
  at: [7.9, 6.0]
  radius: 1.5

limits:
  time_s: 180

# A known failure (README): GC-VLN stops in the bathroom's doorway against the open leaf and
# does not get in. No `expect` until it passes.
