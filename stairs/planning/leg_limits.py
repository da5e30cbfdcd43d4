"""What the balance may not do to the legs: stretch them past their reach, turn an ankle past its limits."""

from __future__ import annotations

import numpy as np

from stairs.planning.adaptive_height import KNEE_LIMIT
from stairs.planning.feet import FeetTrajectory
from stairs.planning.full_model import real_ankles
from stairs.robot.parameters import LegGeometry
from stairs.robot.sagittal_geometry import SagittalGeometry

__all__ = ["ANKLE_ROOM", "LegLimits", "thigh_shank_angles"]

ANKLE_ROOM = 0.01
"""[rad] the balance keeps a real ankle this far inside its pitch limits (the whole-body IK
stops at the limits themselves)."""

_STEP = 1e-6  # [m] of hip x for the ankle angles' central differences
# [rad] past its joint's limit an ankle must be asked to turn for :meth:`LegLimits.ankle_passed`
# to say the whole-body IK fails there: it stops at the limit and fails a sole 6e-5 rad off.
_PASSED = 1e-3


class LegLimits:
    """The legs' limits as linear rows in the hip's x shift ``dx``: ``slope * dx <= room``, a
    family per leg and limit, linearised at the hip x they are called with.

    - ``leg k reach``: the hip-ankle distance (from the real ankle, with the real thigh and
      shank where the robot has them) under the longest the hip path was planned to (knee bent
      :data:`~stairs.planning.adaptive_height.KNEE_LIMIT`), in [m];
    - for a real robot (``geometry``), ``leg k ankle dorsiflexion`` and ``leg k ankle plantar
      flexion``: the ankle pitch of the thigh-shank chain from the real ankle to the hip, foot
      as planned, inside the joint's limits less :data:`ANKLE_ROOM`, in [rad] (the same angle
      as the whole-body IK's, tested to 1e-9 rad).
    """

    def __init__(
        self, feet: FeetTrajectory, legs: tuple[LegGeometry, LegGeometry], hip_z: np.ndarray, ankle_height: float,
        geometry: SagittalGeometry | None,
    ) -> None:  # fmt: skip
        h = ankle_height
        self.ankles = real_ankles(feet.ankle, feet.sole, h) if h > 0.0 else feet.ankle
        self.sole = feet.sole
        self.hip_z = hip_z
        self.longest = np.array(
            [LegGeometry(g.thigh, g.shank - h, g.sole, g.toe).reach_at_knee(KNEE_LIMIT) for g in legs]
        )
        self.geometry = geometry
        self.names: tuple[str, ...] = ("leg 1 reach", "leg 2 reach")
        if geometry is not None:
            self.names += tuple(f"leg {k} ankle {side}" for side in ("dorsiflexion", "plantar flexion") for k in (1, 2))

    def __call__(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(slope, room), each (len(names), n), at hip x ``x`` (n,) [m]."""
        dx = x[None] - self.ankles[:, :, 0]
        dz = self.hip_z[None] - self.ankles[:, :, 1]
        d = np.hypot(dx, dz)
        slopes, rooms = [dx / d], [self.longest[:, None] - 1e-4 - d]
        g = self.geometry
        if g is not None:
            angle = self.ankle(x)
            rate = (self.ankle(x + _STEP) - self.ankle(x - _STEP)) / (2 * _STEP)
            slopes += [rate, -rate]
            rooms += [g.ankle_dorsiflexion - ANKLE_ROOM - angle, angle + g.ankle_plantarflexion - ANKLE_ROOM]
        return np.concatenate(slopes), np.concatenate(rooms)

    def ankle_passed(self, x: np.ndarray) -> tuple[str, int] | None:
        """The ankle limit (its name) and the sample where the hip at x (n,) [m] asks an ankle
        to turn past the joint's own limit (not less ANKLE_ROOM), by most; None where none is
        (or the robot has no ankle limits). The whole-body IK cannot follow such a path: this
        says so without solving it."""
        g = self.geometry
        if g is None:
            return None
        angle = self.ankle(x)
        excess = np.concatenate([angle - g.ankle_dorsiflexion, -angle - g.ankle_plantarflexion])
        family, index = np.unravel_index(int(np.argmax(excess)), excess.shape)
        if excess[family, index] <= _PASSED:
            return None
        return self.names[2 + int(family)], int(index)

    def ankle(self, x: np.ndarray) -> np.ndarray:
        """(2, n) ankle dorsiflexion [rad] (plantar flexion negative) of each leg with the hip at
        x (n,) [m]: the shank's lean forward of vertical, less the foot's pitch."""
        g = self.geometry
        if g is None:
            raise ValueError("this robot has no ankle limits: its legs are the planar ones")
        lean, _ = thigh_shank_angles(
            x[None] - self.ankles[:, :, 0], self.hip_z[None] - self.ankles[:, :, 1], g, clip=True
        )
        return lean - self.sole


def thigh_shank_angles(
    dx: np.ndarray, dz: np.ndarray, g: SagittalGeometry, clip: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """The real leg's shank lean forward of vertical and knee bend [rad] with the hip ``dx``,
    ``dz`` [m] from the real ankle (knee forward, law of cosines). Out of the leg's reach: NaN,
    or with ``clip`` the nearest straight or folded leg."""
    d = np.hypot(dx, dz)
    cos_inner = (g.shank**2 + d**2 - g.thigh**2) / (2 * g.shank * d)
    cos_knee = (g.thigh**2 + g.shank**2 - d**2) / (2 * g.thigh * g.shank)
    if clip:
        cos_inner, cos_knee = np.clip(cos_inner, -1.0, 1.0), np.clip(cos_knee, -1.0, 1.0)
    with np.errstate(invalid="ignore"):
        return np.arctan2(dx, dz) + np.arccos(cos_inner), np.pi - np.arccos(cos_knee)
