# An entry and a kitchen with an island; the camera drops frames, goes silent for 4 s,
# and the detector misses objects now and then.
format: testbench/v1
name: kitchen_camera_faults
description: Into the kitchen to the fridge while the camera drops frames and stops for a few seconds.
seed: 35

world:
  rooms:
    - {name: entry, min: [0, 0], max: [4, 3]}
    - {name: kitchen, min: [4, -1], max: [9, 5]}
  doors:
    - {at: [4, 1.6], width: 1.1, leaf: true}
  objects:
    - {class: refrigerator, at: [8.6, 4.6], yaw: 180}
    - {class: counter, at: [6.6, 4.65], yaw: 180}
    - {class: sink, at: [5.2, 4.7], yaw: 180}
    - {class: counter, at: [6.5, 1.0], size: [1.6, 0.8, 0.9], id: kitchen_island}
    - {class: chair, at: [6.1, 0.3], size: [0.4, 0.4, 0.75], id: stool_1}
    - {class: chair, at: [6.9, 0.3], size: [0.4, 0.4, 0.75], id: stool_2}
    - {class: trash_can, at: [8.7, -0.7]}
    - {class: cabinet, at: [0.3, 2.3], yaw: 270, id: shoe_cabinet}
    - {class: plant, at: [3.6, 2.6]}
    - {class: picture, at: [2.0, 2.93], yaw: 180}

robot:
  model: hexmove_trigger_a
  start: {at: [1, 1.5], yaw: 0}

instruction: >
  Go into the kitchen and stop in front of the fridge.

goal:
  at: [8.6, 3.5]
  radius: 1.0

limits:
  time_s: 180

faults:
  - {type: camera_dropout, probability: 0.15}
  - {type: sensor_stop, sensor: camera, start_s: 5, duration_s: 4}
  - {type: detector_miss, probability: 0.2}

expect:
  success: true
