"""Where a real robot's soles go: the planar feet carried to 6-D sole frame poses."""

from __future__ import annotations

import math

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
) -> tuple[list[pin.SE3], list[pin.SE3]]:
    """World poses of each sole frame: the planar foot (A, pitch) carried to the robot's foot.

    The planar ankle A is the point of the sole under the real ankle; a pitch ``p`` turns the
    foot about the world y axis so that its forward axis points ``p`` above the horizontal.

    Args:
        leg_y: each sole's lateral position [m]. offsets: each sole frame relative to the foot
            point (under the ankle, on the sole, level).
    """
    targets: list[list[pin.SE3]] = []
    for leg in (1, 2):
        a = points[f"A{leg}"]
        pitch = foot_pitch(points, leg)
        y = leg_y[leg - 1]
        offset = offsets[leg - 1]
        poses = []
        for (x, z), p in zip(a, pitch, strict=True):
            c, s = math.cos(p), math.sin(p)
            # R_y(-p): forward axis (1, 0, 0) -> (cos p, 0, sin p).
            rotation = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
            poses.append(pin.SE3(rotation, np.array([x, y, z])) * offset)
        targets.append(poses)
    return targets[0], targets[1]
