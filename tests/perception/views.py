"""Views of library worlds for measuring the detector model: frames from many free poses."""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import numpy as np

from gcvln.perception import LexicalMatcher
from gcvln.types import Pose2D, RgbdFrame
from testbench.agents.sim_detector import build_model
from testbench.scenario import load_scenario
from testbench.scenario.models import CameraConfig, PoseConfig
from testbench.sim.detector_model import Capture, DetectorModel, DetectorModelConfig
from testbench.sim.simulation import SensorConfig, Simulation

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"


@dataclass(frozen=True)
class View:
    frame: RgbdFrame
    capture: Capture


@dataclass
class World:
    sim: Simulation
    model: DetectorModel
    labels: tuple[str, ...]  # the labels of the world's objects (prompts naming them)
    views: list[View] = field(default_factory=list)


def open_world(name: str, params: DetectorModelConfig, seed: int = 0) -> Simulation:
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    robot = scenario.robot_model()
    sensors = SensorConfig(CameraConfig(depth_noise=False), PoseConfig(drift_per_m=0.0), params)
    start = Pose2D(*scenario.robot.start.at, math.radians(scenario.robot.start.yaw))
    return Simulation(scenario.layout(), robot, start, sensors, [], seed=seed)


def sample_views(name: str, params: DetectorModelConfig, n_views: int, seed: int = 0) -> World:
    """n_views frames from random free poses, each facing an object of the world (+-25 deg)."""
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    sim = open_world(name, params, seed)
    truth = scenario.ground_truth()
    xs, ys = truth.frame.cell_centres()
    free = truth.free
    cells = np.argwhere(free)
    rng = np.random.default_rng(seed)
    objects = list(sim.layout.all_objects)
    model = build_model(sim, LexicalMatcher())
    world = World(sim, model, tuple(sorted({o.label for o in objects})))
    for i in range(n_views):
        r, c = cells[rng.integers(len(cells))]
        x, y = (
            float(xs[r, c]) if xs.ndim == 2 else float(xs[c]),
            (float(ys[r, c]) if ys.ndim == 2 else float(ys[r])),
        )
        target = objects[rng.integers(len(objects))]
        yaw = math.atan2(target.centre_xy[1] - y, target.centre_xy[0] - x)
        pose = Pose2D(x, y, yaw + math.radians(float(rng.uniform(-25, 25))))
        frame = sim.camera.render_from(pose, 0.2 * i)
        if frame is not None:
            world.views.append(View(frame, Capture(sim.camera.optical_pose_world(pose), 0.0)))
    return world


@dataclass
class Tally:
    hit: int = 0
    n: int = 0

    @property
    def rate(self) -> float:
        return self.hit / self.n if self.n else math.nan


def visible_instances(model: DetectorModel, view: View) -> Iterator[tuple[int, int, float]]:
    """(instance id, mask pixels, median depth m) of every instance the model considers."""
    seg = view.frame.segmentation
    assert seg is not None
    ids, counts = np.unique(seg[seg >= 0], return_counts=True)
    for iid, n in zip(ids.tolist(), counts.tolist(), strict=True):
        if iid not in model.objects or n < 30:
            continue
        depth = view.frame.depth_m[seg == iid]
        depth = depth[depth > 0]
        yield int(iid), int(n), float(np.median(depth)) if depth.size else math.inf


def reference_recall(
    worlds: Sequence[World], prompt_of: dict[str, str] | None = None
) -> dict[str, Tally]:
    """Recall per class over instance views in the reference conditions, each instance
    prompted with its own label (or prompt_of[class])."""
    out: dict[str, Tally] = defaultdict(Tally)
    for world in worlds:
        model = world.model
        for view in world.views:
            for iid, n, depth in visible_instances(model, view):
                geo = model.objects[iid]
                cond = model.view_conditions(iid, n, depth, view.frame, view.capture)
                if not model.is_reference(cond):
                    continue
                prompt = (prompt_of or {}).get(geo.class_name, geo.label)
                dets = model.detect(view.frame, [prompt], view.capture)
                tally = out[geo.class_name]
                tally.n += 1
                tally.hit += any(d.instance_id == iid for d in dets)
    return out


@cache
def library_worlds(preset: str, n_views: int = 150) -> tuple[World, ...]:
    from testbench.sim.detector_model import PRESETS

    names = ("living_room_weave", "kitchen", "office_weave_desk_cabinet", "lounge_couch_tv")
    return tuple(sample_views(n, PRESETS[preset], n_views, seed=i) for i, n in enumerate(names))


def seeded(model: DetectorModel, seed: int) -> DetectorModel:
    """The same model with another run seed (independent latent draws)."""
    model.seed = seed
    return model


def precision_recall(worlds: Sequence[World], seeds: int = 5) -> dict[str, tuple[Tally, Tally]]:
    """(recall, precision) tallies per class over every view, prompted with the world's labels,
    over `seeds` run seeds (counted as DetectorStats counts)."""
    from testbench.sim.detector_stats import DetectorStats
    from testbench.world.assets import default_catalogue

    matcher = LexicalMatcher()
    out: dict[str, tuple[Tally, Tally]] = {}
    for world in worlds:
        model = world.model
        stats = DetectorStats(
            {i: (g.class_name, g.label) for i, g in model.objects.items()},
            {c.name: c.label for c in default_catalogue().classes},
            matcher.matches,
        )
        for s in range(seeds):
            seeded(model, 1000 * s + 7)
            for view in world.views:
                dets = model.detect(view.frame, list(world.labels), view.capture)
                stats.record(view.frame, list(world.labels), dets)
        for name, c in stats.per_class.items():
            rec, prec = out.setdefault(name, (Tally(), Tally()))
            rec.hit += c.tp
            rec.n += c.tp + c.fn
            prec.hit += c.tp
            prec.n += c.tp + c.fp
    return out


def world_points(frame: RgbdFrame, capture: Capture) -> np.ndarray:
    """Every pixel's point in the world frame (HxWx3)."""
    from testbench.sim.detector_model import _world_points

    return _world_points(frame, capture.world_from_optical)
