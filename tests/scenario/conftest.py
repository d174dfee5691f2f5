"""A valid scenario text (the format page's example, trimmed) that tests break one way each."""

from __future__ import annotations

import pytest

VALID = """\
format: testbench/v1
name: hall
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
robot:
  model: hexmove_trigger_a
  start: {at: [1, 2], yaw: 0}
instruction: >
  Walk down the hall and go through the door at the end.
  Turn left and stop next to the sofa.
goal:
  at: [16, 5.5]
  radius: 1.0
agent:
  kind: reference
  params: {exclusion_radius_m: 1.0}
faults:
  - {type: camera_dropout, probability: 0.1}
  - {type: sensor_stop, sensor: camera, start_s: 30, duration_s: 5}
"""


@pytest.fixture
def valid_text() -> str:
    return VALID
