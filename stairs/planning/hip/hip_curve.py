"""Base class of the hip-height curves: z as a function of x between two hip positions."""

from __future__ import annotations

import abc
import math

import numpy as np

from stairs.exceptions import InfeasiblePlan

__all__ = ["HipCurve"]


class HipCurve(abc.ABC):
    """Hip height z(x) from ``start`` to ``end``, descending and moving forward.

    Subclasses solve their curve parameters when built, so an impossible curve fails at
    construction with the reason, never halfway through sampling.

    Attributes:
        name: the strategy name used in requests.
        start: (x_i, z_i) in [m].
        end: (x_f, z_f) in [m].
    """

    name: str = ""

    def __init__(self, start: tuple[float, float], end: tuple[float, float]) -> None:
        self.start = (float(start[0]), float(start[1]))
        self.end = (float(end[0]), float(end[1]))
        dx, dz = self.dx, self.dz
        if not (math.isfinite(dx) and math.isfinite(dz)) or dx <= 0.0 or dz <= 0.0:
            raise InfeasiblePlan(
                "strategies",
                f"{self.name}: the hip must move forward and down, got dx = {dx} m, dz = {dz} m",
            )

    @property
    def dx(self) -> float:
        """Forward travel x_f - x_i, in [m]."""
        return self.end[0] - self.start[0]

    @property
    def dz(self) -> float:
        """Descent z_i - z_f, in [m] (positive)."""
        return self.start[1] - self.end[1]

    @abc.abstractmethod
    def height(self, x: np.ndarray) -> np.ndarray:
        """Hip z [m] at hip x [m] (x within [x_i, x_f])."""

    @abc.abstractmethod
    def slope(self, x: np.ndarray) -> np.ndarray:
        """dz/dx at hip x [m] (dimensionless)."""

    @property
    @abc.abstractmethod
    def parameters(self) -> dict[str, float]:
        """The solved curve parameters (radius in [m], angles in [rad])."""

    def _clip(self, x: np.ndarray) -> np.ndarray:
        # Sampling the end points may overshoot by rounding; the curve is defined on [x_i, x_f].
        return np.clip(np.asarray(x, dtype=float), self.start[0], self.end[0])
