"""Stair geometry: a top landing, ``steps`` rises of equal height and tread, a bottom floor."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from stairs.exceptions import RequestError

__all__ = ["LANDING_MARGIN", "TOE_SETBACK", "Stairs"]

TOE_SETBACK = 0.01
"""[m] distance from the toe tip of a flat foot to the nosing of the tread it stands on."""

LANDING_MARGIN = 0.5
"""[m] length of landing drawn behind the start ankle and of floor drawn past the last foot."""


@dataclass(frozen=True)
class Stairs:
    """A straight staircase descending in +x.

    Tread ``k`` (0 = top landing, ``steps`` = bottom floor) is at height ``-k * rise``. A flat
    foot on tread ``k`` has its ankle at ``(k * tread, -k * rise)`` and its toe tip
    :data:`TOE_SETBACK` behind the nosing; the start ankle on the landing is the origin.

    Attributes:
        rise: height of one step, in [m].
        tread: depth of one step, in [m].
        steps: number of rises between the landing and the floor.
        foot: ankle to toe tip of the longer foot, in [m].
        heel: how far the foot reaches behind its ankle, in [m] (0 for the paper's foot, whose
            ankle is its rear end; a real foot's heel must clear the riser behind it).
    """

    rise: float
    tread: float
    steps: int
    foot: float
    heel: float = 0.0

    def __post_init__(self) -> None:
        for name in ("rise", "tread"):
            value = getattr(self, name)
            if not math.isfinite(value) or value <= 0.0:
                raise RequestError(f"stairs.{name}", f"must be a positive finite length in m, got {value!r}")
        if self.steps < 1:
            raise RequestError("stairs.steps", f"must be at least 1, got {self.steps}")
        if self.tread < self.foot + self.heel + TOE_SETBACK:
            heel = f" and its heel ({self.heel:.4f} m)" if self.heel > 0.0 else ""
            raise RequestError(
                "stairs.tread",
                f"{self.tread:.4f} m is shorter than the foot ({self.foot:.4f} m){heel} plus the toe "
                f"setback ({TOE_SETBACK} m): the foot does not fit on a tread",
            )

    def ankle(self, k: int) -> np.ndarray:
        """Flat-foot ankle position on tread ``k``, [x, z] in [m]."""
        return np.array([k * self.tread, -k * self.rise])

    def nosing(self, k: int) -> float:
        """x [m] of the front edge of tread ``k`` (where it drops to tread k + 1)."""
        return k * self.tread + self.foot + TOE_SETBACK

    def profile(self) -> np.ndarray:
        """Corner points [x, z] in [m] of the stair outline, landing to floor, (2 steps + 2, 2)."""
        corners = [(-LANDING_MARGIN, 0.0)]
        for k in range(self.steps):
            corners.append((self.nosing(k), -k * self.rise))
            corners.append((self.nosing(k), -(k + 1) * self.rise))
        corners.append((self.nosing(self.steps - 1) + self.tread + LANDING_MARGIN, -self.steps * self.rise))
        return np.array(corners)

    def surface(self, x: np.ndarray) -> np.ndarray:
        """Height [m] of the walking surface below each x [m] (the upper tread at a riser)."""
        edges = np.array([self.nosing(k) for k in range(self.steps)])
        k = np.searchsorted(edges, np.asarray(x, dtype=float), side="left")
        return -k * self.rise
