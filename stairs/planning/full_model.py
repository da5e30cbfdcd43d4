"""The planned descent on a full multibody model: real ankles, true CoM, multibody ZMP."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from stairs.planning.feet import AIRBORNE

__all__ = ["GRAVITY", "centroidal_zmp", "real_ankles"]

GRAVITY = 9.81
"""In [m/s^2], as in the planner's pendulum."""


def real_ankles(ankle: np.ndarray, sole_angle: np.ndarray, height: float) -> np.ndarray:
    """Where a real ankle sits when its sole point is at ``ankle`` (2, n, 2) in [m]: ``height``
    [m] along the foot's upward normal; ``sole_angle`` (2, n) is the foot link's angle theta6."""
    normal = np.stack([np.sin(sole_angle), np.cos(sole_angle)], axis=-1)
    return ankle + height * normal


def centroidal_zmp(
    model: pin.Model, q: np.ndarray, t: np.ndarray, points: dict[str, np.ndarray], contact: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """True centre of mass (n, 3) in [m] and multibody ZMP x (n,) in [m].

    From the centroidal momentum ``h = (p, L)`` (``pin.computeCentroidalMomentum``, velocities by
    finite differences of ``q``) and its rate by central differences: with ``f = dp/dt + M g e_z``
    the ground reaction, zero horizontal moment about the ZMP on the ground plane ``z0`` gives
    ``x_zmp = c_x - ((c_z - z0) dp_x/dt + dL_y/dt) / f_z``. The ground plane is the lowest point
    (A, S or T) of the feet in contact at that sample. A static pose gives the CoM projection,
    a point mass the one-mass ZMP.
    """
    data = model.createData()
    n = q.shape[0]
    v = np.zeros((n, model.nv))
    for i in range(n):
        a, b = max(i - 1, 0), min(i + 1, n - 1)
        if b > a:
            v[i] = pin.difference(model, q[a], q[b]) / (t[b] - t[a])
    com = np.empty((n, 3))
    momentum = np.empty((n, 6))
    for i in range(n):
        h = pin.computeCentroidalMomentum(model, data, q[i], v[i])
        momentum[i, :3], momentum[i, 3:] = h.linear, h.angular
        com[i] = data.com[0]
    rate = np.asarray(np.gradient(momentum, t, axis=0)) if n > 1 else np.zeros_like(momentum)
    mass = float(pin.computeTotalMass(model))
    # The lowest point of each foot in contact (A when flat; S or T when it turns about them).
    lowest = [np.min([points[f"{p}{k + 1}"][:, 1] for p in "AST" if f"{p}{k + 1}" in points], axis=0) for k in (0, 1)]
    heights = np.stack([np.where(contact[k] == AIRBORNE, np.inf, lowest[k]) for k in (0, 1)])
    z0 = heights.min(axis=0)
    fz = rate[:, 2] + mass * GRAVITY
    zmp = com[:, 0] - ((com[:, 2] - z0) * rate[:, 0] + rate[:, 4]) / fz
    return com, zmp
