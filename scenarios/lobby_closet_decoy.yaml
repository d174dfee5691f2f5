# A lobby with two doors in its east wall: the one straight ahead is a storage closet
# in the corner of the building, the other opens into the lounge.
format: testbench/v1
name: lobby_closet_decoy
description: The nearer door is a closet where "turn left and walk three metres" has no room; backtrack to the lounge door.
seed: 30

world:
  rooms:
    - {name: lobby, min: [0, 0], max: [5, 7]}
    - {name: closet, min: [5, 5.2], max: [6.6, 7]}
    - {name: lounge, min: [5, 0], max: [11, 5.2]}
  doors:
    - {at: [5, 6.1], width: 0.9}
    - {at: [5, 1.2], width: 1.0, leaf: true}
  objects:
    - {class: bookshelf, at: [6.35, 6.1], yaw: 90, id: closet_shelves}
    - {class: cabinet, at: [0.3, 5.5], yaw: 270, size: [1.2, 0.5, 1.0], id: coat_cabinet}
    - {class: plant, at: [0.4, 0.4]}
    - {class: chair, at: [2.0, 6.6], yaw: 180}
    - {class: chair, at: [2.8, 6.6], yaw: 180}
    - {class: picture, at: [2.5, 0.07]}
    - {class: sofa, at: [7.6, 4.65], yaw: 180}
    - {class: table, at: [7.6, 3.4], size: [1.0, 0.6, 0.45], id: coffee_table}
    - {class: armchair, at: [10.3, 3.6], yaw: 90}
    - {class: tv, at: [8.0, 0.3]}
    - {class: lamp, at: [10.6, 4.8]}
    - {class: rug, at: [7.8, 2.8], size: [2.4, 1.8, 0.01]}

robot:
  model: hexmove_trigger_a
  start: {at: [1, 3.6], yaw: 15}

instruction: >
  Go through the door, turn left and walk about three metres, then wait next to the couch.

goal:
  at: [6.1, 3.8]
  radius: 1.5

limits:
  time_s: 240

expect:
  success: true
