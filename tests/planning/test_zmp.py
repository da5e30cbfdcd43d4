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


def test_rest_to_rest_starts_and_ends_at_rest() -> None:
    seg = PendulumSegment.rest_to_rest(0.15, 0.44, 0.82, 3.0)
    np.testing.assert_allclose(seg.velocity(np.array([0.0, 3.0])), [0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(seg.position(np.array([0.0, 3.0])), [0.15, 0.44], atol=1e-12)
    # CoG ahead of the ZMP at the start (it accelerates forward), behind at the end.
    delta = seg.zmp_offset
    assert delta > 0.0
    assert seg.zmp(np.array([3.0]))[0] == pytest.approx(0.44 + delta, abs=1e-12)
    assert np.all(np.diff(seg.position(T)) >= 0.0)
