"""Hip curves: end points, end tangents, and the CasADi solutions of their equations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from stairs.exceptions import InfeasiblePlan
from stairs.planning.hip import STRATEGIES, Brachistochrone, CircularArc, VirtualSlope
from stairs.planning.zmp import GRAVITY

travel = st.floats(0.05, 1.0)


@settings(max_examples=80, deadline=None)
@given(travel, travel, st.sampled_from(list(STRATEGIES.values())))
def test_curves_pass_through_their_end_points(dx: float, dz: float, cls: type) -> None:
    assume(dx / dz >= 0.5 * math.pi + 1e-6 or cls is not Brachistochrone)
    assume(dz <= dx or cls is not CircularArc)
    curve = cls((0.3, 0.8), (0.3 + dx, 0.8 - dz))
    z = curve.height(np.array([0.3, 0.3 + dx]))
    np.testing.assert_allclose(z, [0.8, 0.8 - dz], atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(travel, st.floats(1.0, 6.0))
def test_brachistochrone_solves_its_equations_and_ends_horizontal(dz: float, ratio: float) -> None:
    ratio = max(ratio, 0.5 * math.pi + 1e-3)
    dx = ratio * dz
    curve = Brachistochrone((0.0, 1.0), (dx, 1.0 - dz))
    r, th = curve.radius, curve.theta_h
    assert r * (math.pi - th + math.sin(th)) == pytest.approx(dx, abs=1e-10)
    assert r * (1 + math.cos(th)) == pytest.approx(dz, abs=1e-10)
    assert curve.slope(np.array([dx]))[0] == pytest.approx(0.0, abs=1e-9)
    # Each theta_b solves x_b = x_f - R (pi - theta_b + sin theta_b).
    x = np.linspace(0.0, dx, 301)
    tb = curve.angle(x)
    np.testing.assert_allclose(dx - r * (math.pi - tb + np.sin(tb)), x, atol=1e-10)


def test_brachistochrone_matches_its_parametric_form() -> None:
    # Independent of the solver: sample the parameter, then ask the curve for z at those x.
    curve = Brachistochrone((0.15, 0.82), (0.44, 0.65))
    tb = np.linspace(curve.theta_h, math.pi, 500)
    xb = 0.44 - curve.radius * (math.pi - tb + np.sin(tb))
    zb = 0.65 + curve.radius * (1 + np.cos(tb))
    np.testing.assert_allclose(curve.height(xb), zb, atol=1e-10)
    # It lies below the chord: the fast-descent property the paper relies on.
    line = VirtualSlope((0.15, 0.82), (0.44, 0.65))
    assert np.all(curve.height(xb[1:-1]) < line.height(xb[1:-1]))


def _fastest_descent(dx: float, dz: float, nodes: int = 120) -> tuple[np.ndarray, np.ndarray, float]:
    """The curve of least descent time from rest at (0, 0) to (dx, -dz), by direct numerical
    minimisation (CasADi/IPOPT over the heights at evenly spaced x): x, z [m] and the time [s]."""
    import casadi as ca

    x = np.linspace(0.0, dx, nodes + 1)
    z_inner = ca.SX.sym("z", nodes - 1)
    z = ca.vertcat(0.0, z_inner, -dz)
    speed = ca.sqrt(2 * GRAVITY * ca.fmax(-z, 0.0) + 1e-12)
    length = ca.sqrt((x[1] - x[0]) ** 2 + (z[1:] - z[:-1]) ** 2)
    time = ca.sum1(2 * length / (speed[1:] + speed[:-1]))
    solver = ca.nlpsol("descent", "ipopt", {"x": z_inner, "f": time}, {"ipopt.print_level": 0, "print_time": False,
                                                                           "ipopt.sb": "yes"})  # fmt: skip
    guess = -dz * np.sqrt(x[1:-1] / dx)
    sol = solver(x0=guess, ubx=0.0)
    return x, np.concatenate([[0.0], np.asarray(sol["x"]).ravel(), [-dz]]), float(sol["f"])


@pytest.mark.parametrize(("dx", "dz"), [(0.25, 0.20), (0.26, 0.19), (0.22, 0.22)])
def test_the_steep_brachistochrone_is_the_fastest_descent_between_its_points(dx: float, dz: float) -> None:
    """dx/dz < pi/2: the cycloid from its cusp, ending before its lowest point, against an
    independent numerical minimisation of the descent time from rest."""
    curve = Brachistochrone((0.0, 0.0), (dx, -dz))
    assert curve.steep
    assert 0.0 < curve.theta_end < math.pi
    x, z_best, t_best = _fastest_descent(dx, dz)
    t_cycloid = curve.theta_end * math.sqrt(curve.radius / GRAVITY)
    assert t_cycloid == pytest.approx(t_best, rel=5e-3)
    np.testing.assert_allclose(curve.height(x), z_best, atol=3e-3)
    # Faster than the other strategies' curves between the same points (time by the same sum).
    for other in (VirtualSlope((0.0, 0.0), (dx, -dz)),):
        zo = other.height(x)
        v = np.sqrt(2 * GRAVITY * np.maximum(-zo, 0.0))
        t_other = float(np.sum(2 * np.hypot(np.diff(x), np.diff(zo)) / (v[1:] + v[:-1])))
        assert t_cycloid < t_other


def test_the_two_brachistochrones_meet_at_the_ratio_pi_over_two() -> None:
    dz = 0.2
    x = np.linspace(0.0, 0.5 * math.pi * dz, 50)
    steep = Brachistochrone((0.0, 0.0), (0.5 * math.pi * dz * (1 - 1e-7), -dz))
    paper = Brachistochrone((0.0, 0.0), (0.5 * math.pi * dz * (1 + 1e-7), -dz))
    assert steep.steep
    assert not paper.steep
    np.testing.assert_allclose(steep.height(x), paper.height(x), atol=1e-5)
    # theta_b is the angle from the cusp on both branches: they agree too.
    np.testing.assert_allclose(steep.angle(x[1:]), paper.angle(x[1:]), atol=2e-2)
    assert steep.theta_end == pytest.approx(math.pi, abs=1e-2)


def test_circular_arc_equations_and_end_tangent() -> None:
    arc = CircularArc((0.0, 0.9), (0.29, 0.73))
    assert arc.radius * math.sin(arc.theta_h) == pytest.approx(0.29)
    assert arc.radius * (1 - math.cos(arc.theta_h)) == pytest.approx(0.17)
    assert arc.theta_h == pytest.approx(2 * math.atan(0.17 / 0.29))
    assert arc.slope(np.array([0.29]))[0] == pytest.approx(0.0)
    # Every point is at distance R from the centre above the final point.
    x = np.linspace(0, 0.29, 50)
    np.testing.assert_allclose(np.hypot(x - 0.29, arc.height(x) - (0.73 + arc.radius)), arc.radius, atol=1e-12)


def test_virtual_slope_is_the_line() -> None:
    line = VirtualSlope((0.1, 0.9), (0.4, 0.7))
    np.testing.assert_allclose(line.height(np.array([0.25])), [0.8])
    assert line.k == pytest.approx(-2 / 3)


def test_curve_must_descend_forward() -> None:
    with pytest.raises(InfeasiblePlan, match="must move forward and down"):
        VirtualSlope((0.0, 0.8), (0.0, 0.7))
