"""The contact forces that make a planned motion: a small QP per sample, friction pyramids."""

from __future__ import annotations

import functools
import threading
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["ContactQP", "ForceSplit"]

# [1/N^2] against the missing wrench's 1 [1/N^2, 1/(N m)^2]: spread the forces, never at the
# wrench's cost (at 1e-6 a feasible wrench is left short by 1e-7 of its size).
_FORCE_WEIGHT = 1e-10


@dataclass(frozen=True)
class ForceSplit:
    """One sample's answer.

    Attributes:
        forces: (m, 3) force [N] at each contact point, world axes.
        missing: (6,) the part of the asked wrench no forces inside the pyramids give (outside
            help; zeros when feasible): force [N], and moment [N m] about ``centre``.
        centre: (3,) the contact points' centroid [m], which ``missing``'s moment is about.
    """

    forces: np.ndarray
    missing: np.ndarray
    centre: np.ndarray


@dataclass(frozen=True)
class ContactQP:
    """``min |missing|^2 + 1e-10 |f|^2`` subject to ``sum f_i = F``, ``sum (p_i - c) x f_i = N_c``
    (less the missing wrench; moments about the points' centroid ``c``, so that a missing force
    does not weigh as a moment by its distance from the world origin) and each ``f_i`` in its
    friction pyramid ``|f_x|, |f_y| <= mu f_z`` on a
    horizontal tread (an inner bound of the cone by a factor up to sqrt 2 on the diagonals).

    CasADi's ``conic`` with DAQP, one solver per number of points (DAQP is exact for these dense
    problems of at most 54 variables; about 0.2-0.5 ms a sample here).
    """

    friction: float
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False, compare=False)

    def split(self, points: np.ndarray, wrench: np.ndarray) -> ForceSplit:
        """Forces at ``points`` (m, 3) [m] (world) making ``wrench`` (6,) [N, N m about the world origin]."""
        m = points.shape[0]
        if m == 0:
            return ForceSplit(np.zeros((0, 3)), np.asarray(wrench, dtype=float).copy(), np.zeros(3))
        centre = points.mean(axis=0)
        wrench = np.concatenate([wrench[:3], wrench[3:] - np.cross(centre, wrench[:3])])  # moment about c
        n = 3 * m + 6
        a = np.zeros((6 + 4 * m, n))
        for i, (px, py, pz) in enumerate(points - centre):
            a[0:3, 3 * i : 3 * i + 3] = np.eye(3)
            a[3:6, 3 * i : 3 * i + 3] = [[0.0, -pz, py], [pz, 0.0, -px], [-py, px, 0.0]]
            mu = self.friction
            a[6 + 4 * i : 10 + 4 * i, 3 * i : 3 * i + 3] = [[1, 0, mu], [-1, 0, mu], [0, 1, mu], [0, -1, mu]]
        a[0:6, 3 * m :] = np.eye(6)
        h = np.eye(n)
        h[: 3 * m, : 3 * m] *= _FORCE_WEIGHT
        lba = np.concatenate([wrench, np.zeros(4 * m)])
        uba = np.concatenate([wrench, np.full(4 * m, np.inf)])
        with self._lock:  # a CasADi function's memory is not for two threads at once
            solver = _solver(m)
            answer = solver(h=h, a=a, g=np.zeros(n), lba=lba, uba=uba, lbx=-np.inf, ubx=np.inf)
            solved = bool(solver.stats().get("success", False))
        if not solved:  # numerically lost (its slacks keep it feasible): nothing is taken as held
            return ForceSplit(np.zeros((m, 3)), wrench.copy(), centre)
        x = np.asarray(answer["x"]).ravel()
        return ForceSplit(x[: 3 * m].reshape(m, 3), x[3 * m :], centre)


@functools.cache
def _solver(points: int) -> Any:
    import casadi as ca

    n = 3 * points + 6
    dense = ca.Sparsity.dense
    return ca.conic("contacts", "daqp", {"h": dense(n, n), "a": dense(6 + 4 * points, n)}, {"error_on_fail": False})
