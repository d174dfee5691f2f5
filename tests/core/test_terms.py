"""Sub-constraints against hand-computed values, and their gradients against finite differences."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gcvln.graph.terms import AngleTerm, DistanceTerm, HalfPlaneTerm, UpperDistanceTerm

S2 = math.sqrt(2.0)


@pytest.mark.parametrize(
    ("v", "expected"),
    [
        ((1.0, 0.0), S2 / 2),  # along phi: cos(45) * 1 - (1 - 1)
        ((0.0, 1.0), S2 / 2 - 1.0),  # 90 deg off: cos(45) - (1 - 0)
        ((1.0, 1.0), 1.0 - (S2 - 1.0)),  # 45 deg off: cos(45) * sqrt2 - (sqrt2 - 1)
        ((-1.0, 0.0), S2 / 2 - 2.0),  # behind
        ((0.0, 0.0), 0.0),  # at u
    ],
)
def test_angle_term_hand_values(v: tuple[float, float], expected: float) -> None:
    term = AngleTerm((0.0, 0.0), 0.0, math.radians(45.0))
    assert term.evaluate([v])[0] == pytest.approx(expected, abs=1e-12)


def test_angle_term_rotated_and_shifted() -> None:
    # u = (1, 2), phi = 90 deg: v = (1, 4) lies on the baseline, r = 2 -> 2 cos(30 deg).
    term = AngleTerm((1.0, 2.0), math.pi / 2, math.radians(30.0))
    assert term.evaluate([(1.0, 4.0)])[0] == pytest.approx(2 * math.cos(math.radians(30)))
    # v = (3, 2): perpendicular, r = 2 -> 2 cos(30) - 2.
    assert term.evaluate([(3.0, 2.0)])[0] == pytest.approx(2 * math.cos(math.radians(30)) - 2)


def test_angle_effective_cone_is_73_degrees_for_45() -> None:
    term = AngleTerm((0.0, 0.0), 0.0, math.radians(45.0))
    assert math.degrees(term.effective_half_angle_rad) == pytest.approx(72.968, abs=1e-3)
    inside = math.radians(72.5)
    outside = math.radians(73.5)
    assert term.evaluate([(math.cos(inside), math.sin(inside))])[0] > 0
    assert term.evaluate([(math.cos(outside), math.sin(outside))])[0] < 0


@pytest.mark.parametrize(
    ("v", "expected"),
    [
        ((1.0, 1.0), 0.0),  # r = 0: 1.5^2 - 1.5^2
        ((4.0, 1.0), 0.0),  # r = 3
        ((2.5, 1.0), 2.25),  # r = d
        ((1.0, 6.0), 2.25 - 12.25),  # r = 5
    ],
)
def test_distance_term_hand_values(v: tuple[float, float], expected: float) -> None:
    term = DistanceTerm((1.0, 1.0), 1.5, 1.5)
    assert term.evaluate([v])[0] == pytest.approx(expected)


def test_halfplane_and_upper_distance_hand_values() -> None:
    half = HalfPlaneTerm((2.0, 0.0), 0.0)
    assert half.evaluate([(3.0, 5.0), (1.0, 0.0)]).tolist() == pytest.approx([1.0, -1.0])
    upper = UpperDistanceTerm((0.0, 0.0), 3.0)
    assert upper.evaluate([(0.0, 0.0), (3.0, 4.0)]).tolist() == pytest.approx([3.0, -2.0])


@pytest.mark.parametrize(
    "term",
    [
        AngleTerm((0.3, -0.2), 0.7, math.radians(45.0)),
        DistanceTerm((0.3, -0.2), 1.5, 1.0),
        HalfPlaneTerm((0.3, -0.2), -2.0),
        UpperDistanceTerm((0.3, -0.2), 2.0),
    ],
)
def test_gradients_match_finite_differences(term: object) -> None:
    rng = np.random.default_rng(1)
    h = 1e-6
    for p in rng.uniform(-3, 3, size=(20, 2)):
        numeric = np.array(
            [
                (term.evaluate([p + d])[0] - term.evaluate([p - d])[0]) / (2 * h)  # type: ignore[attr-defined]
                for d in (np.array([h, 0.0]), np.array([0.0, h]))
            ]
        )
        assert term.gradient(p) == pytest.approx(numeric, abs=1e-5)  # type: ignore[attr-defined]


def test_bounds_contain_the_satisfied_set() -> None:
    term = DistanceTerm((1.0, -1.0), 2.0, 0.5)
    assert term.bounds() == (-1.5, 3.5, -3.5, 1.5)
    assert AngleTerm((0, 0), 0, 1).bounds() is None
