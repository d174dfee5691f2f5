"""Object instances fused across analytic frames."""

from __future__ import annotations

import numpy as np

from gcvln.mapping import BevMap, MapConfig
from gcvln.mapping.objects import Region
from gcvln.mapping.synthetic import Box, camera_pose, render
from gcvln.types import CameraIntrinsics, Detection, RgbdFrame

INTR = CameraIntrinsics.from_hfov(320, 200, 90.0)
SOFA = Box((2.0, 0.5, 0.0), (2.9, 1.8, 0.8), 7)
CHAIR = Box((2.2, -1.4, 0.0), (2.7, -0.9, 0.9), 8)
WALL = Box((4.0, -5.0, 0.0), (4.2, 5.0, 2.5), 1)
LABELS = {7: "sofa", 8: "chair"}


def _detections(frame: RgbdFrame) -> list[Detection]:
    assert frame.segmentation is not None
    out = []
    for iid, label in LABELS.items():
        mask = frame.segmentation == iid
        if mask.sum() > 30:
            out.append(Detection(label, 0.9, mask))
    return out


def _scan(m: BevMap, yaws_deg: list[float], x: float = 0.0, y: float = 0.0) -> None:
    for i, yaw in enumerate(yaws_deg):
        f = render([SOFA, CHAIR, WALL], camera_pose(x, y, 0.88, np.radians(yaw)), INTR, stamp_s=i)
        m.update(f, _detections(f))


def test_instances_fuse_across_frames_with_true_geometry() -> None:
    m = BevMap()
    _scan(m, [-15.0, 0.0, 15.0])
    sofas = m.objects.query("sofa")
    chairs = m.objects.query("chair")
    assert len(sofas) == 1 and len(chairs) == 1
    sofa = sofas[0]
    assert sofa.sightings == 3
    cx, cy = sofa.footprint_centre_xy
    assert 2.0 <= cx <= 2.9 and 0.5 <= cy <= 1.8
    lo, hi = sofa.extent_min_xyz, sofa.extent_max_xyz
    assert lo[0] >= 2.0 - 0.06 and lo[1] >= 0.5 - 0.06 and hi[2] <= 0.8 + 0.06
    # Points lie on the box surface: none farther than a voxel from it.
    p = sofa.points_xyz
    assert np.all((p[:, 0] > 1.94) & (p[:, 0] < 2.96) & (p[:, 1] > 0.44) & (p[:, 1] < 1.86))
    assert 0.8 < sofa.confidence <= 0.9 + 1e-9


def test_one_frame_false_positive_is_not_returned() -> None:
    m = BevMap(MapConfig(min_sightings=2))
    f = render([SOFA, CHAIR, WALL], camera_pose(0, 0, 0.88, 0.0), INTR)
    ghost = np.zeros(f.depth_m.shape, dtype=bool)
    ghost[60:90, 20:50] = True  # a patch of wall, once
    m.update(f, [*_detections(f), Detection("piano", 0.8, ghost)])
    f2 = render([SOFA, CHAIR, WALL], camera_pose(0, 0, 0.88, 0.1), INTR, stamp_s=1.0)
    m.update(f2, _detections(f2))
    assert m.objects.query("piano") == []
    assert len(m.objects.query("piano", min_sightings=1)) == 1
    assert len(m.objects.query("sofa")) == 1


def test_query_by_region_and_predicate() -> None:
    m = BevMap()
    _scan(m, [-15.0, 0.0, 15.0])
    left = Region(box_xy=(0.0, 5.0, 0.0, 5.0))
    assert [i.label for i in m.objects.query(region=left)] == ["sofa"]
    near_chair = Region(centre_xy=(2.45, -1.15), radius_m=0.5)
    assert [i.label for i in m.objects.query(region=near_chair)] == ["chair"]
    assert len(m.objects.query(lambda label: label in {"sofa", "chair"})) == 2


def test_label_confusion_votes_keep_majority_label() -> None:
    m = BevMap()
    for i, yaw in enumerate([-10.0, 0.0, 10.0, 5.0]):
        f = render([SOFA, WALL], camera_pose(0, 0, 0.88, np.radians(yaw)), INTR, stamp_s=i)
        assert f.segmentation is not None
        label = "bed" if i == 1 else "sofa"
        m.update(f, [Detection(label, 0.9, f.segmentation == 7)])
    insts = m.objects.query(min_sightings=1)
    assert len(insts) == 1 and insts[0].label == "sofa" and insts[0].sightings == 4


def test_background_bleeding_into_a_mask_is_dropped() -> None:
    m = BevMap()
    f = render([SOFA, WALL], camera_pose(0, 0, 0.88, 0.0), INTR)
    assert f.segmentation is not None
    mask = f.segmentation == 7
    rows, cols = np.nonzero(mask)
    bleed = np.zeros_like(mask)
    bleed[rows.min() : rows.min() + 10, cols.max() + 1 : cols.max() + 4] = True  # wall pixels
    m.update(f, [Detection("sofa", 0.9, mask | bleed)])
    inst = m.objects.query(min_sightings=1)[0]
    assert inst.points_xyz[:, 0].max() < 3.0  # nothing from the wall at x = 4
