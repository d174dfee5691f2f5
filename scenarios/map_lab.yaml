# A world from a lab's SLAM map: its occupied cells are the walls, the rooms name regions.
format: testbench/v1
name: map_lab
description: From a ROS map of a corridor and two rooms; along the corridor into the office, stop by the sofa.
seed: 4

world:
  map: maps/lab.yaml          # map_server YAML (scripts/make_lab_map.py wrote it)
  rooms:                      # regions only: with a map, rooms generate no walls
    - {name: corridor, min: [0, 0], max: [12, 2.2]}
    - {name: lab, min: [0, 2.2], max: [6, 7]}
    - {name: office, min: [6, 2.2], max: [12, 7]}
  objects:
    - {class: plant, at: [0.5, 1.7]}
    - {class: trash_can, at: [11.5, 0.5]}
    - {class: desk, at: [3.0, 6.45], yaw: 180}
    - {class: chair, at: [3.0, 5.8], yaw: 180}
    - {class: cabinet, at: [0.45, 4.5], yaw: 270}
    - {class: table, at: [7.8, 4.8]}
    - {class: bookshelf, at: [11.55, 4.5], yaw: 90}
    - {class: sofa, at: [10.0, 6.4], yaw: 180}
  wall_height: 2.5

robot:
  model: hexmove_trigger_a
  start: {at: [1.0, 1.1], yaw: 0}

instruction: >
  Walk down the corridor and go into the office on your left.
  Stop next to the sofa.

goal:
  at: [10.0, 5.5]
  radius: 1.0

reference_path: [[1.0, 1.1], [8.2, 1.1], [9.0, 1.7], [9.0, 3.0], [10.0, 5.5]]
  # through the middle of the office's doorway (x 8.4 .. 9.6)

limits:
  time_s: 240

expect:
  success: true
