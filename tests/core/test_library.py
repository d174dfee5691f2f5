"""Each constraint type's feasible set, sampled on a grid, equals its analytic description."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gcvln.graph.library import Constraint, ConstraintType, EdgeRole

coord = st.floats(-5.0, 5.0, allow_nan=False)
angle = st.floats(-math.pi, math.pi, allow_nan=False)


def _grid(centre: tuple[float, float], half_m: float = 8.0, n: int = 81) -> np.ndarray:
    xs = np.linspace(centre[0] - half_m, centre[0] + half_m, n)
    gx, gy = np.meshgrid(xs, np.linspace(centre[1] - half_m, centre[1] + half_m, n))
    return np.stack([gx.ravel(), gy.ravel()], axis=1)


def _polar(points: np.ndarray, centre: np.ndarray, phi: float) -> tuple[np.ndarray, np.ndarray]:
    d = points - centre
    r = np.hypot(d[:, 0], d[:, 1])
    theta = np.abs(np.angle(np.exp(1j * (np.arctan2(d[:, 1], d[:, 0]) - phi))))
    return r, theta


def _check(feasible: np.ndarray, analytic: np.ndarray, margin: np.ndarray) -> None:
    # Points on the boundary (margin ~ 0) may go either way in floating point.
    clear = np.abs(margin) > 1e-6
    assert np.array_equal(feasible[clear], analytic[clear])
    assert clear.sum() > 0.9 * len(clear)


def _spec(ctype: ConstraintType, parents: tuple[str, ...], **kw: float) -> Constraint:
    return Constraint(ctype, "v", parents, 1, EdgeRole.WAYPOINT, **kw)  # type: ignore[arg-type]


@settings(max_examples=40, deadline=None)
@given(coord, coord, angle, st.floats(10.0, 80.0), st.floats(-180.0, 180.0))
def test_type1_is_the_effective_cone(
    ux: float, uy: float, ref: float, dphi_deg: float, offset_deg: float
) -> None:
    c = _spec(
        ConstraintType.ANGLE, ("u",), heading_offset_deg=offset_deg, angle_tolerance_deg=dphi_deg
    ).bind({"u": (ux, uy)}, ref)
    pts = _grid((ux, uy))
    m = c.min(pts)
    phi = ref + math.radians(offset_deg)
    r, theta = _polar(pts, np.array([ux, uy]), phi)
    cone = math.acos(1 - math.cos(math.radians(dphi_deg)))
    _check(m >= 0, (theta <= cone) | (r == 0), m)


@settings(max_examples=40, deadline=None)
@given(coord, coord, angle, st.floats(0.5, 4.0), st.floats(0.2, 2.0))
def test_type2_is_cone_and_annulus(ux: float, uy: float, ref: float, d: float, dd: float) -> None:
    c = _spec(
        ConstraintType.ANGLE_DISTANCE,
        ("u",),
        heading_offset_deg=90.0,
        distance_m=d,
        distance_tolerance_m=dd,
    ).bind({"u": (ux, uy)}, ref)
    pts = _grid((ux, uy))
    m = c.min(pts)
    r, theta = _polar(pts, np.array([ux, uy]), ref + math.pi / 2)
    cone = math.acos(1 - math.cos(math.radians(45.0)))
    _check(m >= 0, (theta <= cone) & (np.abs(r - d) <= dd), m)
    assert c.sum(pts) == pytest.approx(c.values(pts).sum(axis=1))


@settings(max_examples=40, deadline=None)
@given(coord, coord, coord, coord, angle)
def test_type3_is_cone_and_annulus_around_the_object(
    ux: float, uy: float, ox: float, oy: float, ref: float
) -> None:
    if math.hypot(ox - ux, oy - uy) < 0.1:
        return
    c = _spec(ConstraintType.THROUGH, ("u", "o")).bind({"u": (ux, uy), "o": (ox, oy)}, ref)
    pts = _grid((ox, oy))
    m = c.min(pts)
    phi = math.atan2(oy - uy, ox - ux)  # from u1 to u2, whatever the stage heading
    r, theta = _polar(pts, np.array([ox, oy]), phi)
    cone = math.acos(1 - math.cos(math.radians(45.0)))
    _check(m >= 0, (theta <= cone) & (np.abs(r - 1.5) <= 1.5), m)


@settings(max_examples=20, deadline=None)
@given(coord, coord, angle)
def test_type4_is_everything(ux: float, uy: float, ref: float) -> None:
    c = _spec(ConstraintType.ANY, ("u",)).bind({"u": (ux, uy)}, ref)
    pts = _grid((ux, uy))
    assert c.terms == ()
    assert np.all(c.min(pts) == 0) and np.all(c.sum(pts) == 0)


@settings(max_examples=40, deadline=None)
@given(coord, coord, st.floats(0.5, 4.0), st.floats(0.2, 2.0))
def test_type5_is_the_annulus(ux: float, uy: float, d: float, dd: float) -> None:
    c = _spec(ConstraintType.DISTANCE, ("u",), distance_m=d, distance_tolerance_m=dd).bind(
        {"u": (ux, uy)}, 0.0
    )
    pts = _grid((ux, uy))
    m = c.min(pts)
    r, _ = _polar(pts, np.array([ux, uy]), 0.0)
    _check(m >= 0, np.abs(r - d) <= dd, m)


@settings(max_examples=30, deadline=None)
@given(coord, coord, angle)
def test_type5_pass_adds_the_half_plane(ox: float, oy: float, ref: float) -> None:
    spec = Constraint(
        ConstraintType.DISTANCE,
        "v",
        ("o", "u"),
        1,
        EdgeRole.OBJECT,
        heading_offset_deg=0.0,
        halfplane=True,
    )
    c = spec.bind({"o": (ox, oy), "u": (0.0, 0.0)}, ref)
    pts = _grid((ox, oy))
    m = c.min(pts)
    d = pts - np.array([ox, oy])
    beyond = d[:, 0] * math.cos(ref) + d[:, 1] * math.sin(ref) >= 0
    _check(m >= 0, beyond & (np.hypot(d[:, 0], d[:, 1]) <= 3.0), m)


@settings(max_examples=40, deadline=None)
@given(coord, coord, st.floats(0.3, 3.0), st.floats(0.3, 3.0), angle, st.floats(0.4, 2.6))
def test_type6_is_the_gap_sector(
    ux: float, uy: float, ra: float, rb: float, mid: float, spread: float
) -> None:
    a = (ux + ra * math.cos(mid + spread / 2), uy + ra * math.sin(mid + spread / 2))
    b = (ux + rb * math.cos(mid - spread / 2), uy + rb * math.sin(mid - spread / 2))
    spec = _spec(ConstraintType.BETWEEN, ("u", "a", "b"), distance_m=1.0, distance_tolerance_m=1.0)
    c = spec.bind({"u": (ux, uy), "a": a, "b": b}, 0.0)
    pts = _grid((ux, uy))
    m = c.min(pts)
    # phi bisects the two directions; dphi is half the angle between them (paper).
    r, theta = _polar(pts, np.array([ux, uy]), mid)
    cone = math.acos(1 - math.cos(spread / 2))
    d = max(ra, rb) + 1.0
    _check(m >= 0, (theta <= cone) & (np.abs(r - d) <= 1.0), m)


def test_type3_and_type6_hand_values() -> None:
    through = _spec(ConstraintType.THROUGH, ("u", "o")).bind({"u": (0, 0), "o": (2, 0)}, 1.0)
    assert through.values([(3.5, 0.0)])[0].tolist() == pytest.approx(
        [math.cos(math.radians(45)) * 1.5, 2.25]
    )
    between = _spec(
        ConstraintType.BETWEEN, ("u", "a", "b"), distance_m=1.0, distance_tolerance_m=1.0
    ).bind({"u": (0, 0), "a": (2, 1), "b": (2, -1)}, 0.0)
    d = math.sqrt(5) + 1.0
    dphi = 0.5 * math.acos(3 / 5)  # cos of the angle between (2, 1) and (2, -1) is 3/5
    assert between.values([(d, 0.0)])[0].tolist() == pytest.approx([math.cos(dphi) * d, 1.0])
    assert between.sum([(d, 0.0)])[0] == pytest.approx(math.cos(dphi) * d + 1.0)
    assert between.min([(d, 0.0)])[0] == pytest.approx(1.0)


def test_relaxed_keeps_only_the_upper_distance() -> None:
    spec = _spec(
        ConstraintType.ANGLE_DISTANCE,
        ("u",),
        heading_offset_deg=0.0,
        distance_m=3.0,
        distance_tolerance_m=1.5,
    )
    strict = spec.bind({"u": (0, 0)}, 0.0)
    relaxed = Constraint(**{**spec.__dict__, "relaxed": True}).bind({"u": (0, 0)}, 0.0)
    behind_near = [(-1.0, 0.0)]
    assert strict.min(behind_near)[0] < 0 <= relaxed.min(behind_near)[0]
    assert relaxed.min([(0.0, 4.4)])[0] > 0 > relaxed.min([(0.0, 4.6)])[0]
    assert [t.kind for t in relaxed.terms] == ["upper_distance"]


def test_binding_needs_every_parent() -> None:
    from gcvln.errors import GcvlnError

    with pytest.raises(GcvlnError, match="not solved yet"):
        _spec(ConstraintType.THROUGH, ("u", "o")).bind({"u": (0, 0)}, 0.0)
