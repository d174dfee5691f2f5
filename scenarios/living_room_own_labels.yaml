# A living room whose furniture carries its own names: the detector and the ground truth report
# "loveseat", "grey couch" and "cupboard" instead of the classes' labels.
format: testbench/v1
name: living_room_own_labels
description: Past the loveseat, stop at the cupboard beside the grey couch.
seed: 41

world:
  rooms:
    - {name: entrance_hall, min: [0, 1.5], max: [3, 3.5]}
    - {name: living_room, min: [3, 0], max: [10, 6]}
  doors:
    - {at: [3, 2.5], width: 1.1}
  objects:
    - {class: sofa, at: [5.5, 2.0], yaw: 270, size: [1.4, 0.85, 0.8], label: loveseat}
    - {class: sofa, at: [8.2, 5.4], yaw: 180, label: grey couch, color: [0.55, 0.55, 0.58]}
    - {class: cabinet, at: [9.7, 3.2], yaw: 90, size: [1.0, 0.45, 1.0], label: cupboard}
    - {class: lamp, at: [4.5, 5.6]}
    - {class: plant, at: [9.6, 0.5]}
    - {class: rug, at: [7.0, 2.0], size: [2.4, 2.0, 0.01]}

robot:
  model: hexmove_trigger_a
  start: {at: [1.0, 2.5], yaw: 0}

instruction: >
  Go into the living room and walk past the loveseat. Stop in front of the cupboard.

goal:
  at: [8.9, 3.2]
  radius: 1.0

limits:
  time_s: 150

expect:
  success: true
