"""The swinging foot's pitch held inside its ankle's limits: its own law where that keeps them,
turned with the shank, smoothly, around where it would not (a swing refitted to a strategy's
hip, :mod:`stairs.planning.swing_refit`)."""

from __future__ import annotations

import numpy as np

from stairs.planning.full_model import real_ankles
from stairs.planning.leg_limits import ANKLE_ROOM, thigh_shank_angles
from stairs.planning.time_law import smoothstep
from stairs.robot.sagittal_geometry import SagittalGeometry

__all__ = ["PITCH_RAMP", "PITCH_WINDOW", "ankle_clamp", "held_pitch", "leg_angles"]

PITCH_RAMP = (0.15, 0.4)
"""[s] after lift-off and before touch-down, the foot's pitch blends from its own law into
following the shank over this long (a quintic blend: the pitch stays C2 where it joins); longer
before touch-down, where the foot creeps the last millimetres to its tread at its own pitch."""

PITCH_WINDOW = 0.1
"""[s] the turn with the shank is whole this long either side of where the foot's own pitch
would take the ankle past its limits, and gone twice as far."""

_SLACK = 0.005  # [rad] the saturated angle stays this much more inside


def leg_angles(a: np.ndarray, pitch: np.ndarray, hip: np.ndarray, g: SagittalGeometry) -> tuple[np.ndarray, np.ndarray]:
    """Shank lean and knee bend [rad] of the leg from ``hip`` to the foot at ``a``, ``pitch``."""
    real = real_ankles(a, pitch, g.ankle_height)
    return thigh_shank_angles(hip[:, 0] - real[:, 0], hip[:, 1] - real[:, 1], g, clip=True)


def held_pitch(a: np.ndarray, pitch: np.ndarray, hip: np.ndarray, t: np.ndarray, g: SagittalGeometry) -> np.ndarray:
    """The foot's pitch (m,) [rad] along ``a``: ``pitch`` (its own law) wherever the ankle's
    angle stays inside its limits less their room; around where it would not, turned with the
    shank so that the angle saturates smoothly inside them (:func:`ankle_clamp`), in a window that
    rises over :data:`PITCH_WINDOW` before and falls after (C2 in time), and blended in from the
    foot's own law over :data:`PITCH_RAMP` after lift-off and before touch-down. The real ankle
    moves with the pitch: a fixed point, contracting by about the ankle height over the leg's
    length per round."""
    lo = -g.ankle_plantarflexion + ANKLE_ROOM + 0.5 * _SLACK
    hi = g.ankle_dorsiflexion - ANKLE_ROOM - 0.5 * _SLACK
    lean, _ = leg_angles(a, pitch, hip, g)
    need = t[((lean - pitch) > hi) | ((lean - pitch) < lo)]
    if need.size == 0:
        return pitch
    # The distance to the span of those samples, not to the nearest: between two stretches the
    # nearest one's distance has a corner, which would put a kink in the pitch.
    gap = np.maximum(np.maximum(need.min() - t, t - need.max()), 0.0)
    window = smoothstep(2.0 - gap / PITCH_WINDOW)
    window *= smoothstep(np.minimum((t - t[0]) / PITCH_RAMP[0], (t[-1] - t) / PITCH_RAMP[1]))
    out = pitch.copy()
    for _ in range(8):
        angle = leg_angles(a, out, hip, g)[0] - pitch
        out = pitch + window * (angle - ankle_clamp(angle, lo, hi))
    return out


def ankle_clamp(x: np.ndarray, lo: float, hi: float, bands: tuple[float, float] = (0.15, 0.15)) -> np.ndarray:
    """``x`` within ``[lo + bands[0], hi - bands[1]]``, saturating smoothly to ``lo + bands[0] / 2``
    and ``hi - bands[1] / 2`` beyond (C3: its slope is one less a quintic smoothstep over a band).
    A wide band keeps the pitch's jerk low where the shank turns fast (it scales as the band's
    inverse square: 0.03 rad gave G1's swinging foot 8.5e4 rad/s^3 where its folded leg's
    shank turns at 3 rad/s); the window of :func:`held_pitch` keeps it away from where it is not
    needed (the landing, whose ankle may rest well inside the band)."""

    def ease(y: np.ndarray, band: float) -> np.ndarray:
        # y - band * integral of smoothstep from 0 to y / band, for y >= 0.
        v = np.clip(y / band, 0.0, 1.0)
        return np.where(y >= band, 0.5 * band, y - band * v**4 * (2.5 + v * (-3.0 + v)))

    low, high = lo + bands[0], hi - bands[1]
    return np.where(x > high, high + ease(x - high, bands[1]), np.where(x < low, low - ease(low - x, bands[0]), x))
