"""Virtual slope (paper eq. 16-17): the straight line between the hip end points."""

from __future__ import annotations

import numpy as np

from stairs.planning.hip.hip_curve import HipCurve

__all__ = ["VirtualSlope"]


class VirtualSlope(HipCurve):
    """``z = z_i + k (x - x_i)`` with ``k = (z_f - z_i) / (x_f - x_i)``."""

    name = "virtual_slope"

    @property
    def k(self) -> float:
        """The virtual slope dz/dx (negative going down)."""
        return -self.dz / self.dx

    def height(self, x: np.ndarray) -> np.ndarray:
        return self.start[1] + self.k * (self._clip(x) - self.start[0])

    def slope(self, x: np.ndarray) -> np.ndarray:
        return np.full(np.shape(x), self.k)

    @property
    def parameters(self) -> dict[str, float]:
        return {"k": self.k}
