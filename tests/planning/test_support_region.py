"""The support region's slices: the x and y a polygon leaves the ZMP, a margin inside its edges."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stairs.planning.feet import AIRBORNE, FLAT
from stairs.planning.support_region import SupportRegion, _slice
from stairs.robot.real_robot import RealRobot
from stairs.simulation.support_polygon import hull_corners, margin


def _rectangle(x0: float, x1: float, y0: float, y1: float) -> np.ndarray:
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])


def test_a_sole_leaves_its_width_less_the_margin_sideways_and_its_length_forward() -> None:
    sole = _rectangle(-0.1, 0.2, 0.02, 0.14)
    assert _slice(sole, 0.05, 0.01, axis=1) == pytest.approx((0.03, 0.13))
    assert _slice(sole, 0.08, 0.01, axis=0) == pytest.approx((-0.09, 0.19))


@settings(max_examples=60, deadline=None)
@given(
    st.floats(0.1, 0.4),
    st.floats(-0.1, 0.1),
    st.floats(0.0, 0.3),
    st.floats(0.0, 0.02),
    st.floats(0.0, 1.0),
    st.floats(0.0, 1.0),
)
def test_a_point_inside_both_slices_is_the_margin_inside_the_hull_of_two_soles(
    step: float, shift: float, rise: float, want: float, u: float, v: float
) -> None:
    """Two soles side by side and one ahead (double support on two treads): every point the
    slices leave (y between the sides at its x, x between heel and toe at its y) is at least
    ``want`` inside the hull, as :func:`margin` (the 3-D check's) measures it; and the slice's
    ends are on the margin's boundary."""
    rear = _rectangle(-0.1, 0.1, -0.15, -0.03)
    front = _rectangle(step - 0.1, step + 0.1, 0.03 + shift, 0.15 + shift)
    xy = np.concatenate([rear, front])
    hull = xy[hull_corners(xy, len(xy))]
    x_lo, x_hi = -0.1 + want, step + 0.1 - want
    x = x_lo + u * (x_hi - x_lo)
    lo, hi = _slice(hull, x, want, axis=1)
    if hi < lo:
        return  # no y at this x is that far inside
    y = lo + v * (hi - lo)
    a, b = _slice(hull, y, want, axis=0)
    if a <= x <= b:
        assert margin(hull, np.array([x, y])) >= want - 1e-9
    for end in (lo, hi):
        assert (
            margin(hull, np.array([x, end])) == pytest.approx(want, abs=1e-9)
            or margin(hull, np.array([x, end])) < want + 1e-9
        )


def test_a_polygon_with_no_side_gives_its_corners_extent() -> None:
    toe = np.array([[0.1, -0.05], [0.1, 0.05]])
    assert _slice(toe, 0.1, 0.01, axis=1) == (-0.05, 0.05)


@pytest.mark.slow
def test_talos_region_is_its_soles_touching_points_and_holds_within_a_phase() -> None:
    """On TALOS standing with both soles flat the region is the hull of the soles' lowest
    points (their collision meshes, within 1 mm), computed from the sole targets alone: it
    equals the hull forward kinematics gives for the robot standing there; airborne feet count
    for nothing."""
    import pinocchio as pin

    from stairs.simulation.foot_contacts import FootContacts

    robot = RealRobot.load("talos_legs")
    n = 5
    points = {"H": np.column_stack([np.full(n, 0.1), np.full(n, robot.geometry.hip_height_max - 0.1)])}
    for leg, x in ((1, 0.0), (2, 0.2)):
        points[f"A{leg}"] = np.column_stack([np.full(n, x), np.zeros(n)])
        points[f"S{leg}"] = np.column_stack([np.full(n, x + 0.1), np.zeros(n)])
        points[f"T{leg}"] = np.column_stack([np.full(n, x + 0.12), np.zeros(n)])
    contact = np.array([[FLAT] * n, [FLAT, FLAT, AIRBORNE, AIRBORNE, FLAT]])
    region = SupportRegion.of(robot, points, contact, dt=0.005)
    assert region.phase.tolist() == [0, 0, 1, 1, 2]
    q = robot.whole_body(points, np.arange(n) * 0.005, np.zeros((n, 0)))
    model = robot.full_model
    data = model.createData()
    feet = FootContacts.of(robot)
    for i in range(n):
        pin.forwardKinematics(model, data, q[i])
        touching = [feet.world(data, leg)[0] for leg in (0, 1) if contact[leg, i] != AIRBORNE]
        low = [p[p[:, 2] <= p[:, 2].min() + 1e-3, :2] for p in touching]
        xy = np.concatenate(low)
        expected = xy[hull_corners(xy, len(xy))]
        got = region.polygon(i)
        assert sorted(map(tuple, np.round(got, 6))) == sorted(map(tuple, np.round(expected, 6)))


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000), st.floats(0.0, 0.02), st.sampled_from([0, 1]))
def test_the_slices_of_many_polygons_at_once_are_each_ones_slice(seed: int, want: float, axis: int) -> None:
    from stairs.planning.support_region import _slices

    rng = np.random.default_rng(seed)
    polygons = []
    for _ in range(6):
        xy = rng.uniform(-0.2, 0.2, size=(int(rng.integers(1, 12)), 2))
        polygons.append(xy[hull_corners(xy, len(xy))])
    polygons.append(np.zeros((0, 2)))
    region = SupportRegion(np.arange(len(polygons)), tuple(polygons), np.zeros(len(polygons), dtype=int))
    at = rng.uniform(-0.2, 0.2, size=len(polygons))
    lo, hi = _slices(region._padded, region._counts, at, want, axis)
    for k, corners in enumerate(polygons):
        assert (lo[k], hi[k]) == pytest.approx(_slice(corners, float(at[k]), want, axis), abs=1e-12)


def test_the_depth_is_the_inscribed_circles_radius() -> None:
    """A 0.2 x 0.1 m rectangle is 5 cm deep, a 0.3-0.4-0.5 m right triangle 10 cm (its inradius,
    (a + b - c) / 2), a segment not at all; to the grid's 0.05 mm."""
    shapes = (
        (_rectangle(0.0, 0.2, 0.0, 0.1), 0.05),
        (np.array([[0.0, 0.0], [0.3, 0.0], [0.0, 0.4]]), 0.1),
        (np.array([[0.0, 0.0], [0.3, 0.0]]), 0.0),
    )
    for corners, depth in shapes:
        region = SupportRegion(np.array([0]), (corners,), np.zeros(1, dtype=int))
        assert region.depth(0) == pytest.approx(depth, abs=5e-5)


@pytest.mark.slow
def test_the_humans_3d_balance_is_refused_with_a_polygon_no_zmp_is_a_centimetre_inside() -> None:
    """The human's feet on the default stairs, both on their toes in double support, leave a
    sliver no point of which is 1 cm inside: the refusal names that instant and the depth, and
    no point of that polygon (the 3-D checks' margin, random points) is deeper than it says."""
    from stairs.exceptions import Unbalanced
    from stairs.planning.balance import BALANCE_MARGIN
    from stairs.planning.feet import TOE_PIVOT
    from stairs.planning.planner import plan
    from stairs.planning.request import parse_request

    request = {"robot": {"name": "human"}, "rate_hz": 200, "strategies": ["brachistochrone"], "balance": "multibody_3d"}
    with pytest.raises(Unbalanced) as err:
        plan(parse_request(request).to_config())
    limit = err.value.limit
    assert limit.startswith("the support polygon at t = ")
    assert "no point of which is 10 mm inside it" in limit
    sample = int(limit.split("(sample ")[1].split(")")[0])
    depth = float(limit.split("the deepest ")[1].split(" mm")[0]) * 1e-3
    lipm = plan(parse_request({**request, "balance": "lipm"}).to_config())
    assert lipm.feet.contact[:, sample].tolist() == [TOE_PIVOT, TOE_PIVOT]
    sp = lipm.plans["brachistochrone"]
    region = SupportRegion.of(lipm.robot, sp.points, lipm.feet.contact, float(sp.t[1] - sp.t[0]))
    corners = region.polygon(sample)
    rng = np.random.default_rng(0)
    weights = rng.dirichlet(np.ones(len(corners)), size=20_000)
    deepest = max(margin(corners, p) for p in weights @ corners)
    assert deepest <= depth + 1e-4 < BALANCE_MARGIN
