"""Closed-form 2-link leg inverse kinematics: the reference solver."""

from __future__ import annotations

import numpy as np

from stairs.ik.ik_solver import IKSolution, IKSolver
from stairs.robot.parameters import LegGeometry

__all__ = ["AnalyticIK"]


class AnalyticIK(IKSolver):
    """Law of cosines for the knee, then the thigh angle from the target direction.

    With ``u = x_A - x_H`` and ``v = z_H - z_A`` (downward positive), eq. 26-27 read
    ``u = l1 cos t1 + l2 cos(t1 + t2)``, ``v = l1 sin t1 + l2 sin(t1 + t2)``, so
    ``cos t2 = (u^2 + v^2 - l1^2 - l2^2) / (2 l1 l2)`` and
    ``t1 = atan2(v, u) - atan2(l2 sin t2, l1 + l2 cos t2)``. The human branch is t2 >= 0. The
    difference of the two atan2 spans (-2 pi, 2 pi), so t1 is brought into [-pi, pi) like every
    solver's: a thigh turning across atan2's cut (pointing back past horizontal, 1.96 rad
    there) would otherwise jump to -4.3 rad and back.
    """

    name = "analytic"

    def solve(self, targets: np.ndarray, leg: LegGeometry, leg_index: int) -> IKSolution:
        targets = self.as_targets(targets)
        distance = self.check_reach(targets, leg, leg_index)
        u = targets[:, 0]
        v = -targets[:, 1]
        cos_knee = (distance**2 - leg.thigh**2 - leg.shank**2) / (2.0 * leg.thigh * leg.shank)
        knee = np.arccos(np.clip(cos_knee, -1.0, 1.0))
        hip = self.wrap(np.arctan2(v, u) - np.arctan2(leg.shank * np.sin(knee), leg.thigh + leg.shank * np.cos(knee)))
        residual = np.linalg.norm(self.forward(hip, knee, leg) - targets, axis=-1)
        n = targets.shape[0]
        return IKSolution(hip, knee, residual, np.zeros(n, dtype=np.int64), np.ones(n, dtype=bool))
