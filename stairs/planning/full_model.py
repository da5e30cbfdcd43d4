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
    v = _velocities(model, q, t)
    com = np.empty((n, 3))
    momentum = np.empty((n, 6))
    for i in range(n):
        momentum[i] = pin.computeCentroidalMomentum(model, data, q[i], v[i]).vector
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


def _velocities(model: pin.Model, q: np.ndarray, t: np.ndarray) -> np.ndarray:
    """(n, nv) central differences of ``q`` (one-sided at the ends) by ``pin.difference``; in
    numpy for all samples at once where that is what ``pin.difference`` computes: every joint
    a vector space (revolute, prismatic), or a free flyer first whose orientation never changes
    (the planner keeps the base upright), whose velocity is then ``R^T`` times the position's
    difference and zero rotation."""
    n = q.shape[0]
    a, b = np.maximum(np.arange(n) - 1, 0), np.minimum(np.arange(n) + 1, n - 1)
    dt = np.where(b > a, t[b] - t[a], 1.0)[:, None]
    free = model.njoints > 1 and model.joints[1].shortname() == "JointModelFreeFlyer"
    if model.nq == model.nv and all(model.joints[j].nq == 1 for j in range(1, model.njoints)):
        return np.where((b > a)[:, None], (q[b] - q[a]) / dt, 0.0)
    if (
        free
        and model.nq == model.nv + 1
        and np.all(q[:, 3:7] == q[0, 3:7])
        and all(model.joints[j].nq == 1 for j in range(2, model.njoints))
    ):
        rotation = pin.Quaternion(q[0, 6], *q[0, 3:6]).toRotationMatrix()
        v = np.zeros((n, model.nv))
        v[:, :3] = (q[b, :3] - q[a, :3]) @ rotation / dt
        v[:, 6:] = (q[b, 7:] - q[a, 7:]) / dt
        return np.where((b > a)[:, None], v, 0.0)
    v = np.zeros((n, model.nv))
    for i in range(n):
        if b[i] > a[i]:
            v[i] = pin.difference(model, q[a[i]], q[b[i]]) / (t[b[i]] - t[a[i]])
    return v
