"""Hip curves: end points, end tangents, and the CasADi solutions of their equations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from stairs.exceptions import InfeasiblePlan
from stairs.planning.hip import STRATEGIES, Brachistochrone, CircularArc, VirtualSlope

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


def test_brachistochrone_refuses_steep_stairs() -> None:
    with pytest.raises(InfeasiblePlan) as err:
        Brachistochrone((0.0, 1.0), (0.25, 0.8))
    assert err.value.field == "stairs"
    assert "dx/dz = 1.2500 < pi/2 = 1.5708" in err.value.reason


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
