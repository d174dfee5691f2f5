# The pose sensor falls silent for 20 s, twice the agent's sensor timeout: the run must
# end with a fault and the robot held still, not drive on blind.
format: testbench/v1
name: hallway_pose_lost
description: Pose silence longer than sensor_timeout_s ends the run (stop_reason fault).
seed: 39

world:
  rooms:
    - {name: hallway, min: [0, 0], max: [10, 1.6]}
    - {name: bedroom, min: [3, 1.6], max: [7, 5.6]}
  doors:
    - {at: [5, 1.6], width: 1.0, leaf: true}
  objects:
    - {class: plant, at: [9.6, 0.8]}
    - {class: cabinet, at: [0.3, 0.8], yaw: 270, size: [0.8, 0.4, 1.0], id: shoe_cabinet}
    - {class: picture, at: [2.5, 1.53], yaw: 180}
    - {class: bed, at: [5.0, 4.75]}

robot:
  model: hexmove_trigger_a
  start: {at: [1, 0.8], yaw: 0}

instruction: >
  Go down the hallway and stop at the plant at the far end.

goal:
  at: [8.8, 0.8]
  radius: 1.5

limits:
  time_s: 120

faults:
  - {type: sensor_stop, sensor: pose, start_s: 6, duration_s: 20}

expect:
  success: false
  stop_reason: fault
