"""The world builder: a Layout (testbench.world.layout) turned into static PyBullet bodies.

World frame: x east, y north, z up, metres. Walls are static boxes (the layout has already cut
the door openings and added headers); every doorway gets its door frame (class door) and, where
the scenario says leaf: true, an open leaf panel that belongs to the same door instance. Each
object is one static multibody of a few primitives (table top and legs, sofa seat, back and
arms, ...). Instance ids are 1, 2, ... in Layout.all_objects order (door frames first, then
the scenario's objects); -1 is the background: floor, walls, headers and the robot.
The builder draws no random numbers: the same layout always gives the same world.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pybullet as p

from testbench.sim.parts import Part, parts_for
from testbench.sim.robot import yaw_quaternion
from testbench.world.assets import Shape
from testbench.world.layout import Layout, PlacedObject

log = logging.getLogger(__name__)

BACKGROUND_ID = -1
WALL_RGB = (0.86, 0.84, 0.80)
FLOOR_MARGIN_M = 3.0
FLOOR_THICKNESS_M = 0.02


@dataclass(frozen=True)
class InstanceInfo:
    """One labelled instance: its integer id, asset class, detector label and instance name."""

    instance_id: int
    class_name: str
    label: str
    name: str


@dataclass(frozen=True)
class BuiltWorld:
    """The bodies of one built world in one physics client.

    body_instance maps a PyBullet body id (every link of it) to its instance id; bodies not in
    it (floor, walls, robot) are background. `instances` maps instance id -> InstanceInfo.
    """

    client_id: int
    floor_body: int
    wall_bodies: tuple[int, ...]
    body_instance: dict[int, int]
    instances: dict[int, InstanceInfo]

    @property
    def obstacle_bodies(self) -> frozenset[int]:
        """Bodies the robot collides with: walls, door frames and leaves, objects."""
        return frozenset(self.wall_bodies) | frozenset(self.body_instance)

    def label_of(self, instance_id: int) -> tuple[str, str] | None:
        """(class label, instance name) of an instance id, None for background or unknown."""
        info = self.instances.get(instance_id)
        return None if info is None else (info.label, info.name)

    def describe_bodies(self, bodies: frozenset[int]) -> str:
        """What a set of bodies is, for a person: instance names, "wall" for any wall."""
        names = set()
        for body in bodies:
            info = self.instances.get(self.body_instance.get(body, BACKGROUND_ID))
            if info is not None:
                names.add(info.name)
            elif body in self.wall_bodies:
                names.add("wall")
            else:
                names.add(f"body {body}")
        return ", ".join(sorted(names))

    def instance_lut(self) -> npt.NDArray[np.int32]:
        """Array indexed by body id + 1 giving the instance id (index 0 is 'no body', -1)."""
        size = max([self.floor_body, *self.wall_bodies, *self.body_instance, 0]) + 2
        lut = np.full(size + 64, BACKGROUND_ID, dtype=np.int32)  # room for the robot's id
        for body, instance in self.body_instance.items():
            lut[body + 1] = instance
        return lut

    def segmentation_to_instances(self, seg: npt.NDArray[np.int32]) -> npt.NDArray[np.int32]:
        """PyBullet's segmentation (body ids, -1 none) to instance ids (-1 background)."""
        lut = self._lut
        index = np.clip(seg.astype(np.int64) + 1, 0, len(lut) - 1)
        out = lut[index]
        out[seg >= len(lut) - 1] = BACKGROUND_ID
        return out

    @property
    def _lut(self) -> npt.NDArray[np.int32]:
        cached = self.__dict__.get("_lut_cache")
        if cached is None:
            cached = self.instance_lut()
            object.__setattr__(self, "_lut_cache", cached)
        return cached


def _rgba(rgb: tuple[float, float, float], shade: float = 1.0) -> list[float]:
    return [min(1.0, max(0.0, c * shade)) for c in rgb] + [1.0]


def _shape_ids(cid: int, part: Part, rgb: tuple[float, float, float]) -> tuple[int, int]:
    colour = _rgba(part.color if part.color is not None else rgb, part.shade)
    size: dict[str, object]
    if part.kind == "box":
        geom, size = p.GEOM_BOX, {"halfExtents": part.half_extents}
        collision_size = size
    elif part.kind == "cylinder":
        geom, size = p.GEOM_CYLINDER, {"radius": part.radius, "length": part.length}
        # createCollisionShape calls a cylinder's length its height
        collision_size = {"radius": part.radius, "height": part.length}
    elif part.kind == "sphere":
        geom, size = p.GEOM_SPHERE, {"radius": part.radius}
        collision_size = size
    else:
        raise ValueError(f"unknown part kind {part.kind!r}")
    vis = p.createVisualShape(
        geom, rgbaColor=colour, visualFramePosition=part.centre, physicsClientId=cid, **size
    )
    col = (
        p.createCollisionShape(
            geom, collisionFramePosition=part.centre, physicsClientId=cid, **collision_size
        )
        if part.collides
        else -1
    )
    return col, vis


def _static_body(
    cid: int,
    parts: list[Part],
    rgb: tuple[float, float, float],
    xy: tuple[float, float],
    z: float,
    yaw_rad: float,
    collide: bool,
) -> int:
    """One static multibody at (xy, z, yaw): the first part is the base, the others fixed links
    at the same origin; each shape carries its part's offset (so no inertial-frame games)."""
    shapes = []
    for part in parts:
        if not collide and part.collides:
            part = Part(
                part.kind,
                part.centre,
                part.half_extents,
                part.radius,
                part.length,
                part.shade,
                False,
                part.color,
            )
        shapes.append(_shape_ids(cid, part, rgb))
    base_col, base_vis = shapes[0]
    rest = parts[1:]
    n = len(rest)
    body: int = p.createMultiBody(
        baseMass=0.0,
        baseCollisionShapeIndex=base_col,
        baseVisualShapeIndex=base_vis,
        basePosition=(xy[0], xy[1], z),
        baseOrientation=yaw_quaternion(yaw_rad),
        linkMasses=[0.0] * n,
        linkCollisionShapeIndices=[s[0] for s in shapes[1:]],
        linkVisualShapeIndices=[s[1] for s in shapes[1:]],
        linkPositions=[(0.0, 0.0, 0.0)] * n,
        linkOrientations=[(0.0, 0.0, 0.0, 1.0)] * n,
        linkInertialFramePositions=[(0.0, 0.0, 0.0)] * n,
        linkInertialFrameOrientations=[(0.0, 0.0, 0.0, 1.0)] * n,
        linkParentIndices=[0] * n,
        linkJointTypes=[p.JOINT_FIXED] * n,
        linkJointAxis=[(0.0, 0.0, 1.0)] * n,
        physicsClientId=cid,
    )
    return body


def _object_body(cid: int, obj: PlacedObject) -> int:
    parts = parts_for(obj.class_name, obj.shape, obj.size_m)
    # Non-blocking classes (rug, picture) are visual only; door frames stay solid (posts stick
    # out of the wall a little and can be hit).
    collide = obj.blocks_motion or obj.shape is Shape.DOOR_FRAME
    return _static_body(
        cid, parts, obj.color_rgb, obj.centre_xy, obj.base_z_m, obj.yaw_rad, collide
    )


def build_world(client_id: int, layout: Layout) -> BuiltWorld:
    """Create the floor, walls, door frames and leaves, and objects of `layout` in a client."""
    cid = client_id
    (x0, y0), (x1, y1) = layout.bounds_min_xy, layout.bounds_max_xy
    half = (
        (x1 - x0) / 2.0 + FLOOR_MARGIN_M,
        (y1 - y0) / 2.0 + FLOOR_MARGIN_M,
        FLOOR_THICKNESS_M / 2.0,
    )
    floor_part = Part("box", (0.0, 0.0, 0.0), half)
    floor = _static_body(
        cid,
        [floor_part],
        layout.floor_color_rgb,
        ((x0 + x1) / 2.0, (y0 + y1) / 2.0),
        -FLOOR_THICKNESS_M / 2.0,
        0.0,
        True,
    )
    walls = []
    for wall in layout.walls:
        length = wall.length_m + 0.0
        part = Part(
            "box",
            (0.0, 0.0, wall.height_m / 2.0),
            (length / 2.0, wall.thickness_m / 2.0, wall.height_m / 2.0),
        )
        walls.append(
            _static_body(cid, [part], WALL_RGB, wall.centre_xy, wall.base_z_m, wall.yaw_rad, True)
        )
    body_instance: dict[int, int] = {}
    instances: dict[int, InstanceInfo] = {}
    leaves_by_name = {d.frame.name: d.leaf for d in layout.doorways if d.leaf is not None}
    for instance_id, obj in enumerate(layout.all_objects, start=1):
        instances[instance_id] = InstanceInfo(instance_id, obj.class_name, obj.label, obj.name)
        body_instance[_object_body(cid, obj)] = instance_id
        leaf = leaves_by_name.get(obj.name)
        if leaf is not None:
            w, t, h = leaf.size_m
            panel = Part("box", (0.0, 0.0, h / 2.0), (w / 2.0, t / 2.0, h / 2.0), shade=1.15)
            knob = Part(
                "sphere",
                (w / 2.0 - 0.08, t / 2.0 + 0.02, 1.0),
                radius=0.025,
                color=(0.8, 0.75, 0.4),
                collides=False,
            )
            body = _static_body(
                cid, [panel, knob], leaf.color_rgb, leaf.centre_xy, 0.0, leaf.yaw_rad, True
            )
            body_instance[body] = instance_id
    log.debug(
        "built world: %d walls, %d instances, %d bodies",
        len(walls),
        len(instances),
        len(body_instance),
    )
    return BuiltWorld(cid, floor, tuple(walls), body_instance, instances)


def draw_floor_last(world: BuiltWorld) -> int:
    """Move the floor's picture behind every other body in drawing order; call it once, after
    the last body (the robot) is created. Returns the body that now carries the picture.

    TinyRenderer draws bodies in creation order and tests depth before shading a pixel, so the
    floor, the largest surface and mostly hidden behind walls and objects, drawn first shades
    pixels that are painted over later; drawn last it shades only those where it is seen
    (about 15 % of a frame's rendering). The floor body keeps its collision shape and its
    visual shape, made fully transparent (TinyRenderer then skips it), and an identical box
    without collision, created now, is drawn in its place: the pictures (colour, depth,
    segmentation) are the same pixel for pixel."""
    cid = world.client_id
    shape = p.getVisualShapeData(world.floor_body, physicsClientId=cid)[0]
    dimensions, rgba = shape[3], shape[7]
    position, orientation = p.getBasePositionAndOrientation(world.floor_body, physicsClientId=cid)
    visual = p.createVisualShape(
        p.GEOM_BOX,
        halfExtents=[d / 2.0 for d in dimensions],
        rgbaColor=rgba,
        visualFramePosition=shape[5],
        visualFrameOrientation=shape[6],
        physicsClientId=cid,
    )
    picture: int = p.createMultiBody(
        baseMass=0.0,
        baseCollisionShapeIndex=-1,
        baseVisualShapeIndex=visual,
        basePosition=position,
        baseOrientation=orientation,
        physicsClientId=cid,
    )
    p.changeVisualShape(world.floor_body, -1, rgbaColor=[*rgba[:3], 0.0], physicsClientId=cid)
    return picture
