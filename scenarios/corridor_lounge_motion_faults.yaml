# A corridor into a lounge; the odometry drifts, commands arrive late and the robot is
# shoved sideways once on the way.
format: testbench/v1
name: corridor_lounge_motion_faults
description: Corridor to the couch under odometry drift, command latency and a push.
seed: 36

world:
  rooms:
    - {name: corridor, min: [0, 0], max: [8, 1.6]}
    - {name: lounge, min: [8, -1.5], max: [13, 4.5]}
  doors:
    - {at: [8, 0.8], width: 1.1}
  objects:
    - {class: plant, at: [0.35, 1.25]}
    - {class: picture, at: [4.0, 1.53], yaw: 180}
    - {class: sofa, at: [11.0, 4.0], yaw: 180}
    - {class: table, at: [11.6, 2.7], size: [1.0, 0.6, 0.45], id: coffee_table}
    - {class: armchair, at: [12.4, 1.2], yaw: 90}
    - {class: tv, at: [11.0, -1.2]}
    - {class: lamp, at: [8.4, 4.1]}
    - {class: bookshelf, at: [12.77, -0.3], yaw: 90}

robot:
  model: hexmove_trigger_a
  start: {at: [1, 0.8], yaw: 0}

instruction: >
  Walk to the end of the corridor and into the lounge, then stop by the couch.

goal:
  at: [9.6, 3.2]
  radius: 1.5

limits:
  time_s: 180

faults:
  - {type: odometry_drift, per_m: 0.02}
  - {type: command_latency, latency_s: 0.15}
  - {type: push, start_s: 15, duration_s: 0.2, force: [0, 40, 0]}

expect:
  success: true
