"""Balance for the full body: move the hip so that the multibody ZMP stays inside the feet."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from stairs.planning.full_model import GRAVITY

__all__ = ["BALANCE_MARGIN", "BALANCE_MODES", "BalanceReport", "balance_hip"]

BALANCE_MODES = ("lipm", "multibody")
"""``lipm``: the paper's one-mass plan as it is; ``multibody``: its hip x corrected until the
full model's ZMP is :data:`BALANCE_MARGIN` inside the support polygon at every sample."""

BALANCE_MARGIN = 0.01
"""Least distance [m] of the multibody ZMP inside the support polygon that ``multibody`` asks."""

MAX_ITERATIONS = 10
_QP_MARGIN = 0.0015  # [m] asked beyond BALANCE_MARGIN of each linearised step
_KNOT_S = 0.04  # [s] between the knots of the cubic B-spline of the hip shift
_ROW_S = 0.02  # [s] between the samples the QP constrains besides those near their bounds
_SHIFT_ACCELERATION_WEIGHT = 0.1**2  # [s^4]: smoothness against size of each shift


@dataclass(frozen=True)
class BalanceReport:
    """How the multibody balance went.

    Attributes:
        iterations: QP steps taken (0: the plan was balanced as it was).
        margin: least distance [m] of the multibody ZMP inside the support at the end.
        residual: how far [m] the margin falls short of :data:`BALANCE_MARGIN` (0: met).
        shift: largest change of the hip x [m] from the one-mass plan.
    """

    iterations: int
    margin: float
    residual: float
    shift: float


Evaluate = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
"""Hip x (n,) [m] -> (multibody ZMP x (n,) [m], CoM height above the ground plane (n,) [m])."""

Reach = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
"""Hip x (n,) [m] -> (slope (2, n), room (2, n) [m]): each leg stays in reach while
``slope * dx <= room`` (its hip-ankle distance, linearised, under the longest allowed)."""


def balance_hip(
    t: np.ndarray, hip_x: np.ndarray, evaluate: Evaluate, reach: Reach, support: tuple[np.ndarray, np.ndarray],
    zmp: np.ndarray, height: np.ndarray,
) -> tuple[np.ndarray, BalanceReport]:  # fmt: skip
    """The hip x (n,) [m] whose multibody ZMP stays :data:`BALANCE_MARGIN` inside ``support``
    (lo, hi (n,) [m]), from the one-mass plan's ``hip_x`` and its ZMP ``zmp`` and CoM height.

    A dynamics filter: each step solves a QP (CasADi, DAQP) for a shift of the hip, a C2 cubic
    B-spline in time at rest at both ends, under the cart-table model of how a shift moves the
    ZMP (``dp = dx - h / g d2x/dt2``, the whole body moving with the hip), with the margin as
    constraints and the legs' reach (linearised) too (where the margin's bounds cross, the ZMP
    is aimed at their middle); then the full
    model is evaluated again on the shifted hip, which corrects the model's error (legs that
    do not move with the hip, angular momentum), until the margin holds or the steps run out.
    The caller refuses the plan when ``residual`` > 0.
    """
    lo, hi = support
    x = hip_x.copy()
    basis = _Basis(t)
    iterations = 0
    for iterations in range(MAX_ITERATIONS + 1):
        margin = np.minimum(zmp - lo, hi - zmp)
        if float(margin.min()) >= BALANCE_MARGIN or iterations == MAX_ITERATIONS:
            break
        x = x + basis.solve(zmp, lo, hi, height, *reach(x))
        zmp, height = evaluate(x)
    worst = float(np.minimum(zmp - lo, hi - zmp).min())
    report = BalanceReport(iterations, worst, max(0.0, BALANCE_MARGIN - worst), float(np.abs(x - hip_x).max()))
    return x, report


class _Basis:
    """A uniform cubic B-spline over the plan's time, and the QP of one balance step."""

    def __init__(self, t: np.ndarray) -> None:
        self.t = t
        span = float(t[-1] - t[0])
        self.h = span / max(1, round(span / _KNOT_S))
        self.count = round(span / self.h) + 3
        step = max(1, round(_ROW_S / float(t[1] - t[0]))) if t.size > 1 else 1
        self.every = np.unique(np.r_[np.arange(0, t.size, step), t.size - 1])
        self.full_value, self.full_acceleration = self.matrices(t)

    def matrices(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Values and second derivatives (m, count) of every basis function at ``times``."""
        u = (times - self.t[0]) / self.h
        j = np.clip(np.floor(u).astype(int), 0, self.count - 4)
        s = u - j
        value = np.zeros((times.size, self.count))
        acc = np.zeros((times.size, self.count))
        weights = [(1 - s) ** 3 / 6, (3 * s**3 - 6 * s**2 + 4) / 6, (-3 * s**3 + 3 * s**2 + 3 * s + 1) / 6, s**3 / 6]
        second = [1 - s, 3 * s - 2, 1 - 3 * s, s]
        rows = np.arange(times.size)
        for k in range(4):
            value[rows, j + k] = weights[k]
            acc[rows, j + k] = second[k] / self.h**2
        return value, acc

    def solve(
        self, zmp: np.ndarray, lo: np.ndarray, hi: np.ndarray, height: np.ndarray, slope: np.ndarray, room: np.ndarray
    ) -> np.ndarray:
        """The hip shift (n,) [m] of one step."""
        import casadi as ca

        want = BALANCE_MARGIN + _QP_MARGIN
        # Every few samples, and every sample near or under the margin (a contact change can
        # make one sample the worst).
        near = np.flatnonzero(np.minimum(zmp - lo, hi - zmp) < want)
        r = np.union1d(self.every, near)
        self.value, self.acceleration = self.full_value[r], self.full_acceleration[r]
        m, k = r.size, self.count
        # dp = B c - h/g B'' c at the constrained samples; slacks s >= 0 soften both sides.
        response = self.value - (height[r] / GRAVITY)[:, None] * self.acceleration
        ends = self._ends()
        # Each leg's reach where it has under 2 cm of room (elsewhere a step cannot use it up).
        tight = [r[room[leg, r] < 0.02] for leg in (0, 1)]
        legs = [slope[leg, rows_][:, None] * self.full_value[rows_] for leg, rows_ in enumerate(tight)]
        a = np.vstack([response, *legs, ends])
        lower = np.r_[lo[r] + want - zmp[r], np.full(tight[0].size + tight[1].size, -np.inf), np.zeros(ends.shape[0])]
        upper = np.r_[hi[r] - want - zmp[r], room[0, tight[0]], room[1, tight[1]], np.zeros(ends.shape[0])]
        # Where the margin cannot be met at all (the bounds cross), aim at the middle.
        crossed = lower[:m] > upper[:m]
        lower[:m][crossed] = upper[:m][crossed] = 0.5 * (lower[:m][crossed] + upper[:m][crossed])
        hess = self.value.T @ self.value + _SHIFT_ACCELERATION_WEIGHT * self.acceleration.T @ self.acceleration
        hess += 1e-9 * np.eye(k)
        rows, cols = np.nonzero(a)
        a_dm = ca.DM.triplet(rows.tolist(), cols.tolist(), a[rows, cols], a.shape[0], k)
        h_dm = ca.DM(hess)
        # DAQP (a dual active-set method): 1 s a step here where OSQP and HiGHS took 5-20 s.
        solver = ca.conic("balance", "daqp", {"h": h_dm.sparsity(), "a": a_dm.sparsity()}, {"error_on_fail": False})
        out = solver(h=h_dm, g=np.zeros(k), a=a_dm, lba=lower, uba=upper)
        coefficients = np.asarray(out["x"]).ravel()
        return np.asarray(self.full_value @ coefficients)

    def _ends(self) -> np.ndarray:
        """Rows that hold the shift's velocity and acceleration at zero at both ends."""
        first = np.zeros((2, self.count))
        first[0, :3] = (-0.5 / self.h, 0.0, 0.5 / self.h)
        first[1, :3] = (1 / self.h**2, -2 / self.h**2, 1 / self.h**2)
        last = np.zeros((2, self.count))
        last[0, -3:] = (-0.5 / self.h, 0.0, 0.5 / self.h)
        last[1, -3:] = (1 / self.h**2, -2 / self.h**2, 1 / self.h**2)
        return np.vstack([first, last])
