"""A small set of the project's own example instructions (for benchmarks and demos)."""

from __future__ import annotations

SAMPLE_INSTRUCTIONS: tuple[str, ...] = (
    "Walk forward three meters, then turn slightly left and go through the double doors.",
    "Turn around and walk past the coffee table. Stop next to the second chair on your right.",
    "Go up the stairs and turn left at the top. Walk down the hall until you reach the bathroom.",
    "Walk between the two armchairs and wait in front of the fireplace.",
    "Exit the bedroom, cross the living room and stop by the window.",
    "Take a right and walk ten feet. Take five steps forward and stop.",
    "Head straight past the sofa, the lamp and the plant, then turn right into the kitchen.",
    "With the bookshelf on your left, walk forward to the desk.",
    "Leave the office through the glass door and go down the corridor to the third door.",
    "Go to the kitchen and wipe the counter next to the sink.",
    "Turn left, walk around the dining table and wait near the refrigerator.",
    "Move forward 2 meters, turn right, and go into the bathroom.",
    "Walk out of the garage, pass the bicycle and stop beside the washing machine.",
    "Make a sharp left, continue down the hallway and enter the last room on the right.",
    "Go through the archway, then veer right toward the piano. Stop once you reach the rug.",
    "Walk across the lobby between the pillar and the reception desk, then head up the ramp.",
    "Turn 90 degrees to the right and walk 4 metres. Wait there.",
    "Step out onto the balcony and stand next to the potted plant.",
    "Go back the way you came and stop at the foot of the stairs.",
    "Enter the study, walk past the printer and stop in front of the whiteboard.",
    "Follow the corridor until you see a red fire extinguisher, then turn left into the lab.",
    "Walk toward the tv and turn right after the couch. Go through the open door.",
    "Take the first door on your left and walk to the end of the hallway.",
    "Continue straight for about twenty steps, then stop near the water cooler.",
    "Turn around, go down the steps and walk into the laundry room. Stop by the dryer.",
)
