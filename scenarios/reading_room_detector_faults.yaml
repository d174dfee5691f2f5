# A reading room with an armchair by the window wall and a sofa along the far end; the
# detector sometimes calls the sofa an armchair, sees chairs that are not there, and the
# depth is noisier than nominal.
format: testbench/v1
name: reading_room_detector_faults
description: Past the armchair, left to the sofa, with label confusion, false positives and depth noise.
seed: 37

world:
  rooms:
    - {name: reading_room, min: [0, 0], max: [8, 6]}
    - {name: hallway, min: [-2.5, 0], max: [0, 6]}   # behind the door: the door leads somewhere
  doors:
    - {at: [0, 1.5], width: 1.0}
  objects:
    - {class: armchair, at: [4.0, 0.55]}
    - {class: lamp, at: [3.2, 0.35]}
    - {class: sofa, at: [6.9, 4.2], yaw: 90}
    - {class: table, at: [5.7, 4.2], yaw: 90, size: [1.0, 0.5, 0.45], id: coffee_table}
    - {class: bookshelf, at: [0.23, 4.5], yaw: 270}
    - {class: bookshelf, at: [2.0, 5.77], yaw: 180}
    - {class: plant, at: [7.6, 0.4]}
    - {class: rug, at: [5.2, 4.2], size: [2.0, 1.6, 0.01]}
    - {class: picture, at: [7.93, 4.2], yaw: 90}

robot:
  model: hexmove_trigger_a
  start: {at: [1, 1.5], yaw: 0}

instruction: >
  Walk past the armchair, then turn left and stop next to the sofa.

goal:
  at: [5.9, 2.9]
  radius: 1.5

limits:
  time_s: 150

faults:
  - {type: detector_confusion, probability: 0.3, from: sofa, to: armchair}
  - {type: detector_false_positive, rate_per_frame: 0.05, label: chair}
  - {type: depth_noise, sigma_at_2m: 0.03}

expect:
  success: true
