"""One step of the multibody balance: a QP for a smooth shift of the hip's x."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from stairs.planning.full_model import GRAVITY

__all__ = ["HipShiftQP", "ShiftStep"]

KNOT_S = 0.1
"""[s] between the knots of the cubic B-spline of the hip shift. Finer knots let the shift
swing between the rows (its acceleration moves the ZMP): at 0.04 s the ZMP of a step fell
46 mm short between rows 10 ms apart, at 0.1 s 0.5 mm (measured on the paper robot's
default stairs), and the QP is 8x faster."""

_SHIFT_ACCELERATION_WEIGHT = 0.1**2  # [s^4]: smoothness against size of each shift
# [s^2]: the shift's speed costs too, so the hip does not run ahead and come back (paper robot,
# nine stair sets: the hip's largest retreat 1.5-9.8 cm without, 1.0-7.9 cm with; margins and
# times as before).
_SHIFT_VELOCITY_WEIGHT = 1.0
# Cost of each metre the margin rows fall short, linear and quadratic: large against the
# shift's own cost (mean square metres), so they fall short only where the hard rows leave no way.
_SHORT_LINEAR = 1e3
_SHORT_QUADRATIC = 1e6
_TIGHT_SHIFT = 0.02  # [m]: a limit is a row where a shift this large could use up its room
_LIMIT_S = 0.002  # [s] between the rows of a limit near its bound
_LIMIT_ROUNDS = 4  # QPs at most per step, each with the limit rows the one before passed
# [m] DAQP's primal tolerance, and how far a row may be passed before it counts as passed: at
# DAQP's default (1e-6) the rows it meets within 3e-7 counted as passed and each step ran all
# _LIMIT_ROUNDS QPs for the same answer (TALOS, default stairs: 10 QPs for 3 steps, now 6).
_SOLVER_TOLERANCE = 1e-9


@dataclass(frozen=True)
class ShiftStep:
    """What one QP gave.

    Attributes:
        shift: (n,) change of the hip x at every sample [m].
        short: most a margin row falls short of its bound [m] (0: the linearised step meets them all).
        index: a sample where it falls shortest. limit: the limit (1-based index of the caller's
            families) whose rows hold the step back, 0 for none (the support polygon is too
            narrow).
        status: the solver's return status.
    """

    shift: np.ndarray
    short: float
    index: int
    limit: int
    status: str


class HipShiftQP:
    """A uniform cubic B-spline shift of the hip x over the plan's times ``t`` [s], at rest at
    both ends (zero velocity and acceleration), and the QP that picks its coefficients.

    The QP (CasADi ``conic`` with DAQP, a dual active-set method: 0.04-0.3 s a step on 1 kHz
    plans, where OSQP and HiGHS took 5-20 s on an earlier, larger form) minimises the shift's mean square plus its
    velocity's and acceleration's (weighted) under the cart-table response of the ZMP to a shift of the whole
    body, ``dp = dx - h / g d2x/dt2``, at the rows given. The margin rows are soft (one slack,
    costed far above the shift) so that the QP always has an answer and says where and by how
    much the margin cannot be had; the limits (each leg's reach and joint angles, linearised
    by the caller) and the rest at the ends are hard; ``pinned``: the shift is zero at both
    ends too.
    """

    def __init__(self, t: np.ndarray, pinned: bool = False) -> None:
        if t.size < 2 or not t[-1] > t[0]:
            raise ValueError("a hip shift needs at least two sample times, increasing")
        self.t = t
        self.pinned = pinned
        span = float(t[-1] - t[0])
        self.h = span / max(1, round(span / KNOT_S))
        self.count = round(span / self.h) + 3

    def _local(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        u = (times - self.t[0]) / self.h
        j = np.clip(np.floor(u).astype(int), 0, self.count - 4)
        return j, u - j

    def velocities(self, times: np.ndarray) -> np.ndarray:
        """First derivatives [1/s] (m, count) of every basis function at ``times``."""
        j, s = self._local(times)
        out = np.zeros((times.size, self.count))
        first = [-((1 - s) ** 2) / 2, (3 * s**2 - 4 * s) / 2, (-3 * s**2 + 2 * s + 1) / 2, s**2 / 2]
        rows = np.arange(times.size)
        for k in range(4):
            out[rows, j + k] = first[k] / self.h
        return out

    def matrices(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Values and second derivatives [1/s^2] (m, count) of every basis function at ``times``."""
        j, s = self._local(times)
        value = np.zeros((times.size, self.count))
        acc = np.zeros((times.size, self.count))
        weights = _weights(s)
        second = [1 - s, 3 * s - 2, 1 - 3 * s, s]
        rows = np.arange(times.size)
        for k in range(4):
            value[rows, j + k] = weights[k]
            acc[rows, j + k] = second[k] / self.h**2
        return value, acc

    def shift(self, coefficients: np.ndarray, times: np.ndarray) -> np.ndarray:
        """The shift [m] at ``times`` (four basis functions a sample: no dense matrix)."""
        j, s = self._local(times)
        return np.asarray(sum(w * coefficients[j + k] for k, w in enumerate(_weights(s))))

    def solve(
        self,
        rows: np.ndarray,
        regular: np.ndarray,
        bounds: tuple[np.ndarray, np.ndarray],
        height: np.ndarray,
        slope: np.ndarray,
        room: np.ndarray,
    ) -> ShiftStep:
        """The step over samples ``rows`` (indices into ``t``): there ``lo <= dp <= hi``
        (``bounds``, (n,) [m], the ZMP's change asked) softly, each limit's ``slope * dx <=
        room`` (k, n) hard where its room is tight and wherever the step would pass it;
        ``regular`` (indices) are the samples the cost is taken over (evenly spaced but for the
        support's jumps, so that it does not depend on where the margin's rows cluster)."""
        lo, hi = bounds[0][rows], bounds[1][rows]
        value, acc = self.matrices(self.t[rows])
        response = value - (height[rows] / GRAVITY)[:, None] * acc
        room = np.maximum(room, 0.0)  # a limit met now may not be passed, nor need to be left
        # Rows on samples where a limit is near (at most _LIMIT_S apart): its room changes fast
        # there (a landing foot), and a shift between the margin rows could pass it ...
        every = max(1, round(_LIMIT_S / float(self.t[1] - self.t[0])))
        near = [np.flatnonzero(room[i] < _TIGHT_SHIFT * np.abs(slope[i])) for i in range(room.shape[0])]
        tight = [r[r % every == 0] for r in near]
        for _ in range(_LIMIT_ROUNDS):
            step = self._solve(rows, regular, lo, hi, response, slope, room, tight)
            if not np.isfinite(step.short):
                return step
            # ... and on every sample where the step passes one as linearised (a large step
            # reaches limits that were not near): those rows added, the QP solved again.
            passed = [np.flatnonzero(slope[i] * step.shift > room[i] + _SOLVER_TOLERANCE) for i in range(room.shape[0])]
            if not any(p.size for p in passed):
                break
            tight = [np.union1d(r, p) for r, p in zip(tight, passed, strict=True)]
        return step

    def _solve(
        self, rows: np.ndarray, regular: np.ndarray, lo: np.ndarray, hi: np.ndarray, response: np.ndarray,
        slope: np.ndarray, room: np.ndarray, tight: list[np.ndarray],
    ) -> ShiftStep:  # fmt: skip
        """One QP with margin rows ``rows`` and each limit's rows ``tight``."""
        import casadi as ca

        legs = [slope[i, r][:, None] * self.matrices(self.t[r])[0] for i, r in enumerate(tight)]
        m, k = rows.size, self.count
        ends = self._ends()
        one = np.ones((m, 1))
        # One slack for all margin rows (the most any falls short): a slack per row made the QP
        # 7x larger and DAQP stopped at its iteration limit.
        a = np.block([
            [response, one],
            [response, -one],
            *[[rows_, np.zeros((rows_.shape[0], 1))] for rows_ in legs],
            [ends, np.zeros((ends.shape[0], 1))],
        ])  # fmt: skip
        inf = np.inf
        limit_rows = sum(r.size for r in tight)
        lower = np.r_[lo, np.full(m, -inf), np.full(limit_rows, -inf), np.zeros(ends.shape[0])]
        upper = np.r_[np.full(m, inf), hi, *[room[i, r] for i, r in enumerate(tight)], np.zeros(ends.shape[0])]
        reg_value, reg_acc = self.matrices(self.t[regular])
        hess = np.zeros((k + 1, k + 1))
        reg_vel = self.velocities(self.t[regular])
        hess[:k, :k] = (
            reg_value.T @ reg_value
            + _SHIFT_VELOCITY_WEIGHT * reg_vel.T @ reg_vel
            + _SHIFT_ACCELERATION_WEIGHT * reg_acc.T @ reg_acc
        ) / regular.size
        hess[:k, :k] += 1e-9 * np.eye(k)
        hess[k, k] = _SHORT_QUADRATIC
        g = np.r_[np.zeros(k), _SHORT_LINEAR]
        r_, c_ = np.nonzero(a)
        a_dm = ca.DM.triplet(r_.tolist(), c_.tolist(), a[r_, c_], a.shape[0], k + 1)
        h_dm = ca.sparsify(ca.DM(hess))
        options: dict[str, Any] = {"error_on_fail": False, "daqp": {"primal_tol": _SOLVER_TOLERANCE}}
        solver = ca.conic("balance", "daqp", {"h": h_dm.sparsity(), "a": a_dm.sparsity()}, options)
        lbx = np.r_[np.full(k, -inf), 0.0]
        out = solver(h=h_dm, g=g, a=a_dm, lba=lower, uba=upper, lbx=lbx, ubx=np.full(k + 1, inf))
        stats = solver.stats()
        status = str(stats.get("return_status", ""))
        if not stats.get("success", False):
            # No shift at all meets the hard rows (room >= 0), so this is the solver's failure.
            return ShiftStep(np.zeros(self.t.size), np.inf, int(rows[0]), 0, status)
        solution = np.asarray(out["x"]).ravel()
        coefficients, slack = solution[:k], float(solution[k])
        # Where the margin falls shortest under this step's model.
        dp = response @ coefficients
        worst = int(np.argmax(np.maximum(lo - dp, dp - hi)))
        index = int(rows[worst])
        # The slack is one for all rows, so where it falls short says little: what holds it is
        # a limit when any of its rows is active (the one with most of them), else the support
        # polygon with the rest at the ends.
        active = [
            int(np.sum(slope[i, r] * self.shift(coefficients, self.t[r]) >= room[i, r] - 1e-6))
            for i, r in enumerate(tight)
        ]
        limit = 0 if slack <= 0.0 or max(active, default=0) == 0 else 1 + int(np.argmax(active))
        return ShiftStep(self.shift(coefficients, self.t), slack, index, limit, status)

    def _ends(self) -> np.ndarray:
        """Rows that hold the shift's velocity and acceleration at zero at both ends (and
        with ``pinned`` its value)."""
        first = np.zeros((2, self.count))
        first[0, :3] = (-0.5 / self.h, 0.0, 0.5 / self.h)
        first[1, :3] = (1 / self.h**2, -2 / self.h**2, 1 / self.h**2)
        last = np.zeros((2, self.count))
        last[0, -3:] = (-0.5 / self.h, 0.0, 0.5 / self.h)
        last[1, -3:] = (1 / self.h**2, -2 / self.h**2, 1 / self.h**2)
        rows = [first, last]
        if self.pinned:
            rows.append(self.matrices(self.t[[0, -1]])[0])
        return np.vstack(rows)


def _weights(s: np.ndarray) -> list[np.ndarray]:
    """The four uniform cubic B-spline weights at local parameters ``s`` in [0, 1)."""
    return [(1 - s) ** 3 / 6, (3 * s**3 - 6 * s**2 + 4) / 6, (-3 * s**3 + 3 * s**2 + 3 * s + 1) / 6, s**3 / 6]
