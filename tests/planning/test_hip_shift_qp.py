"""The hip shift's B-spline and its QP: derivatives, the margin rows, the rest at the ends."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.planning.full_model import GRAVITY
from stairs.planning.hip_shift_qp import HipShiftQP

T = np.arange(0.0, 3.0 + 1e-9, 0.001)


def _coefficients(qp: HipShiftQP) -> np.ndarray:
    return np.random.default_rng(7).normal(size=qp.count)


def _off_knots(qp: HipShiftQP) -> np.ndarray:
    inside = T[(T > 0.05) & (T < 2.95)]
    return inside[np.abs((inside / qp.h) - np.round(inside / qp.h)) > 0.1]  # C2 only at the knots


def test_the_basis_velocity_is_the_shifts_derivative_to_second_order() -> None:
    qp = HipShiftQP(T)
    c = _coefficients(qp)
    inside = _off_knots(qp)
    exact = qp.velocities(inside) @ c
    errors = []
    for d in (4e-3, 2e-3, 1e-3):
        fd = (qp.shift(c, inside + d) - qp.shift(c, inside - d)) / (2 * d)
        errors.append(float(np.max(np.abs(fd - exact))))
    assert errors[0] > 1e-9
    assert errors[1] < errors[0] / 3.5  # central differences: error ~ d^2 (the cubic's third derivative)
    assert errors[2] < errors[1] / 3.5


def test_the_basis_acceleration_is_the_shifts_second_derivative() -> None:
    # Within a knot interval the shift is a cubic: its central second difference is exact.
    qp = HipShiftQP(T)
    c = _coefficients(qp)
    inside = _off_knots(qp)
    d = 2e-3
    fd = (qp.shift(c, inside + d) - 2 * qp.shift(c, inside) + qp.shift(c, inside - d)) / d**2
    scale = float(np.max(np.abs(fd)))
    assert scale > 1.0
    np.testing.assert_allclose(qp.matrices(inside)[1] @ c, fd, atol=1e-6 * scale)


def _solve(qp: HipShiftQP, lo: np.ndarray, hi: np.ndarray, height: float) -> tuple[np.ndarray, float]:
    rows = np.arange(0, T.size, 20)
    n = T.size
    slope, room = np.zeros((1, n)), np.ones((1, n))
    step = qp.solve(rows, rows, (lo, hi), np.full(n, height), slope, room)
    return step.shift, step.short


def test_a_feasible_band_is_met_at_every_row_and_the_shift_rests_at_both_ends() -> None:
    qp = HipShiftQP(T)
    height = 0.8
    # A band that moves 1 cm/s: the shift follows it, yet starts and ends at rest.
    lo = 0.02 + 0.01 * T
    shift, short = _solve(qp, lo, lo + 0.02, height)
    assert short == 0.0
    rows = np.arange(0, T.size, 20)
    acc = np.gradient(np.gradient(shift, T), T)
    dp = (shift - height / GRAVITY * acc)[rows]
    # (the acceleration differenced at 1 ms: to 1e-5 m)
    assert float(np.min(dp - lo[rows])) >= -1e-5
    assert float(np.max(dp - lo[rows])) <= 0.02 + 1e-5
    v = np.gradient(shift, T, edge_order=2)
    assert float(np.max(v)) > 0.008  # it does move with the band ...
    assert abs(float(v[0])) < 5e-4  # ... from rest, to rest
    assert abs(float(v[-1])) < 5e-4


def test_a_band_no_shift_can_meet_is_short_by_half_its_inversion() -> None:
    qp = HipShiftQP(T)
    # lo above hi by 1 cm: the best any row can do is 5 mm short of each.
    _, short = _solve(qp, np.full(T.size, 0.03), np.full(T.size, 0.02), 0.0)
    assert short == pytest.approx(0.005, abs=1e-6)
