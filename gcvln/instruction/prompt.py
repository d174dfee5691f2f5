"""The LLM prompt: the paper's decomposition prompt (appendix) extended with method.md's keys."""

# ruff: noqa: E501  (the prompt is prose sent verbatim; its lines are sentences, not code)

from __future__ import annotations

# Bump when the prompt changes: it is part of the cache key, so old replies are not reused.
PROMPT_VERSION = "gcvln-decompose-v1"

_TEMPLATE = """Parse navigation instructions into movement stages in JSON format: {{
  "stage 1": {{
    "waypoint position": <position>,
    "distance": <metres, optional>,
    "turn": <degrees, optional>,
    "connected nodes": [
      {{"node": <object>, "object position": <position>, "ordinal": <n, optional>, "room": <true, optional>, "motion": <"enter" or "leave", optional>, "side": <"front" or "foot", optional>}},
      ...
    ]
  }},
  ...
}}
Input Instruction: {instruction}
Rules:
Each stage has one position change. Rotating alone without movement is not a stage; it changes the direction of the next stage.
The key "waypoint position" refers to the relative position of the next waypoint with respect to the current one, encompassing both the distance and the angle between them. It must be one of "front", "right", "left", "back", "unknown".
The direction of a stage is the direction of the line from the start to the end of the stage.
The key "connected nodes" means the objects involved in the current stage. Every object mentioned belongs to exactly one stage.
Each node includes two attributes: the "node" name and its "object position", which denotes the relative position with respect to the waypoint; it must be one of "right", "left", "through", "weave", "pass", "near", "back", "front".
"weave" means between two objects and always takes exactly two nodes ("between the two chairs" is two "chair" nodes).
Optional keys, only when the instruction says so: "distance" is the stated distance of the stage in metres (a number; feet and steps converted, one step = 0.75 m). "turn" is the stated rotation before the stage in degrees, left positive, relative to the previous heading ("turn slightly left" is 45); "turn around" is "waypoint position": "back" without "turn". "ordinal" is the object's position in a sequence ("the second door" is 2). "room" is true when the node is a room (bedroom, kitchen, hallway, ...). "motion" of a room is "enter" when the stage goes into it ("walk into the kitchen", "go to the bedroom") and "leave" when it goes out of it ("exit the study", "get out of the bathroom"). "side" of a "near" object is "front" when the stop is at the object's own front ("stop in front of the TV", "wait in front of the cabinet") and "foot" at a bed's foot ("stand at the foot of the bed"); not for "in front of you".
Reply with the JSON object only."""


def build_prompt(instruction: str) -> str:
    """The user message for one instruction."""
    return _TEMPLATE.format(instruction=instruction.strip())


def feedback_message(reason: str) -> str:
    """The follow-up message after an unusable reply, naming what was wrong."""
    return (
        f"Your reply could not be used: {reason}. "
        "Reply again with only the corrected JSON object, following the rules above."
    )
