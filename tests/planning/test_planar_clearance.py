"""Foot clearance against hand-made stair and foot geometry with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.planning.planar_clearance import foot_clearance
from stairs.planning.stairs import Stairs

STAIRS = Stairs(rise=0.2, tread=0.3, steps=1, foot=0.17)  # nosing at x = 0.18


def _clearance(foot: list[list[float]]) -> float:
    f = np.array([foot], dtype=float)
    return float(foot_clearance(f, STAIRS.profile(), STAIRS.surface(f[..., 0]))[0])


def test_foot_hovering_above_the_landing() -> None:
    assert _clearance([[0.0, 0.05], [0.12, 0.05], [0.17, 0.05]]) == pytest.approx(0.05)


def test_foot_beyond_the_nosing_measures_to_the_edge() -> None:
    # Flat foot 0.1 past the nosing at its height: closest stair point is the nosing corner.
    assert _clearance([[0.28, 0.0], [0.40, 0.0], [0.45, 0.0]]) == pytest.approx(0.10)
    # Hanging in front of the riser, 0.03 from it.
    assert _clearance([[0.21, -0.05], [0.21, -0.10], [0.21, -0.15]]) == pytest.approx(0.03)


def test_vertex_inside_a_tread_is_negative_by_its_depth() -> None:
    assert _clearance([[0.0, 0.02], [0.12, -0.01], [0.17, 0.02]]) == pytest.approx(-0.01)


def test_nosing_poking_through_a_link_is_negative() -> None:
    # Both ends outside the stairs, the sole link passes 0.01 below the nosing corner.
    got = _clearance([[0.10, 0.01], [0.30, -0.05], [0.35, -0.05]])
    direction = np.array([0.20, -0.06]) / np.hypot(0.20, -0.06)
    to_corner = np.array([0.18 - 0.10, 0.0 - 0.01])
    depth = abs(to_corner[0] * direction[1] - to_corner[1] * direction[0])
    assert got == pytest.approx(-depth)


def test_touching_is_zero() -> None:
    assert _clearance([[0.0, 0.0], [0.12, 0.0], [0.17, 0.0]]) == pytest.approx(0.0, abs=1e-15)


def test_profile_runs_landing_to_floor() -> None:
    s = Stairs(rise=0.17, tread=0.29, steps=3, foot=0.17)
    p = s.profile()
    assert p.shape == (8, 2)
    assert p[0, 1] == 0.0
    assert p[-1, 1] == pytest.approx(-0.51)
    np.testing.assert_allclose(p[1:-1:2, 0], p[2:-1:2, 0])  # risers are vertical
    np.testing.assert_allclose(np.diff(p[1:-1:2, 0]), 0.29)  # nosings one tread apart


def test_runs_measured_against_the_nearby_outline_equal_the_whole_outline() -> None:
    # foot_clearance measures each run of consecutive samples against only the outline parts
    # that can be nearest; here every foot against every segment and corner of a 10-step flight
    # by hand, with random ignore masks: the same numbers, exactly.
    from stairs.planning.planar_clearance import point_segment_distance

    stairs = Stairs(rise=0.17, tread=0.29, steps=10, foot=0.17)
    profile = stairs.profile()
    rng = np.random.default_rng(5)
    n = 400
    x = np.sort(rng.uniform(-0.3, 3.2, n))
    heel = np.stack([x, stairs.surface(x) + rng.uniform(0.005, 0.4, n)], axis=1)
    angle = rng.uniform(-0.6, 0.6, n)
    sole = heel + 0.12 * np.stack([np.cos(angle), np.sin(angle)], axis=1)
    toe = sole + 0.05 * np.stack([np.cos(angle - 0.3), np.sin(angle - 0.3)], axis=1)
    feet = np.stack([heel, sole, toe], axis=1)
    ignore = rng.random((n, profile.shape[0] - 1)) < 0.2
    rows = np.flatnonzero(rng.random(n) < 0.7)  # runs with gaps between them
    got = foot_clearance(feet, profile, stairs.surface(feet[..., 0]), ignore, rows)
    f = feet[rows]
    d_vertex = point_segment_distance(f[:, :, None, :], profile[:-1][None, None], profile[1:][None, None])
    d_vertex = np.where(ignore[rows][:, None, :], np.inf, d_vertex).min(axis=(1, 2))
    d_corner = point_segment_distance(profile[None, :, None, :], f[:, None, :-1, :], f[:, None, 1:, :])
    both = np.ones((rows.size, profile.shape[0]), dtype=bool)
    both[:, 1:] &= ignore[rows]
    both[:, :-1] &= ignore[rows]
    d_corner = np.where(both[:, :, None], np.inf, d_corner).min(axis=(1, 2))
    want = np.minimum(d_vertex, d_corner)
    inside = got[rows] < 0.0
    assert not inside.all()
    np.testing.assert_array_equal(got[rows][~inside], want[~inside])
