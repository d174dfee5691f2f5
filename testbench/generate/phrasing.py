"""Instructions written from a route the way people write directions, with a claim for every
statement (testbench.generate.claims) so each can be checked against the world.

A stage is the part of the route in one room. Every doorway the route takes is identified by
something a careful reader can check on the spot: the only other door, its side when no other
door is on that side, its count along a hallway, the room it leads to when no other room of
that kind is there, an object beside it, or the end of the hallway. Styles weight the choices:
stepwise (turns and counted doors), landmark (objects passed, doors by what stands beside
them), metric (distances in metres), goal (the room and the object only, when the room is the
only one of its kind; else stepwise).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from testbench.generate import claims as c
from testbench.generate.draw import Draw
from testbench.generate.layout import Room
from testbench.generate.route import (
    Hallway,
    Leg,
    Passed,
    Route,
    World,
    at_far_end,
    bearing_classes,
    bearing_deg,
    bearing_word,
    counted_doors,
    entry_point,
    goal_between,
    hallway,
    heading_in,
    near_door_landmark,
    ordinal_of,
    passed_objects,
    turn_word,
)
from testbench.generate.vocabulary import (
    metres,
    object_words,
    ordinal,
    room_words,
    uses_named,
)

MAX_SENTENCE_CLAUSES = 4


@dataclass(frozen=True)
class Instruction:
    text: str
    claims: tuple[c.Claim, ...]
    stages: int
    style: str


@dataclass
class _Clause:
    text: str
    claims: list[c.Claim] = field(default_factory=list)


ClaimMaker = Callable[[str], list[c.Claim]]

# How much each style likes each way of saying things.
_STYLE = {
    "stepwise": {"turn": 0.9, "ordinal": 0.9, "pass": 0.35, "distance": 0.1, "near": 0.3},
    "landmark": {"turn": 0.5, "ordinal": 0.4, "pass": 0.85, "distance": 0.05, "near": 0.9},
    "metric": {"turn": 0.8, "ordinal": 0.5, "pass": 0.2, "distance": 0.9, "near": 0.3},
    "goal": {"turn": 0.6, "ordinal": 0.7, "pass": 0.3, "distance": 0.2, "near": 0.5},
}


class _Writer:
    def __init__(self, world: World, route: Route, style: str, draw: Draw) -> None:
        self.world = world
        self.route = route
        self.style = style
        self.likes = _STYLE[style]
        self.draw = draw
        self.uses = {r.use for r in world.building.rooms}
        self.named_room: str | None = None  # the room the last clause put the reader in
        self._room_words: dict[str, str] = {}
        self._object_words: dict[int, tuple[str, str]] = {}

    # -- words ---------------------------------------------------------------------------

    def like(self, what: str) -> bool:
        return self.draw.chance(self.likes[what])

    def room_word(self, room: Room) -> str:
        """A word for the room, the same each time the instruction names it."""
        if room.space not in self._room_words:
            self._room_words[room.space] = self.draw.choice(room_words(room.use, self.uses))
        return self._room_words[room.space]

    def obj(self, index: int) -> tuple[str, c.Names | None]:
        """A word for object `index` (the same each time) and the claim that it names it."""
        if index not in self._object_words:
            item = self.world.items[index]
            room_use = self.world.building.room(item.room).use
            word = self.draw.choice(object_words(item, room_use))
            shown = "TV" if word == "tv" and self.draw.chance(0.6) else word
            self._object_words[index] = (shown, word)
        shown, word = self._object_words[index]
        return shown, c.Names("", self.world.names[index], word)

    def ref(self, leg: Leg) -> str:
        """The name of where a leg begins: 'start' or the door it comes in by."""
        return "start" if leg.entry is None else self.world.door_name(leg.entry.door)

    def other_doors(self, leg: Leg) -> list[int]:
        doors = self.world.doors_of(leg.room)
        return [d for d in doors if leg.entry is None or d != leg.entry.door]

    # -- identifying the way out of a room -----------------------------------------------

    def side_of_door(self, leg: Leg, door: int) -> str | None:
        """The side word of a door seen from the leg's entry, if no other door shares it."""
        origin, heading = entry_point(self.route, leg), heading_in(self.route, leg)
        word = bearing_word(bearing_deg(heading, origin, self.world.building.doors[door].at))
        if word is None:
            return None
        for other in self.other_doors(leg):
            if other == door:
                continue
            b = bearing_deg(heading, origin, self.world.building.doors[other].at)
            if word in bearing_classes(b):
                return None
        return word

    def leads_word(self, leg: Leg, door: int) -> str | None:
        """A word for the room behind `door` that no other room one can enter from here has."""
        target = self.world.other_room(door, leg.room)
        if target.use == leg.room.use:
            return None  # "through the bedroom into the bedroom" helps nobody
        came_from = None if leg.entry is None else leg.entry.from_room
        reachable = [
            self.world.other_room(d, leg.room)
            for d in self.world.doors_of(leg.room)
        ]
        words = self.draw.shuffled(room_words(target.use, self.uses))
        said = self._room_words.get(target.space)
        if said is not None:
            words = [said]  # the word this instruction already uses for that room
        for word in words:
            named = uses_named(word)
            same = [r for r in reachable if r.use in named and r.name != came_from
                    and r.space != leg.room.space]
            if len(same) == 1 and same[0].name == target.name:
                self._room_words[target.space] = word
                return word
        return None

    # -- clauses -------------------------------------------------------------------------

    def passes(self, leg: Leg) -> list[_Clause]:
        found = passed_objects(self.world, self.route, leg)
        if not found or not self.like("pass"):
            return []
        pair = _between_pair(found)
        if pair is not None and self.draw.chance(0.6):
            (wa, na), (wb, nb) = self.obj(pair[0].item), self.obj(pair[1].item)
            verb = self.draw.choice(("walk between", "go between", "pass between"))
            text = f"{verb} the {wa} and the {wb}"
            claims: list[c.Claim] = [
                c.Between(text, self.world.names[pair[0].item], self.world.names[pair[1].item],
                          "path")
            ]
            return [_Clause(text, claims + _named(text, na, nb))]
        p = self.draw.choice(found)
        word, names = self.obj(p.item)
        name = self.world.names[p.item]
        if p.side is not None and self.draw.chance(0.6):
            text = self.draw.choice((
                f"pass the {word} on your {p.side}",
                f"walk past the {word} on your {p.side}",
                f"go past the {word}, keeping it on your {p.side}",
                f"with the {word} on your {p.side}, keep going",
            ))
            return [_Clause(text, [c.Passes(text, name, p.side), *_named(text, names)])]
        forms = [f"walk past the {word}", f"go past the {word}", f"pass the {word}"]
        if leg.entry is not None:
            forms.append(f"continue past the {word}")
        text = self.draw.choice(forms)
        return [_Clause(text, [c.Passes(text, name, None), *_named(text, names)])]

    def turn_clause(self, at: str, toward: str, angle: float) -> _Clause | None:
        word = turn_word(angle)
        if word is None:
            return None
        direction, slight = word
        if direction == "around":
            text = self.draw.choice(("turn around", "turn round", "turn back", "do a u-turn",
                                     "make a u-turn", "turn all the way around"))
        elif slight:
            text = self.draw.choice((f"turn slightly {direction}", f"bear {direction}",
                                     f"veer {direction}", f"turn a little to the {direction}"))
        else:
            text = self.draw.choice((f"turn {direction}", f"take a {direction}",
                                     f"make a {direction}", f"go {direction}",
                                     f"turn to your {direction}", f"hang a {direction}"))
        return _Clause(text, [c.Turn(text, at, toward, direction, slight)])

    def leave_room(self, leg: Leg) -> list[_Clause] | None:
        """Out of a room (the start room or one on the way) by its exit door."""
        assert leg.exit is not None
        door = leg.exit.door
        door_name = self.world.door_name(door)
        room = leg.room
        first = leg.entry is None
        ref = self.ref(leg)
        origin, heading = entry_point(self.route, leg), heading_in(self.route, leg)
        angle = bearing_deg(heading, origin, self.world.building.doors[door].at)
        side = self.side_of_door(leg, door)
        only = self.other_doors(leg) == [door]
        leads = self.leads_word(leg, door)
        landmark = near_door_landmark(self.world, leg, door)
        next_room = self.world.other_room(door, room)
        word = self.room_word(room)
        if first:
            verb = self.draw.choice(("leave", "exit", "walk out of", "go out of", "get out of"))
        else:
            verb = self.draw.choice(("walk through", "cross", "go through", "go across"))
        in_claim: c.Claim = c.InRoom("", room.name, word, "exit" if first else "walk")
        options: list[tuple[str, float]] = []
        if side is not None:
            options.append(("side", 1.0))
        turnable = side in ("left", "right", "behind") and turn_word(angle) is not None
        if turnable:
            options.append(("turn", 1.5 * self.likes["turn"]))
        if only:
            options.append(("only", 1.0))
        if leads is not None:
            options.append(("leads", 1.0))
        if landmark is not None:
            options.append(("near", 2.0 * self.likes["near"]))
        if not options:
            return None
        how = self.draw.weighted(options)
        clauses: list[_Clause] = []
        if how == "turn":
            turn = self.turn_clause(ref, door_name, angle)
            assert turn is not None
            clauses.append(turn)
        room_part = f"{verb} the {word}"
        if how == "side":
            assert side is not None
            where = _side_phrase(self.draw, side)
            if first:
                forms = [f"{room_part} through the door {where}",
                         f"{room_part} by the door {where}", f"go through the door {where}"]
            else:
                forms = [f"cross the {word} to the door {where}",
                         f"go across the {word} and through the door {where}",
                         f"take the door {where}", f"go through the door {where}"]
            text = self.draw.choice(forms)
            claims: list[c.Claim] = [c.Side(text, door_name, ref, side, True)]
            if word in text:
                claims.append(_with_text(in_claim, text))
            clauses.append(_Clause(text, claims))
        elif how == "near":
            assert landmark is not None
            lw, names = self.obj(landmark)
            if first:
                forms = [f"{room_part} through the door next to the {lw}",
                         f"{room_part} by the door beside the {lw}",
                         f"go through the door by the {lw}",
                         f"head for the door next to the {lw} and go through it"]
            else:
                forms = [f"cross the {word} to the door next to the {lw}",
                         f"go through the door by the {lw}",
                         f"head for the door beside the {lw} and go through it"]
            text = self.draw.choice(forms)
            claims = [c.NearDoor(text, door_name, self.world.names[landmark]),
                      *_named(text, names)]
            if word in text:
                claims.append(_with_text(in_claim, text))
            clauses.append(_Clause(text, claims))
        elif how == "leads":
            assert leads is not None
            into = "out into" if next_room.is_corridor else "into"
            goes = ["go", "head", "walk"] if first else ["go", "continue", "carry on", "go on"]
            if first:
                forms = [f"{room_part} {into} the {leads}"]
            else:
                forms = [f"go through the {word} {into} the {leads}",
                         f"cross the {word} {into} the {leads}"]
            forms.append(f"{self.draw.choice(goes)} {into} the {leads}")
            text = self.draw.choice(forms)
            claims = [c.LeadsTo(text, door_name, next_room.name, leads, room.name)]
            if f" {word} " in f" {text} ":
                claims.append(_with_text(in_claim, text))
            clauses.append(_Clause(text, claims))
            self.named_room = next_room.name
            return clauses
        else:  # only, or the turn already pointed at the door
            if first:
                text = room_part
            else:
                text = self.draw.choice((f"{room_part} to the other door",
                                         "go out through the other door",
                                         f"{room_part} and out the other side"))
            claims = [_with_text(in_claim, text)] if text.startswith(verb) else []
            if only:
                claims.append(c.OnlyDoor(text, door_name, room.name))
            elif how == "turn":
                assert side is not None
                claims.append(c.Side(text, door_name, ref, side, True))
            clauses.append(_Clause(text, claims))
        clauses += self.enter_next(leg, optional=True)
        return clauses

    def enter_next(self, leg: Leg, optional: bool) -> list[_Clause]:
        """'and go into the kitchen' for the room behind the leg's exit."""
        assert leg.exit is not None
        nxt = self.world.other_room(leg.exit.door, leg.room)
        if optional and not self.draw.chance(0.45):
            return []
        word = self.room_word(nxt)
        if nxt.is_corridor:
            text = self.draw.choice((f"out into the {word}", f"into the {word}"))
            text = "go " + text if self.draw.chance(0.5) else "step " + text
        else:
            text = self.draw.choice((f"go into the {word}", f"enter the {word}",
                                     f"walk into the {word}", f"step into the {word}"))
        self.named_room = nxt.name
        return [_Clause(text, [c.InRoom(text, nxt.name, word, "enter")])]

    def hallway_leg(self, leg: Leg, hall: Hallway, via: Leg | None = None
                    ) -> list[_Clause] | None:
        """Along a hallway leg; `via`: the corner of an L-hallway the route only cuts across
        before this leg (the turn is then from where the route came into the corner)."""
        room = leg.room
        room_name = room.name
        along = f"along:{room_name}"
        ref = self.ref(via or leg)
        clauses: list[_Clause] = []
        # Which way along the hallway (through an L-hallway's corner the last stage said).
        heading = heading_in(self.route, via or leg)
        if via is None and leg.entry is not None and self.world.is_junction(leg.entry.door):
            heading = hall.axis
        angle = math.degrees(math.atan2(heading[0] * hall.axis[1] - heading[1] * hall.axis[0],
                                        heading[0] * hall.axis[0] + heading[1] * hall.axis[1]))
        word = self.room_word(room)
        turn = None
        if abs(angle) > 22:
            turn = self.turn_clause(ref, along, angle)
            if turn is None:
                return None
        walks = [f"walk down the {word}", f"go down the {word}", f"head down the {word}",
                 f"go along the {word}", f"follow the {word}"]
        if (via or leg).entry is not None or turn is not None:
            walks.append(f"continue down the {word}")
        walk = self.draw.choice(walks)
        walk_claim = c.InRoom("", room_name, word, "walk")
        if turn is not None:
            plain = isinstance(turn.claims[0], c.Turn) and turn.claims[0].direction != "around"
            if plain and self.draw.chance(0.5):
                text = f"{turn.text} down the {word}"
                clauses.append(_Clause(text, [_with_text(turn.claims[0], text),
                                              _with_text(walk_claim, text)]))
            else:
                clauses.append(turn)
                clauses.append(_Clause(walk, [_with_text(walk_claim, walk)]))
        else:
            claims: list[c.Claim] = [_with_text(walk_claim, walk)]
            if via is not None or leg.entry is None or not self.world.is_junction(
                    leg.entry.door):
                claims.append(c.Turn(walk, ref, along, "straight"))
            clauses.append(_Clause(walk, claims))
        self.named_room = room_name
        clauses += self.passes(leg)
        assert leg.exit is not None
        door = leg.exit.door
        door_name = self.world.door_name(door)
        nxt = self.world.other_room(door, room)
        if self.world.is_junction(door):
            nxt_hall = hallway(self.world, self.route, _next_leg(self.route, leg))
            if nxt_hall is None:
                return None
            a = math.degrees(math.atan2(hall.axis[0] * nxt_hall.axis[1]
                                        - hall.axis[1] * nxt_hall.axis[0],
                                        hall.axis[0] * nxt_hall.axis[0]
                                        + hall.axis[1] * nxt_hall.axis[1]))
            t = turn_word(a)
            if t is None:
                return None
            direction = t[0]
            text = self.draw.choice((
                f"at the end of the {word}, turn {direction}",
                f"follow the {word} round to the {direction}",
                f"where the {word} turns, go {direction}",
                f"at the corner turn {direction}",
            ))
            clauses.append(_Clause(text, [
                c.Turn(text, along, f"along:{nxt.name}", direction, False),
                c.AtEnd(text, door_name, room_name),
            ]))
            return clauses
        ident = self.hallway_exit(leg, hall, door, nxt)
        if ident is None:
            return None
        n = round(leg.exit.s_m - (via or leg).s0_m)  # the walk, as the reader counts it
        if n >= 2 and self.like("distance"):
            spoken = metres(self.draw, n)
            if self.draw.chance(0.5):
                lead = self.draw.choice((f"after about {spoken}", f"after roughly {spoken}",
                                         f"about {spoken} along"))
                text = f"{lead}, {ident[0].text}"
                ident[0] = _Clause(text, [_with_text(cl, text) for cl in ident[0].claims]
                                   + [c.Distance(text, ref, door_name, float(n))])
            else:
                text = self.draw.choice((f"walk about {spoken}", f"go roughly {spoken}",
                                         f"continue for about {spoken}"))
                ident.insert(0, _Clause(text, [c.Distance(text, ref, door_name, float(n))]))
        clauses += ident
        return clauses

    def hallway_exit(self, leg: Leg, hall: Hallway, door: int, nxt: Room
                     ) -> list[_Clause] | None:
        w = self.world
        room = leg.room
        door_name = w.door_name(door)
        along = f"along:{room.name}"
        d = w.building.doors[door]
        ordinal_side = ordinal_of(w, hall, door)
        end_wall = ordinal_side is None and not _on_long_side(room, d.at) and at_far_end(
            w, hall, door)
        options: list[tuple[str, float]] = []
        if ordinal_side is not None:
            side, n = ordinal_side
            options.append(("ordinal", 2.0 * self.likes["ordinal"]))
            if len(counted_doors(w, hall, side)) == 1:
                options.append(("side", 1.0))
        if end_wall:
            options.append(("end", 2.0))
        leads = self.leads_word(leg, door)
        if leads is not None and ordinal_side is not None:
            options.append(("leads", 1.0))
        landmark = near_door_landmark(w, leg, door)
        if landmark is not None:
            options.append(("near", 2.0 * self.likes["near"]))
        if not options:
            return None
        how = self.draw.weighted(options)
        nxt_word = self.room_word(nxt)
        into = f" into the {nxt_word}" if self.draw.chance(0.4) and how != "leads" else ""
        enter_claim = [c.InRoom("", nxt.name, nxt_word, "enter")] if into else []
        if how == "ordinal":
            assert ordinal_side is not None
            side, n = ordinal_side
            nth = ordinal(self.draw, n)
            door_word = self.draw.choice(("door", "door", "doorway"))
            forms = [
                f"take the {nth} {door_word} on your {side}{into}",
                f"go through the {nth} {door_word} on the {side}-hand side{into}",
            ]
            if not into:
                forms += [
                    f"go into the {nth} {door_word} on the {side}",
                    f"turn {side} into the {nth} {door_word}",
                    f"enter the {nth} {door_word} to your {side}",
                ]
            text = self.draw.choice(forms)
            claims: list[c.Claim] = [c.Ordinal(text, door_name, room.name, self.ref(leg), side, n)]
            if text.startswith("turn"):
                claims.append(c.Turn(text, along, door_name, side, False))
        elif how == "side":
            assert ordinal_side is not None
            side = ordinal_side[0]
            text = self.draw.choice((
                f"go through the door on your {side}{into}",
                f"take the door on the {side}{into}",
                f"turn {side} through the doorway{into}",
            ))
            claims = [c.Side(text, door_name, along, side, True)]
            if text.startswith("turn"):
                claims.append(c.Turn(text, along, door_name, side, False))
        elif how == "end":
            text = self.draw.choice((
                f"go through the door at the end of the {self.room_word(room)}{into}",
                f"walk to the end and go through the door there{into}",
                f"take the door at the far end{into}",
                f"continue until the end of the {self.room_word(room)} and go through the "
                f"door{into}",
            ))
            claims = [c.AtEnd(text, door_name, room.name)]
        elif how == "leads":
            assert leads is not None and ordinal_side is not None
            side = ordinal_side[0]
            text = self.draw.choice((
                f"go into the {leads} on your {side}",
                f"enter the {leads} on the {side}",
                f"turn {side} into the {leads}",
            ))
            claims = [c.LeadsTo(text, door_name, nxt.name, leads, room.name),
                      c.Side(text, door_name, along, side, False)]
            if text.startswith("turn"):
                claims.append(c.Turn(text, along, door_name, side, False))
            self.named_room = nxt.name
            return [_Clause(text, claims)]
        else:
            assert landmark is not None
            lw, names = self.obj(landmark)
            text = self.draw.choice((
                f"go through the door next to the {lw}{into}",
                f"walk until you reach the {lw} and go through the door beside it{into}",
                f"take the door by the {lw}{into}",
            ))
            claims = [c.NearDoor(text, door_name, w.names[landmark]), *_named(text, names)]
        if into:
            self.named_room = nxt.name
            claims += [_with_text(cl, text) for cl in enter_claim]
        return [_Clause(text, claims)]

    def final_leg(self, leg: Leg, via: Leg | None = None) -> list[_Clause]:
        """To the goal in the last room; `via` as for hallway_leg."""
        route = self.route
        goal = route.goal
        start_leg = via or leg
        origin, heading = entry_point(route, start_leg), heading_in(route, start_leg)
        ref = self.ref(start_leg)
        clauses: list[_Clause] = []
        through_corner = leg.entry is not None and self.world.is_junction(leg.entry.door)
        if (leg.entry is not None and not through_corner and self.named_room != leg.room.name
                and self.draw.chance(0.6)):
            word = self.room_word(leg.room)
            text = self.draw.choice((f"go into the {word}", f"enter the {word}",
                                     f"walk into the {word}"))
            clauses.append(_Clause(text, [c.InRoom(text, leg.room.name, word, "enter")]))
        angle = bearing_deg(heading, origin, goal.point)
        if self.like("turn"):
            turn = self.turn_clause(ref, "goal", angle)
            if turn is not None:
                clauses.append(turn)
        clauses += self.passes(leg)
        if self.like("distance"):
            n = round(leg.s1_m - start_leg.s0_m)
            if n >= 2:
                spoken = metres(self.draw, n)
                text = self.draw.choice((f"walk about {spoken}", f"go forward about {spoken}",
                                         f"walk roughly {spoken}", f"move ahead {spoken}"))
                clauses.append(_Clause(text, [c.Distance(text, ref, "goal", float(n))]))
        clauses.append(self.stop_clause())
        if (leg.entry is not None and not through_corner and self.named_room == leg.room.name
                and self.draw.chance(0.3)):
            # "Once inside, turn left ..." after the clause that took the reader in.
            word = self.room_word(leg.room)
            lead = self.draw.choice(("once inside, ", f"in the {word}, ", f"once in the {word}, "))
            first = clauses[0]
            text = lead + first.text
            claims = [_with_text(cl, text) for cl in first.claims]
            if word in lead:
                claims.append(c.InRoom(text, leg.room.name, word, "walk"))
            clauses[0] = _Clause(text, claims)
        return clauses

    def stop_clause(self, prefix: str = "") -> _Clause:
        goal = self.route.goal
        name = self.world.names[goal.item]
        word, names = self.obj(goal.item)
        relation = goal.relation
        if relation == "front":
            forms = [f"stop in front of the {word}", f"wait in front of the {word}",
                     f"stop right in front of the {word}", f"stand in front of the {word}"]
        elif relation == "foot":
            forms = [f"stop at the foot of the {word}", f"wait at the foot of the {word}",
                     f"stand at the foot of the {word}"]
        elif relation == "on":
            forms = [f"stop on the {word}", f"wait on the {word}", f"stand on the {word}"]
        else:
            other = goal_between(self.world, self.route)
            if other is not None and self.draw.chance(0.5):
                ow, onames = self.obj(other)
                verb = self.draw.choice(("stop", "wait", "stand"))
                text = prefix + self.draw.choice((f"{verb} between the {word} and the {ow}",
                                                  f"{verb} between the {ow} and the {word}"))
                return _Clause(text, [
                    c.Between(text, name, self.world.names[other], "goal"),
                    c.Stop(text, name, relation), *_named(text, onames, names),
                ])
            forms = [f"stop next to the {word}", f"wait by the {word}",
                     f"stop beside the {word}", f"stand next to the {word}",
                     f"stop near the {word}", f"stop when you reach the {word}",
                     f"wait next to the {word}", f"stop at the {word}"]
        text = prefix + self.draw.choice(forms)
        return _Clause(text, [c.Stop(text, name, relation), *_named(text, names)])

    # -- whole instructions --------------------------------------------------------------

    def stepwise(self) -> list[list[_Clause]] | None:
        stages: list[list[_Clause]] = []
        legs = self.route.legs
        via: Leg | None = None
        for k, leg in enumerate(legs):
            if leg.exit is None:
                stages.append(self.final_leg(leg, via))
                break
            hall = hallway(self.world, self.route, leg)
            if hall is None and self.world.is_junction(leg.exit.door):
                nxt = legs[k + 1]
                if nxt.exit is None or hallway(self.world, self.route, nxt) is not None:
                    via = leg  # only the corner of an L-hallway: one hallway to the reader
                    continue
            clauses = (
                self.hallway_leg(leg, hall, via) if hall is not None else self.leave_room(leg)
            )
            via = None
            if not clauses:
                return None
            stages.append(clauses)
        return stages

    def goal_only(self) -> list[list[_Clause]] | None:
        """REVERIE-like: the goal room, when no other room is called so, and the object."""
        legs = self.route.legs
        goal_room = legs[-1].room
        if len(legs) == 1:
            stop = self.stop_clause()
            return [[stop]]
        rooms = self.world.building.rooms
        for word in self.draw.shuffled(room_words(goal_room.use, self.uses)):
            named = uses_named(word)
            if len({r.space for r in rooms if r.use in named}) != 1:
                continue
            go = self.draw.choice(("go to", "head to", "go into", "walk to", "make your way to"))
            text = f"{go} the {word}"
            stages: list[list[_Clause]] = []
            first = legs[0].room
            if self.draw.chance(0.4) and not first.is_corridor:
                fw = self.room_word(first)
                leave = self.draw.choice(("leave", "exit", "walk out of"))
                lt = f"{leave} the {fw}"
                stages.append([_Clause(lt, [c.InRoom(lt, first.name, fw, "exit")])])
            stages.append([_Clause(text, [c.OnlyRoom(text, goal_room.name, word),
                                          c.InRoom(text, goal_room.name, word, "enter")])])
            stages[-1].append(self.stop_clause())
            return stages
        return None


def _with_text(claim: c.Claim, text: str) -> c.Claim:
    from dataclasses import replace

    return replace(claim, text=text)


def _named(text: str, *names: c.Names | None) -> list[c.Claim]:
    return [_with_text(n, text) for n in names if n is not None]


def _side_phrase(draw: Draw, side: str) -> str:
    if side == "ahead":
        return draw.choice(("in front of you", "ahead of you", "straight ahead"))
    if side == "behind":
        return draw.choice(("behind you", "at your back"))
    return draw.choice((f"on your {side}", f"to your {side}", f"on the {side}"))


def _on_long_side(room: Room, p: Sequence[float]) -> bool:
    r = room.rect
    if r.width_m >= r.depth_m:
        return abs(p[1] - r.y0) < 1e-6 or abs(p[1] - r.y1) < 1e-6
    return abs(p[0] - r.x0) < 1e-6 or abs(p[0] - r.x1) < 1e-6


def _next_leg(route: Route, leg: Leg) -> Leg:
    k = route.legs.index(leg)
    return route.legs[k + 1]


def _between_pair(found: Sequence[Passed]) -> tuple[Passed, Passed] | None:
    for a in found:
        for b in found:
            if a.item >= b.item or a.side is None or b.side is None or a.side == b.side:
                continue
            if abs(a.s_m - b.s_m) <= 1.5 and a.distance_m <= 1.5 and b.distance_m <= 1.5:
                return (a, b) if a.s_m <= b.s_m else (b, a)
    return None


# ---------------------------------------------------------------------------------------------
# sentences


_JOIN_IN_STAGE = ((", ", 3.0), (" and ", 3.0), (", then ", 1.5), (" then ", 0.5))
_JOIN_STAGES = ((". ", 5.0), (", then ", 2.0), (" and then ", 1.0), (". Then ", 1.0),
                ("; ", 0.5), (", and ", 1.0))


def _render(stages: list[list[_Clause]], draw: Draw) -> str:
    parts: list[str] = []
    in_sentence = 0
    for k, stage in enumerate(stages):
        if k > 0:
            joiner = draw.weighted(list(_JOIN_STAGES))
            if in_sentence + len(stage) > MAX_SENTENCE_CLAUSES:
                joiner = ". "
            parts.append(joiner)
            in_sentence = 0 if joiner.startswith(".") else in_sentence
        for j, clause in enumerate(stage):
            if j > 0:
                joiner = draw.weighted(list(_JOIN_IN_STAGE))
                if j == len(stage) - 1 and len(stage) > 2 and joiner == ", ":
                    joiner = " and "
                parts.append(joiner)
            parts.append(clause.text)
            in_sentence += 1
    text = "".join(parts)
    text = re.sub(r"\s+", " ", text).strip()
    text = _sentence_case(text)
    ending = draw.weighted([(".", 8.0), ("", 1.0), ("!", 0.2)])
    text = text.rstrip(".") + ending
    if draw.chance(0.07):
        text = text.lower()
    return text


def _sentence_case(text: str) -> str:
    out = []
    capital = True
    for i, ch in enumerate(text):
        if capital and ch.isalpha():
            out.append(ch.upper())
            capital = False
        else:
            out.append(ch)
        if ch in ".!?;" and (i + 1 == len(text) or text[i + 1] == " "):
            capital = ch != ";"
    return "".join(out)


def describe(world: World, route: Route, style: str, draw: Draw) -> Instruction | None:
    """The instruction for a route in a style (see the module's doc), or None when some door
    on the route cannot be told from the others in words (the caller plans another route)."""
    writer = _Writer(world, route, style, draw)
    stages = writer.goal_only() if style == "goal" else None
    used_style = style
    if stages is None:
        used_style = style if style != "goal" else "stepwise"
        if style == "goal":
            writer = _Writer(world, route, "goal", draw)
        stages = writer.stepwise()
    if stages is None:
        return None
    text = _render(stages, draw)
    claims = tuple(cl for stage in stages for clause in stage for cl in clause.claims)
    return Instruction(text, claims, len(stages), used_style)
