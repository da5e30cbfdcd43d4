"""Where a real robot's soles go: the planar feet carried to 6-D sole frame poses."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

__all__ = ["foot_pitch", "sole_targets"]


def foot_pitch(points: dict[str, np.ndarray], leg: int) -> np.ndarray:
    """(n,) angle of the sole link A->S above the forward horizontal, in [rad] (toe up positive).

    A real foot without a toe joint is rigid and carries its ankle: it follows the planar sole
    link. (The planar toe link turns on its own while the sole returns level during the swing.)
    """
    d = points[f"S{leg}"] - points[f"A{leg}"]
    return np.arctan2(d[:, 1], d[:, 0])


def sole_targets(
    points: dict[str, np.ndarray], leg_y: tuple[float, float], offsets: tuple[pin.SE3, pin.SE3]
) -> tuple[np.ndarray, np.ndarray]:
    """World poses (n, 4, 4) of each sole frame: the planar foot (A, pitch) carried to the
    robot's foot.

    The planar ankle A is the point of the sole under the real ankle; a pitch ``p`` turns the
    foot about the world y axis so that its forward axis points ``p`` above the horizontal.

    Args:
        leg_y: each sole's lateral position [m]. offsets: each sole frame relative to the foot
            point (under the ankle, on the sole, level).
    """
    targets = []
    for leg in (1, 2):
        a = points[f"A{leg}"]
        pitch = foot_pitch(points, leg)
        c, s = np.cos(pitch), np.sin(pitch)
        foot = np.zeros((a.shape[0], 4, 4))
        # R_y(-p): forward axis (1, 0, 0) -> (cos p, 0, sin p).
        foot[:, 0, 0], foot[:, 0, 2], foot[:, 2, 0], foot[:, 2, 2] = c, -s, s, c
        foot[:, 1, 1] = foot[:, 3, 3] = 1.0
        foot[:, 0, 3], foot[:, 1, 3], foot[:, 2, 3] = a[:, 0], leg_y[leg - 1], a[:, 1]
        targets.append(foot @ offsets[leg - 1].homogeneous)
    return targets[0], targets[1]
