"""Circular arc (paper eq. 13-15, z formula corrected): centre above the final hip point."""

from __future__ import annotations

import math

import numpy as np

from stairs.exceptions import InfeasiblePlan
from stairs.planning.hip.hip_curve import HipCurve

__all__ = ["CircularArc"]


class CircularArc(HipCurve):
    """Arc of radius R about ``(x_f, z_f + R)``, horizontal at the end.

    ``R sin(theta_H) = dx`` and ``R (1 - cos(theta_H)) = dz`` have the closed form
    ``theta_H = 2 atan(dz / dx)``; for a hip x the arc angle follows from
    ``x_f - R sin(theta_H - theta_b) = x``, also in closed form, so no solver is needed.
    """

    name = "circular"

    def __init__(self, start: tuple[float, float], end: tuple[float, float]) -> None:
        super().__init__(start, end)
        self.theta_h = 2.0 * math.atan(self.dz / self.dx)
        if self.dz > self.dx * (1.0 + 1e-12):
            raise InfeasiblePlan(
                "stairs",
                f"circular: the hip descends {self.dz:.4f} m over {self.dx:.4f} m; an arc horizontal at "
                "its end is a function of x only while the descent is at most the forward travel",
            )
        self.theta_h = min(self.theta_h, 0.5 * math.pi)  # dz == dx rounds just past it
        self.radius = self.dx / math.sin(self.theta_h)

    def height(self, x: np.ndarray) -> np.ndarray:
        u = self.end[0] - self._clip(x)
        return self.end[1] + self.radius - np.sqrt(np.maximum(self.radius**2 - u**2, 0.0))

    def slope(self, x: np.ndarray) -> np.ndarray:
        u = self.end[0] - self._clip(x)
        return -u / np.sqrt(self.radius**2 - u**2)

    def angle(self, x: np.ndarray) -> np.ndarray:
        """theta_b of eq. 14 at hip x, in [rad] (theta_H at x_i, 0 at x_f... measured as in the paper)."""
        u = self.end[0] - self._clip(x)
        return self.theta_h - np.arcsin(u / self.radius)

    @property
    def parameters(self) -> dict[str, float]:
        return {"R": self.radius, "theta_H": self.theta_h}
