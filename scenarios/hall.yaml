# The example of docs/scenario-format.md: down the hall, through the door, stop by the sofa.
format: testbench/v1
name: hall
description: Down the hall, through the door, stop by the sofa.
seed: 7

world:
  rooms:
    - {name: hall, min: [0, 0], max: [12, 4]}
    - {name: lounge, min: [12, 0], max: [18, 8]}
  doors:
    - {at: [12, 2], width: 1.0, leaf: true}
  walls:
    - {from: [4, 4], to: [4, 2.5]}
  objects:
    - {class: sofa, at: [16, 6.5], yaw: 180}
    - {class: chair, at: [6, 1], yaw: 90, id: chair_left}
    - {class: table, at: [15, 2], size: [1.2, 0.8, 0.75], color: [0.6, 0.4, 0.2]}
  wall_height: 2.5
  floor_color: [0.8, 0.8, 0.8]

robot:
  model: hexmove_trigger_a
  start: {at: [1, 2], yaw: 0}

instruction: >
  Walk down the hall and go through the door at the end.
  Turn left and stop next to the sofa.

goal:
  at: [16, 5.5]
  radius: 1.0

reference_path: [[1, 2], [12, 2], [15.5, 4.5], [16, 5.5]]

limits:
  time_s: 300
  distance_m: 100

sensors:
  camera: {width: 320, height: 200, rate_hz: 5, depth_noise: true}
  pose: {drift_per_m: 0.01}

agent:
  kind: gcvln

expect:
  success: true
