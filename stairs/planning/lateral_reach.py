"""What the lateral balance may not do to the legs: stretch one past its reach sideways."""

from __future__ import annotations

import numpy as np

from stairs.planning.leg_limits import LegLimits

__all__ = ["LateralReach"]


class LateralReach:
    """The legs' reach as linear rows in the hip's sideways shift ``dy``: ``slope * dy <= room``.

    Each leg's hip joint sits ``offset`` [m] sideways of its ankle with the hip at ``y`` = 0;
    a shift ``dy`` moves it to ``offset + dy``. The leg reaches while its hip-ankle distance in
    3-D stays under the longest the sagittal plan allows (:class:`LegLimits`), so while
    ``|offset + y| <= sqrt(longest^2 - d^2)``, ``d`` the sagittal distance at that sample: two
    rows a leg (outward, inward), exact (the sagittal distance does not move with ``y``).

    Args:
        limits: the sagittal limits along the plan's hip path. hip_x: (n,) that path's x [m].
        offset: (2,) each leg's hip joint y minus its ankle joint y at ``y`` = 0 [m].
    """

    def __init__(self, limits: LegLimits, hip_x: np.ndarray, offset: np.ndarray) -> None:
        dx = hip_x[None] - limits.ankles[:, :, 0]
        dz = limits.hip_z[None] - limits.ankles[:, :, 1]
        room = (limits.longest[:, None] - 1e-4) ** 2 - dx**2 - dz**2
        self.sideways = np.sqrt(np.maximum(room, 0.0))
        self.offset = np.asarray(offset, dtype=float)
        self.names: tuple[str, ...] = tuple(f"leg {k} reach sideways ({side})" for side in ("+y", "-y") for k in (1, 2))

    def __call__(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(slope, room), each (4, n), at hip y ``y`` (n,) [m]."""
        lateral = self.offset[:, None] + y[None]
        n = y.size
        slope = np.concatenate([np.ones((2, n)), -np.ones((2, n))])
        room = np.concatenate([self.sideways - lateral, self.sideways + lateral])
        return slope, room
