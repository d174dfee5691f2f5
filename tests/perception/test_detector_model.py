"""The detector model: stated recall, persistent errors, world-anchored phantoms, prompts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gcvln.types import Pose2D
from testbench.errors import BadInputError
from testbench.scenario.models import SimDetectorConfig
from testbench.sim.detector_model import (
    IDEAL,
    STATED_PRECISION,
    TYPICAL,
    Capture,
    detector_model_config,
    normal_hash,
)
from tests.perception.views import (
    library_worlds,
    open_world,
    precision_recall,
    reference_recall,
    seeded,
)

# Latent draws persist per instance, prompt and side, so views of one instance from one side in
# one seed are one draw, not many: recall is measured over many seeds of few views each.
SEEDS = 40
VIEWS_PER_WORLD = 40
# Each test renders views of four library worlds once (cached): seconds.
pytestmark = pytest.mark.slow


def _recall_over_seeds(
    preset: str, prompt_of: dict[str, str] | None = None, seeds: int = SEEDS
) -> dict:
    worlds = library_worlds(preset, VIEWS_PER_WORLD)
    total: dict = {}
    for s in range(seeds):
        for w in worlds:
            seeded(w.model, 31 * s + 1)
        for name, tally in reference_recall(worlds, prompt_of).items():
            hit, n = total.get(name, (0, 0))
            total[name] = (hit + tally.hit, n + tally.n)
    return total


def test_presets_and_overrides() -> None:
    assert detector_model_config(None) is IDEAL and IDEAL.is_ideal
    assert detector_model_config(SimDetectorConfig.model_validate({})).is_ideal
    typical = detector_model_config(SimDetectorConfig.model_validate({"preset": "typical"}))
    assert typical == TYPICAL and not typical.is_ideal
    tuned = detector_model_config({"preset": "typical", "recall": 0.5, "latency_s": 0.0})
    assert tuned.recall == 0.5 and tuned.latency_s == 0.0 and tuned.related_gain == 0.5
    assert not detector_model_config({"preset": "ideal", "recall": 0.8}).is_ideal
    with pytest.raises(BadInputError, match="preset"):
        detector_model_config({"preset": "perfect"})


def test_typical_reference_recall_per_class_is_the_stated_figure() -> None:
    measured = _recall_over_seeds("typical")
    checked = 0
    for name, (hit, n) in measured.items():
        if n < 200:
            continue
        checked += 1
        assert abs(hit / n - TYPICAL.stated_recall(name)) <= 0.05, (name, hit / n, n)
    assert checked >= 4


def test_typical_precision_on_library_views_is_the_stated_figure() -> None:
    stats = precision_recall(library_worlds("typical", VIEWS_PER_WORLD), seeds=5)
    tp = sum(p.hit for _, p in stats.values())
    n = sum(p.n for _, p in stats.values())
    assert abs(tp / n - STATED_PRECISION["typical"]) <= 0.05, tp / n
    recall = sum(r.hit for r, _ in stats.values()) / sum(r.n for r, _ in stats.values())
    assert 0.2 < recall < 0.9  # every view, not just the reference ones: below the stated


def test_couch_finds_a_sofa_often_and_an_armchair_sometimes() -> None:
    measured = _recall_over_seeds("typical", {"sofa": "couch", "armchair": "couch"}, seeds=20)
    sofa_hit, sofa_n = measured["sofa"]
    chair_hit, chair_n = measured["armchair"]
    assert sofa_n > 100 and chair_n > 100
    assert sofa_hit / sofa_n > 0.8
    assert 0.05 <= chair_hit / chair_n <= 0.5


def test_a_prompt_naming_nothing_in_view_finds_nothing_in_most_frames() -> None:
    frames = hits = 0
    for world in library_worlds("typical", VIEWS_PER_WORLD):
        model = world.model
        for view in world.views:
            seg = view.frame.segmentation
            assert seg is not None
            present = {model.objects[i].class_name for i in np.unique(seg[seg >= 0]) if i > 0}
            for prompt in ("toilet", "bathtub", "bed", "piano"):
                if prompt in present:
                    continue
                frames += 1
                hits += bool(model.detect(view.frame, [prompt], view.capture))
    assert frames > 400
    assert hits / frames <= 0.05, hits / frames


def _sofa_views(n: int) -> tuple[object, list]:
    """n frames of the lounge's sofa from nearly the same place (one side)."""
    sim = open_world("lounge_couch_tv", TYPICAL)
    sofa = next(o for o in sim.layout.all_objects if o.class_name == "sofa")
    views = []
    for k in range(n):
        # A small arc 3 m from the sofa, in the middle of one viewing sector throughout.
        middle = sofa.yaw_rad + math.radians(90 + TYPICAL.sector_deg / 2)
        bearing = middle + math.radians(-6 + 12 * k / max(n - 1, 1))
        x = sofa.centre_xy[0] + 3.0 * math.cos(bearing)
        y = sofa.centre_xy[1] + 3.0 * math.sin(bearing)
        pose = Pose2D(x, y, math.atan2(sofa.centre_xy[1] - y, sofa.centre_xy[0] - x))
        frame = sim.camera.render_from(pose, 0.2 * k)
        assert frame is not None
        views.append((frame, Capture(sim.camera.optical_pose_world(pose), 0.0)))
    return sim, views


def test_a_miss_persists_over_ten_frames_from_the_same_side() -> None:
    from scipy import special

    from gcvln.perception import LexicalMatcher
    from testbench.agents.sim_detector import build_model

    sim, views = _sofa_views(10)
    model = build_model(sim, LexicalMatcher())
    sofa_id = next(i for i, g in model.objects.items() if g.class_name == "sofa")
    conditions = []
    for frame, cap in views:
        seg = frame.segmentation
        assert seg is not None
        depth = frame.depth_m[seg == sofa_id]
        conditions.append(
            model.view_conditions(
                sofa_id, int((seg == sofa_id).sum()), float(np.median(depth[depth > 0])), frame, cap
            )
        )
    assert len({cond.sector for cond in conditions}) == 1  # one side throughout
    c = model.params.correlation
    decisive_missed = decisive_seen = 0
    for seed in range(3000):
        seeded(model, seed)
        z_latent = math.sqrt(c) * normal_hash(seed, "obj", sofa_id, "sofa", conditions[0].sector)
        margins = [
            (z_latent - float(special.ndtri(model.detect_probability("sofa", cond))))
            / math.sqrt(1 - c)
            for cond in conditions
        ]
        if min(abs(m) for m in margins) < 4.0 or len({m > 0 for m in margins}) > 1:
            continue  # the per-frame draw may still flip it: not decided by the latent
        # a positive margin puts the latent above the report threshold: missed in every frame
        if (decisive_missed if margins[0] > 0 else decisive_seen) >= 5:
            continue  # enough of this outcome already; look for the other one
        seen = [
            any(d.instance_id == sofa_id for d in model.detect(f, ["sofa"], cap))
            for f, cap in views
        ]
        assert seen == [margins[0] <= 0] * len(seen), (seed, seen)
        decisive_missed += not seen[0]
        decisive_seen += seen[0]
        if decisive_missed >= 5 and decisive_seen >= 5:
            break
    assert decisive_missed >= 3 and decisive_seen >= 3


def test_phantoms_are_anchored_at_world_places() -> None:
    from testbench.world.assets import default_catalogue

    labels = list(default_catalogue().labels)
    places: dict[int, list[np.ndarray]] = {}
    for world in library_worlds("typical", VIEWS_PER_WORLD):
        model = seeded(world.model, 5)
        anchors = np.asarray([ph.centre_xyz for ph in model.phantoms])
        for view in world.views:
            for det in model.detect(view.frame, labels, view.capture):
                if det.instance_id is not None:
                    continue
                from tests.perception.views import world_points

                pts = world_points(view.frame, view.capture)[det.mask]
                centre = pts.mean(axis=0)
                nearest = int(np.argmin(np.linalg.norm(anchors - centre, axis=1)))
                assert np.linalg.norm(anchors[nearest] - centre) <= model.params.phantom_radius_m
                places.setdefault(id(world) * 10_000 + nearest, []).append(centre)
    again = [v for v in places.values() if len(v) >= 2]
    assert again, "no phantom was seen twice"
    for seen in again:
        spread = np.linalg.norm(np.asarray(seen) - seen[0], axis=1).max()
        assert spread <= 2 * TYPICAL.phantom_radius_m
