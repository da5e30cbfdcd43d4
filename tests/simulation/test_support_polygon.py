"""Support polygons: hull corners, and a point's signed margin inside them."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stairs.simulation.support_polygon import hull_corners, margin

SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])


def testhull_corners_are_the_outer_points_counter_clockwise_thinned_to_the_most() -> None:
    rng = np.random.default_rng(2)
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    inner = rng.uniform(0.1, 0.9, (30, 2))
    xy = np.concatenate([inner, square])
    corners = hull_corners(xy, 8)
    assert sorted(map(tuple, xy[corners])) == sorted(map(tuple, square))
    angles = np.linspace(0.0, 2.0 * np.pi, 40, endpoint=False)
    ring = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    thinned = hull_corners(ring, 8)
    assert thinned.size == 8
    a = ring[thinned] - ring[thinned].mean(axis=0)
    b = np.roll(a, -1, axis=0)
    signed = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    assert np.all(signed > 0)  # counter-clockwise


@settings(max_examples=50, deadline=None)
@given(st.integers(0, 10_000))
def test_points_one_above_another_with_round_off_in_x_keep_the_hulls_extremes(seed: int) -> None:
    """A toe edge beside a flat sole, both ending at the same x (two box feet side by side, one
    on its toe): forward kinematics leaves 1e-16 m of noise in x, which must not drop the
    edge's far corner (it did: the polygon lost the toe, and a ZMP 2.4 cm inside read 3.5 cm
    outside)."""
    rng = np.random.default_rng(seed)
    xy = np.array([[0.16, 0.05], [0.16, 0.15], [-0.06, -0.05], [-0.06, -0.15], [0.16, -0.15], [0.16, -0.05]])
    noisy = xy + rng.uniform(-3e-16, 3e-16, xy.shape)
    corners = {tuple(np.round(p, 9)) for p in noisy[hull_corners(noisy, len(noisy))]}
    assert corners >= {(0.16, 0.15), (0.16, -0.15), (-0.06, -0.15), (-0.06, -0.05)}
    assert margin(noisy, np.array([0.1357879, -0.01526983])) == pytest.approx(0.0242121, abs=1e-6)


@pytest.mark.parametrize(
    ("point", "expected"),
    [((0.5, 0.5), 0.5), ((0.9, 0.5), 0.1), ((1.2, 0.5), -0.2), ((0.5, -0.05), -0.05), ((0.0, 0.3), 0.0)],
)
def test_a_points_margin_is_its_distance_to_the_nearest_edge_signed(
    point: tuple[float, float], expected: float
) -> None:
    inner = np.random.default_rng(1).uniform(0.2, 0.8, (10, 2))  # points inside change nothing
    assert margin(np.concatenate([SQUARE, inner]), np.array(point)) == pytest.approx(expected)


def test_a_line_or_a_point_of_support_has_no_inside() -> None:
    edge = np.array([[0.0, 0.0], [0.0, 1.0], [0.0, 0.5]])
    assert margin(edge, np.array([0.1, 0.5])) == pytest.approx(-0.1)
    assert margin(edge, np.array([0.0, 1.5])) == pytest.approx(-0.5)
    assert margin(np.array([[2.0, 2.0]]), np.array([2.0, 3.0])) == pytest.approx(-1.0)


@settings(max_examples=60, deadline=None)
@given(st.floats(-3.0, 3.0), st.floats(-3.0, 3.0), st.floats(0.1, 2.0), st.floats(0.0, 6.3))
def test_the_margin_moves_with_the_polygon_and_is_positive_exactly_inside(
    x: float, y: float, size: float, turn: float
) -> None:
    rotation = np.array([[np.cos(turn), -np.sin(turn)], [np.sin(turn), np.cos(turn)]])
    polygon = (SQUARE - 0.5) * size @ rotation.T + [x, y]
    local = np.random.default_rng(int(size * 1000)).uniform(-1.0, 1.0, 2) * size
    point = local @ rotation.T + [x, y]
    inside = bool(np.all(np.abs(local) < size / 2))
    value = margin(polygon, point)
    assert (value > 0) == inside or abs(value) < 1e-12
    if inside:
        assert value == pytest.approx(size / 2 - np.abs(local).max(), abs=1e-9)
