"""Swing foot: toe-foot lift-off about fixed pivots, bridge, cycloid, theta_c0."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stairs.exceptions import InfeasiblePlan
from stairs.planning.gait_parameters import FootParameters, Timing
from stairs.planning.swing import BRIDGE_LIFT, SwingPath, derive_theta_c0, foot_points, lift_off
from stairs.planning.time_law import smoothstep
from stairs.robot.parameters import LegGeometry

LEG = LegGeometry(0.40, 0.40, 0.12, 0.05)
TIMING = Timing()
FOOT = FootParameters()


def test_lift_off_pivots_stay_fixed() -> None:
    tau = np.linspace(0.0, TIMING.t2, 1501)
    ankle, sole, toe = lift_off(tau, LEG, FOOT, TIMING)
    pts = foot_points(ankle, sole, toe, LEG)
    # The toe tip T never moves during double support.
    np.testing.assert_allclose(pts[:, 2], np.tile([LEG.foot, 0.0], (tau.size, 1)), atol=1e-15)
    # Until t1 the toe link is flat, so S stays on the ground too (rotation about S).
    early = tau <= TIMING.t1
    np.testing.assert_allclose(pts[early, 1], np.tile([LEG.sole, 0.0], (early.sum(), 1)), atol=1e-15)
    # Eq. 1-2 of the paper, in absolute link angles.
    np.testing.assert_allclose(ankle[:, 0], LEG.sole * (1 - np.cos(sole)) + LEG.toe * (1 - np.cos(toe)), atol=1e-15)
    np.testing.assert_allclose(ankle[:, 1], LEG.sole * np.sin(sole) + LEG.toe * np.sin(toe), atol=1e-15)
    # End states: theta_a reached at t1, sole back to level and toe at theta_b at t2.
    assert sole[np.searchsorted(tau, TIMING.t1)] == pytest.approx(FOOT.theta_a)
    assert (sole[-1], toe[-1]) == pytest.approx((0.0, FOOT.theta_b))
    # tp is where the sole is halfway back.
    tp = lift_off(np.array([TIMING.tp]), LEG, FOOT, TIMING)[1][0]
    assert tp == pytest.approx(0.5 * FOOT.theta_a)


def test_lift_off_is_at_rest_at_phase_boundaries() -> None:
    h = 1e-4
    for t in (0.0 + h, TIMING.t1, TIMING.t2 - h):
        ankle = lift_off(np.array([t - h, t, t + h]), LEG, FOOT, TIMING)[0]
        speed = np.linalg.norm(ankle[2] - ankle[0]) / (2 * h)
        assert speed < 1e-5, t


def _swing() -> SwingPath:
    return SwingPath.between(np.array([0.0, 0.0]), np.array([0.58, -0.34]), LEG, FOOT, TIMING)


def test_swing_path_ends_and_cycloid() -> None:
    path = _swing()
    start = path.ankle(np.array([0.0]))[0]
    end = path.ankle(np.array([1.0]))[0]
    offset = lift_off(np.array([TIMING.t2]), LEG, FOOT, TIMING)[0][0]
    np.testing.assert_allclose(start, offset, atol=1e-15)  # continues from lift-off
    np.testing.assert_allclose(end, np.array([0.58, -0.34]) + offset, atol=1e-12)  # reverse landing starts
    assert path.radius == pytest.approx(0.17)  # r = rise / 2 of the drop
    # Points past the blend lie on the cycloid x = r (tc - sin tc), z = r (1 - cos tc), ending at 2 pi.
    s = np.linspace(path.blend, 1.0, 200)
    tc = path.cycloid_parameter(s)
    origin = path.landing - path.radius * np.array([2 * math.pi, 0.0])
    np.testing.assert_allclose(
        path.ankle(s), origin + path.radius * np.stack([tc - np.sin(tc), 1 - np.cos(tc)], 1), atol=1e-12
    )


def test_swing_velocity_is_continuous_at_the_blend() -> None:
    path = _swing()
    u = np.linspace(0.0, 1.0, 200001)
    s = smoothstep(u)
    x = path.ankle(s)
    v = np.gradient(x, u[1] - u[0], axis=0)
    i = int(np.searchsorted(s, path.blend))
    jump = np.linalg.norm(v[i + 2] - v[i - 2])
    scale = np.linalg.norm(v[i])
    assert jump < 1e-3 * scale
    # Zero velocity at both ends of the swing.
    assert np.linalg.norm(v[0]) < 1e-9
    assert np.linalg.norm(v[-1]) < 1e-9


def _bezier_derivative(control: np.ndarray, order: int) -> np.ndarray:
    """d^order B / du^order at u = 1 of the Bezier with ``control``, from its control points."""
    n = control.shape[0] - 1
    c = control.copy()
    for k in range(order):
        c = (n - k) * np.diff(c, axis=0)
    return c[-1]


@pytest.mark.parametrize(
    ("rise", "tread", "c0", "lift"),
    [(0.17, 0.29, FOOT.theta_c0, BRIDGE_LIFT), (0.15, 0.32, 3.6, BRIDGE_LIFT), (0.18, 0.30, 3.3, BRIDGE_LIFT),
     (0.17, 0.29, 3.6, 0.2)],
)  # fmt: skip
def test_the_bridge_joins_the_cycloid_up_to_its_jerk(rise: float, tread: float, c0: float, lift: float) -> None:
    """Position, velocity, acceleration and jerk of the bridge's end (its control points, exact)
    equal the cycloid's at theta_c0 (its closed form), per unit of path parameter, at any lift."""
    foot = FootParameters(theta_c0=c0)
    path = SwingPath.between(np.zeros(2), np.array([2 * tread, -2 * rise]), LEG, foot, TIMING, lift=lift)
    assert path.control.shape == (8, 2)
    # The lifting points stand ``lift`` bridge lengths above the start.
    length = float(np.hypot(*(path.control[-1] - path.control[0])))
    np.testing.assert_allclose(path.control[1:4, 1] - path.control[0, 1], lift * length, rtol=1e-12)
    b, r, c = path.blend, path.radius, path.theta_c0
    rate = (2 * math.pi - c) / (1 - b)
    cycloid = [
        path.landing + r * np.array([c - math.sin(c) - 2 * math.pi, 1 - math.cos(c)]),
        r * rate * np.array([1 - math.cos(c), math.sin(c)]),
        r * rate**2 * np.array([math.sin(c), math.cos(c)]),
        r * rate**3 * np.array([math.cos(c), -math.sin(c)]),
    ]
    np.testing.assert_allclose(path.control[-1], cycloid[0], atol=1e-15)
    for order in (1, 2, 3):
        bridge = _bezier_derivative(path.control, order) / b**order  # d/ds = d/du / blend
        np.testing.assert_allclose(bridge, cycloid[order], rtol=1e-9, atol=1e-9 * np.abs(cycloid[order]).max())
    # The toe lifts off vertically, and the bridge never dips below its start by more than the
    # cycloid's own start does.
    np.testing.assert_allclose(path.control[1, 0], path.control[0, 0])
    z = path.ankle(np.linspace(0.0, b, 2001))[:, 1]
    assert z.min() >= min(path.control[0, 1], cycloid[0][1]) - 1e-12


def test_theta_c0_derivation_solves_corrected_eq5() -> None:
    r = 0.085
    for distance in (0.05, 0.15, 0.26):
        tc0 = derive_theta_c0(r, distance)
        assert math.pi <= tc0 < 2 * math.pi
        assert r * (2 * math.pi - tc0 + math.sin(tc0)) == pytest.approx(distance, abs=1e-12)
    assert derive_theta_c0(r, math.pi * r + 0.01) == math.pi


def test_theta_c0_that_leaves_no_bridge_is_refused() -> None:
    with pytest.raises(InfeasiblePlan) as err:
        SwingPath.between(np.array([0.0, 0.0]), np.array([0.25, -0.2]), LEG, FOOT, TIMING)
    assert err.value.field == "foot.theta_c0"
    assert "leaving no room for the Bezier bridge" in err.value.reason
    # Deriving it instead plans that swing.
    derived = FootParameters(theta_c0=None)
    path = SwingPath.between(np.array([0.0, 0.0]), np.array([0.25, -0.2]), LEG, derived, TIMING)
    assert path.theta_c0 > math.pi


RIGID = FootParameters(theta_a=0.0, theta_b=0.5, rigid=True)


def test_a_rigid_foot_rolls_as_one_body_about_its_toe_tip() -> None:
    tau = np.linspace(0.0, TIMING.t2, 1501)
    ankle, sole, toe = lift_off(tau, LEG, RIGID, TIMING)
    np.testing.assert_array_equal(sole, toe)  # no toe joint: both links turn together
    pts = foot_points(ankle, sole, toe, LEG)
    np.testing.assert_allclose(pts[:, 2], np.tile([LEG.foot, 0.0], (tau.size, 1)), atol=1e-15)
    # The ankle stays one foot length from T, on the line through the foot's pitch.
    np.testing.assert_allclose(np.linalg.norm(ankle - [LEG.foot, 0.0], axis=1), LEG.foot, atol=1e-15)
    assert (sole[0], sole[-1]) == pytest.approx((0.0, RIGID.theta_b))
    assert np.all(np.diff(sole) >= 0.0)  # the heel only rises
    h = 1e-4
    for t in (h, TIMING.t2 - h):
        a = lift_off(np.array([t - h, t + h]), LEG, RIGID, TIMING)[0]
        assert np.linalg.norm(a[1] - a[0]) / (2 * h) < 1e-5, t


def test_a_rigid_foot_cannot_turn_about_its_sole_point() -> None:
    from stairs.exceptions import RequestError

    with pytest.raises(RequestError) as err:
        FootParameters(theta_a=0.3, rigid=True)
    assert str(err.value) == "foot.theta_a: a rigid foot (no toe joint) cannot turn about S: must be 0, got 0.3"


def test_a_flatter_landing_keeps_the_bridge_its_own_travel() -> None:
    """A rigid foot landing flatter than it lifted off puts its landing ankle further back: the
    bridge is measured on the ankle's own travel, not on the feet's distance (a first version
    let the cycloid start behind the lift-off end)."""
    from dataclasses import replace

    from stairs.exceptions import InfeasiblePlan

    held = FootParameters(theta_a=0.0, theta_b=0.6, rigid=True, theta_l=0.1, heel_hold=0.2, theta_c0=None)
    start, end = np.array([0.0, 0.0]), np.array([0.29, -0.17])
    lifted = lift_off(np.array([TIMING.t2]), LEG, held, TIMING)[0][0]
    landed = lift_off(np.array([TIMING.t2]), LEG, held.landing(), TIMING)[0][0]
    assert landed[0] < lifted[0]  # the flatter foot's ankle sits further back on its toe
    path = SwingPath.between(start, end, LEG, held, TIMING)
    p0, cycloid_start = path.control[0], path.control[-1]
    np.testing.assert_allclose(p0, start + lifted, atol=1e-15)
    np.testing.assert_allclose(path.landing, end + landed, atol=1e-15)
    # The derived cycloid leaves the bridge the lift-off's own travel, ahead of its start.
    assert cycloid_start[0] - p0[0] == pytest.approx(lifted[0], abs=1e-9)
    # A cycloid that covers the ankle's travel but not the feet's distance leaves no bridge.
    travel = float(path.landing[0] - p0[0])
    r = path.radius
    grid = np.linspace(math.pi, 2 * math.pi, 20001)
    covers = r * (2 * math.pi - grid + np.sin(grid))  # decreasing in theta_c0
    c0 = float(np.interp(travel + 0.5 * (lifted[0] - landed[0]), covers[::-1], grid[::-1]))
    assert r * (2 * math.pi - c0 + math.sin(c0)) > travel
    with pytest.raises(InfeasiblePlan):
        SwingPath.between(start, end, LEG, replace(held, theta_c0=c0), TIMING, radius=r)
