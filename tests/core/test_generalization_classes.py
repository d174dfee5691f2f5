"""One small building per failure class of unseen scenarios, solved on its known map.

Each instruction failed on `testbench plan` before the rule that fixes it (a room left through
its door, a room left whose markers name another room, a door 12 m down a corridor, a stop in
front of a cabinet, a room entered from behind its wall, a door off the hall one stands in,
the TV of the room just entered, a foyer beside a hallway)
and is reached now; the rule's config switch brings the old outcome back.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from testbench.cli import main

HEADER = "format: testbench/v1\nseed: 5\n"
ROBOT = "robot:\n  model: hexmove_trigger_a\n  start: {{at: {at}, yaw: {yaw}}}\n"
TAIL = "limits:\n  time_s: 300\nagent:\n  kind: gcvln\nexpect:\n  success: true\n"

LEAVE = """name: leave_bedroom
world:
  rooms:
    - {name: bedroom, min: [0, 0], max: [5, 5]}
    - {name: hall, min: [5, 0], max: [8, 5]}
  doors:
    - {at: [5, 1.0], width: 1.0}
  objects:
    - {class: bed, at: [1.2, 3.8], yaw: 0}
    - {class: plant, at: [2.0, 0.4]}
    - {class: plant, at: [7.6, 2.6]}
instruction: Leave the bedroom and stop next to the plant.
goal: {at: [6.9, 2.3], radius: 1.0}
"""

LEAVE_OFFICE = """name: leave_office
world:
  rooms:
    - {name: office, min: [0, 0], max: [5, 5]}
    - {name: hall, min: [5, 0], max: [8, 5]}
  doors:
    - {at: [5, 1.0], width: 1.0}
  objects:
    - {class: table, at: [1.5, 3.5], size: [1.4, 0.8, 0.75]}
    - {class: chair, at: [1.5, 2.8]}
    - {class: plant, at: [2.0, 0.4]}
    - {class: plant, at: [7.6, 2.6]}
instruction: Exit the office and stop next to the plant.
goal: {at: [7.0, 2.6], radius: 1.0}
"""

CORRIDOR = """name: long_corridor
world:
  rooms:
    - {name: corridor, min: [0, 0], max: [14, 1.6]}
    - {name: lounge, min: [14, 0], max: [19, 5]}
  doors:
    - {at: [14, 0.8], width: 1.0}
  objects:
    - {class: plant, at: [0.3, 1.3]}
    - {class: sofa, at: [17.5, 4.4], yaw: 180}
instruction: Follow the corridor to the door at its end, go through it and stop next to the sofa.
goal: {at: [17.5, 3.4], radius: 1.0}
"""


FRONT = """name: cabinet_front
world:
  rooms:
    - {name: hallway, min: [0, 0], max: [6.6, 2.4]}
    - {name: office, min: [3.4, 2.4], max: [6.6, 6.9]}
  doors:
    - {at: [4.8, 2.4], width: 1}
  objects:
    - {class: desk, at: [6.18, 5.04], yaw: 90, size: [1.5, 0.7, 0.75]}
    - {class: chair, at: [5.53, 5.04], yaw: 270, size: [0.5, 0.5, 0.9]}
    - {class: cabinet, at: [2.96, 2.1], yaw: 180}
instruction: Make your way to the hall, stand in front of the cabinet.
goal: {at: [2.96, 1.27], radius: 1.0}
"""

BEHIND_WALL = """name: sitting_room_by_its_door
world:
  rooms:
    - {name: bedroom, min: [0, 0], max: [4.4, 3.0]}
    - {name: hallway, min: [4.4, 0], max: [5.8, 14]}
    - {name: living_room, min: [5.8, 2.6], max: [9.6, 8.4]}
  doors:
    - {at: [4.4, 1.7], width: 1.0}
    - {at: [5.8, 5.7], width: 1.0}
  objects:
    - {class: bed, at: [1.2, 2.0], yaw: 0}
    - {class: sofa, at: [7.7, 7.9], yaw: 180, size: [2.0, 0.9, 0.85]}
    - {class: tv, at: [7.7, 2.95]}
    - {class: table, at: [7.55, 5.55], size: [1.3, 0.8, 0.75]}
instruction: head to the sitting room and wait by the table.
goal: {at: [6.45, 5.55], radius: 1.0}
"""


DOWN_THE_HALL = """name: down_the_hall_then_the_door
world:
  rooms:
    - {name: living_room, min: [0, 0], max: [4.2, 6.0]}
    - {name: hallway, min: [4.2, 0], max: [5.4, 8.7]}
    - {name: bathroom, min: [1.5, 6.0], max: [4.2, 8.7]}
  doors:
    - {at: [4.2, 2.9], width: 0.9}
    - {at: [4.2, 7.5], width: 0.9}
  objects:
    - {class: sofa, at: [1.5, 5.5], yaw: 180, size: [1.8, 0.8, 0.85]}
    - {class: table, at: [1.5, 4.3], size: [1.0, 0.5, 0.45]}
    - {class: tv, at: [1.5, 0.3]}
    - {class: toilet, at: [2.0, 8.3], yaw: 180}
instruction: >-
  Go right down the hall and take the door on the right into the living room. Once in the
  living room, stop near the sofa.
goal: {at: [3.0, 5.2], radius: 1.5}
"""

ROOM_ENTERED = """name: the_tv_of_the_room_entered
world:
  rooms:
    - {name: living_room, min: [0, 0], max: [5.8, 7.2]}
    - {name: bedroom, min: [2.7, 7.2], max: [5.8, 11.4]}
  doors:
    - {at: [3.55, 7.2], width: 0.9}
  objects:
    - {class: sofa, at: [0.52, 5.35], yaw: 270, size: [1.8, 0.9, 0.85]}
    - {class: tv, at: [5.5, 5.35], yaw: 90, size: [1.4, 0.45, 1.2]}
    - {class: bed, at: [5.01, 8.27], yaw: 90, size: [2, 1.4, 0.55]}
    - {class: cabinet, at: [3.07, 9.71], yaw: 270, size: [1.4, 0.6, 2]}
    - {class: tv, at: [5.5, 10.5], yaw: 90}
instruction: Go into the bedroom, then stop right in front of the TV.
goal: {at: [4.68, 10.5], radius: 1.0}
"""

FOYER = """name: foyer_beside_the_hallway
world:
  rooms:
    - {name: living_room, min: [0, 0], max: [5, 5]}
    - {name: hallway, min: [5, 0], max: [6.4, 10]}
    - {name: foyer, min: [6.4, 5], max: [10, 9]}
  doors:
    - {at: [5, 2.5], width: 1.0}
    - {at: [6.4, 7.0], width: 1.0}
  objects:
    - {class: sofa, at: [2.5, 4.5], yaw: 180, size: [1.8, 0.9, 0.85]}
    - {class: tv, at: [2.5, 0.3]}
    - {class: plant, at: [5.7, 9.6]}
    - {class: chair, at: [8.0, 8.6], yaw: 180}
    - {class: cabinet, at: [9.7, 6.0], yaw: 90, size: [1.2, 0.45, 1.0]}
    - {class: plant, at: [9.6, 8.6]}
instruction: Walk to the foyer and stop next to the plant.
goal: {at: [9.0, 8.0], radius: 1.0}
"""


def _write(tmp_path: Path, body: str, at: str, yaw: int) -> Path:
    path = tmp_path / "scenario.yaml"
    path.write_text(HEADER + body + ROBOT.format(at=at, yaw=yaw) + TAIL)
    return path


def _plan(capsys: pytest.CaptureFixture[str], path: Path, *extra: str) -> dict:
    main(["plan", str(path), "--json", "--out", str(path.parent / "plan"), *extra])
    return json.loads(capsys.readouterr().out)


# (building, start, start yaw, the rule's switch, whether the rule is on by default)
CASES = [
    # The plant in the hall, not the one inside the bedroom the robot is told to leave.
    pytest.param(LEAVE, "[2.5, 2.5]", 0, "rooms.segments", True, id="room_left_through_its_door"),
    # A table and chairs say dining room, no desk says office: "exit the office" still leaves
    # the room the robot stands in (a building turned 25 degrees to the robot).
    pytest.param(LEAVE_OFFICE, "[3, 2.5]", 25, "rooms.trust_motion", True,
                 id="room_left_whatever_its_markers_say"),
    # The door is 13 m from the start, beyond r_max: the stage is stretched to reach it.
    pytest.param(CORRIDOR, "[1, 0.8]", 0, "solver.stretch_to_landmarks", True,
                 id="door_at_the_end_of_a_12_m_corridor"),
    # The cabinet's back is to the hall's wall; the robot comes from its east end, which is the
    # plain near's choice. The words name its front.
    pytest.param(FRONT, "[4.57, 5.07]", 270, "solver.object_side", True,
                 id="stop_before_an_objects_front"),
    # The sitting room lies behind the bedroom's wall; its door is 4 m up the hallway. The
    # shorter drive measured along the map enters by the door, and the table is then
    # approached from that side.
    pytest.param(BEHIND_WALL, "[3.2, 1.4]", 20, "solver.tie_break_along_map", True,
                 id="room_entered_on_its_door_side"),
    # "Go right down the hall" from inside it: without the bound, two of the stage's three
    # waypoints lie in the living room (through its side door), where "take the door on the
    # right" has no door left to take; with it, they stay in the hall. Off by default
    # (docs/method-notes.md).
    pytest.param(DOWN_THE_HALL, "[4.8, 4.5]", 0, "rooms.along_stays_out", False,
                 id="down_the_hall_one_stands_in"),
    # Two TVs 3 m from the bedroom's door, one on each side; the bed hides the bedroom's from
    # the door, so the line of sight alone ranks the living room's first.
    pytest.param(ROOM_ENTERED, "[3.34, 4.24]", 100, "solver.same_room_first", True,
                 id="the_instance_in_the_room_entered"),
    # The hallway is unmarked and narrow, the foyer beside it holds a chair and a cabinet: as
    # a corridor the foyer would be the hallway, with its own plant.
    pytest.param(FOYER, "[2, 2.5]", 0, "rooms.entry_rooms_by_shape", True,
                 id="a_foyer_is_a_room_not_a_corridor"),
]


@pytest.mark.parametrize(("body", "at", "yaw", "rule", "default_on"), CASES)
def test_the_rule_reaches_the_goal_and_its_switch_brings_the_miss_back(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    body: str,
    at: str,
    yaw: int,
    rule: str,
    default_on: bool,
) -> None:
    path = _write(tmp_path, body, at, yaw)
    on = () if default_on else ("--set", f"agent.params.{rule}=true")
    off = ("--set", f"agent.params.{rule}=false") if default_on else ()
    assert _plan(capsys, path, *on)["success"]
    assert not _plan(capsys, path, *off)["success"]
