"""ZMP cubic and linear inverted pendulum: the ZMP equation and the boundary conditions."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stairs.planning.zmp import GRAVITY, PendulumSegment

T = np.linspace(0.0, 3.0, 3001)


@settings(max_examples=50, deadline=None)
@given(
    st.floats(-0.1, 0.1), st.floats(0.1, 0.6), st.floats(-0.05, 0.05), st.floats(-0.05, 0.05),
    st.floats(0.3, 1.2), st.floats(0.5, 4.0),
)  # fmt: skip
def test_zmp_equation_and_boundary_conditions(
    x0: float, travel: float, e0: float, e1: float, z: float, duration: float
) -> None:
    seg = PendulumSegment.solve((x0 + e0, x0 + travel + e1), (x0, x0 + travel), z, duration)
    t = np.linspace(0.0, duration, 2001)
    # p = x - (z/g) x'' with the closed-form acceleration
    np.testing.assert_allclose(seg.zmp(t), seg.position(t) - z / GRAVITY * seg.acceleration(t), atol=1e-9)
    ends = np.array([0.0, duration])
    np.testing.assert_allclose(seg.zmp(ends), [x0 + e0, x0 + travel + e1], atol=1e-12)
    np.testing.assert_allclose(seg.position(ends), [x0, x0 + travel], atol=1e-12)
    a1, a2, a3 = seg.coefficients[1:]
    np.testing.assert_allclose([a1, a1 + 2 * a2 * duration + 3 * a3 * duration**2], [0.0, 0.0], atol=1e-12)


def test_closed_form_derivatives_agree_with_finite_differences() -> None:
    seg = PendulumSegment.solve((0.14, 0.45), (0.15, 0.44), 0.8, 3.0)
    h = T[1] - T[0]
    np.testing.assert_allclose(np.gradient(seg.position(T), h)[1:-1], seg.velocity(T)[1:-1], atol=1e-6)
    np.testing.assert_allclose(np.gradient(seg.velocity(T), h)[1:-1], seg.acceleration(T)[1:-1], atol=1e-5)


@settings(max_examples=50, deadline=None)
@given(st.floats(-0.2, 0.2), st.floats(0.05, 0.6), st.floats(0.3, 1.2), st.floats(0.5, 4.0))
def test_rest_to_rest_joins_rest_with_continuous_acceleration(x0: float, travel: float, z: float, t: float) -> None:
    seg = PendulumSegment.rest_to_rest(x0, x0 + travel, z, t)
    ends = np.array([0.0, t])
    np.testing.assert_allclose(seg.position(ends), [x0, x0 + travel], atol=1e-9)
    # At rest before and after: no velocity, acceleration or jerk at either end, and the ZMP
    # under the CoG there at rest too (so neither the hip nor the ZMP jumps at a knot).
    for derivative in (seg.velocity, seg.acceleration, seg.jerk):
        np.testing.assert_allclose(derivative(ends), 0.0, atol=1e-9 * max(1.0, 1.0 / t**3))
    np.testing.assert_allclose(seg.zmp(ends), [x0, x0 + travel], atol=1e-9)
    assert seg.zmp_offset == pytest.approx(0.0, abs=1e-9)
    grid = np.linspace(0.0, t, 2001)
    np.testing.assert_allclose(seg.zmp(grid), seg.position(grid) - z / GRAVITY * seg.acceleration(grid), atol=1e-9)


def test_rest_to_rest_moves_forward_with_the_zmp_leading_and_trailing() -> None:
    seg = PendulumSegment.rest_to_rest(0.15, 0.44, 0.82, 3.0)
    assert np.all(np.diff(seg.position(T)) >= 0.0)
    # To set off, the ZMP first moves behind the CoG; to stop, ahead of it.
    assert seg.zmp(T).min() < 0.15 - 1e-3
    assert seg.zmp(T).max() > 0.44 + 1e-3
    h = T[1] - T[0]
    np.testing.assert_allclose(np.gradient(seg.acceleration(T), h)[1:-1], seg.jerk(T)[1:-1], atol=1e-5)
