"""The evidence an instance needs before it is a landmark: strong enough best scores, and
reported often enough when plainly in view (gcvln.mapping.objects.LandmarkEvidence)."""

from __future__ import annotations

import numpy as np

from gcvln.mapping import BevMap, MapConfig
from gcvln.mapping.synthetic import Box, camera_pose, render
from gcvln.mapping.visibility import ViewCheck, in_clear_view
from gcvln.types import CameraIntrinsics, Detection, RgbdFrame

INTR = CameraIntrinsics.from_hfov(320, 200, 90.0)
SOFA = Box((2.0, 0.5, 0.0), (2.9, 1.8, 0.8), 7)
ARMCHAIR = Box((2.2, -1.4, 0.0), (2.9, -0.7, 0.9), 8)
WALL = Box((4.0, -5.0, 0.0), (4.2, 5.0, 2.5), 1)
SCENE = [SOFA, ARMCHAIR, WALL]


def _frame(yaw_deg: float, stamp_s: float, x: float = 0.0) -> RgbdFrame:
    return render(SCENE, camera_pose(x, 0.0, 0.88, np.radians(yaw_deg)), INTR, stamp_s=stamp_s)


def _mask(frame: RgbdFrame, iid: int) -> np.ndarray:
    assert frame.segmentation is not None
    return frame.segmentation == iid


def _map(**evidence: float) -> BevMap:
    return BevMap(MapConfig(min_sightings=2, **evidence))  # type: ignore[arg-type]


def test_a_look_alike_reported_with_low_scores_is_not_a_landmark() -> None:
    """The armchair answers "sofa" in every frame, but only ever with a look-alike's score."""
    for rule_on in (True, False):
        m = _map(min_top_score=0.5 if rule_on else 0.0)
        for i, yaw in enumerate((-20.0, -10.0, 0.0, 10.0)):
            f = _frame(yaw, float(i))
            sofa, look_alike = _mask(f, 7), _mask(f, 8)
            m.update(f, [Detection("sofa", 0.85, sofa), Detection("sofa", 0.42, look_alike)])
        sofas = m.objects.query("sofa")
        ys = sorted(float(s.footprint_centre_xy[1]) for s in sofas)
        if rule_on:
            assert len(sofas) == 1 and ys[0] > 0.4  # the sofa only
        else:
            assert len(sofas) == 2 and ys[0] < -0.6  # the armchair too


def test_a_real_object_needs_only_a_few_good_scores() -> None:
    """Two clear sightings among poor ones: the mean of the best three still counts it."""
    m = _map(min_top_score=0.5)
    scores = (0.35, 0.8, 0.36, 0.75, 0.34)
    for i, score in enumerate(scores):
        f = _frame(-10.0 + 5 * i, float(i))
        m.update(f, [Detection("sofa", score, _mask(f, 7))])
    sofa = m.objects.query("sofa")
    assert len(sofa) == 1
    assert abs(sofa[0].top_score(3) - (0.8 + 0.75 + 0.36) / 3) < 1e-9


def test_an_object_reported_whenever_in_view_keeps_its_rate() -> None:
    m = _map(min_detection_rate=0.2)
    for i in range(12):
        f = _frame(-10.0 + 2 * i, float(i))
        m.update(f, [Detection("sofa", 0.9, _mask(f, 7))])
    sofa = m.objects.query("sofa")
    assert len(sofa) == 1
    assert sofa[0].views == 12 and sofa[0].view_hits == 12


def test_a_phantom_reported_once_in_many_views_is_dropped() -> None:
    """A false "sofa" on a wall patch, reported in 2 of 16 frames that had the patch in view:
    (2 + 1) / (16 + 2) is under 0.2."""
    for rule_on in (True, False):
        m = _map(min_detection_rate=0.2 if rule_on else 0.0)
        for i in range(16):
            f = _frame(-8.0 + i, float(i), x=0.8)  # the wall 3.2 m ahead
            dets = [Detection("armchair", 0.9, _mask(f, 8))]
            if i in (0, 5):
                wall = _mask(f, 1)
                wall[:, :140] = False
                wall[:, 180:] = False
                dets.append(Detection("sofa", 0.9, wall))
            m.update(f, dets)
        phantoms = m.objects.query("sofa")
        assert len(phantoms) == (0 if rule_on else 1)
        inst = next(i for i in m.objects.all_instances() if i.label == "sofa")
        assert inst.sightings == 2 and inst.views == 16


def test_clear_view_needs_range_whole_in_image_and_no_occluder() -> None:
    f = _frame(0.0, 0.0)
    sofa_pts = np.array([[2.0, 0.6, 0.4], [2.0, 1.7, 0.4], [2.0, 1.1, 0.7], [2.0, 1.1, 0.1]])
    check = ViewCheck()
    assert in_clear_view(sofa_pts, f, check)
    # Out of range from 3 m further back.
    assert not in_clear_view(sofa_pts, _frame(0.0, 0.0, x=-3.0), check)
    # Looking away: not in the image.
    assert not in_clear_view(sofa_pts, _frame(120.0, 0.0), check)
    # Behind the wall: the wall's depth returns stand in front of it.
    hidden = sofa_pts + np.array([2.5, 0.0, 0.0])
    assert not in_clear_view(hidden, f, check)


def test_a_mask_spilled_onto_the_wall_behind_is_trimmed_before_mapping() -> None:
    """A plant 0.1 m in front of a wall, seen obliquely, its mask dilated by two pixels: the
    spill lands on the wall right behind it, joins it in 3D and drags its centre along the
    wall; trimmed, the centre stays on the plant."""
    from scipy import ndimage

    plant = Box((3.5, 0.8, 0.0), (3.9, 1.2, 1.0), 7)
    views = [(1.0, 3.0), (1.2, 2.8), (1.4, 2.6)]
    for trim_px in (2, 0):
        m = BevMap(MapConfig(min_sightings=1, mask_bleed_px=trim_px))
        for i, (x, y) in enumerate(views):
            f = render([plant, WALL], camera_pose(x, y, 0.88, np.radians(-40.0)), INTR, stamp_s=i)
            assert f.segmentation is not None
            spilled = ndimage.binary_dilation(f.segmentation == 7, iterations=2)
            m.update(f, [Detection("plant", 0.9, spilled)])
        (inst,) = m.objects.all_instances()
        error_m = float(np.hypot(*(inst.footprint_centre_xy - np.array([3.7, 1.0]))))
        if trim_px:
            assert error_m < 0.1
        else:
            assert error_m > 0.15
