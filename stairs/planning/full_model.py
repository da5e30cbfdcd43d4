"""The planned descent on a full multibody model: real ankles, true CoM, multibody ZMP."""

from __future__ import annotations

import threading

import numpy as np
import pinocchio as pin

from stairs.planning.feet import AIRBORNE
from stairs.robot.base_wrench import BaseWrench

__all__ = ["GRAVITY", "contact_wrench", "ground_plane", "motion", "multibody_zmp", "multibody_zmp_xy", "real_ankles"]

GRAVITY = 9.81
"""In [m/s^2], as in the planner's pendulum."""


def real_ankles(ankle: np.ndarray, sole_angle: np.ndarray, height: float) -> np.ndarray:
    """Where a real ankle sits when its sole point is at ``ankle`` (2, n, 2) in [m]: ``height``
    [m] along the foot's upward normal; ``sole_angle`` (2, n) is the foot link's angle theta6."""
    normal = np.stack([np.sin(sole_angle), np.cos(sole_angle)], axis=-1)
    return ankle + height * normal


def multibody_zmp(
    model: pin.Model,
    q: np.ndarray,
    t: np.ndarray,
    points: dict[str, np.ndarray],
    contact: np.ndarray,
    com: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """True centre of mass (n, 3) in [m] and multibody ZMP x (n,) in [m].

    From the contact wrench (``f``, moment ``n`` about the world origin) that RNEA needs for the
    sampled motion (:class:`~stairs.robot.base_wrench.BaseWrench`, every sample in one parallel
    C++ call), with velocities and accelerations as central differences of ``q`` (one-sided at
    the ends): zero horizontal moment about the ZMP on the ground plane ``z0`` gives
    ``x_zmp = (z0 f_x - n_y) / f_z``. The ground plane is the lowest point (A, S or T) of the
    feet in contact at that sample. A static pose gives the CoM projection, a point mass the
    one-mass ZMP. This equals the rate of centroidal momentum differenced instead (the former
    method) to O(dt^2): 4e-7 m on the default plans.

    Args:
        com: the centre of mass when the caller has it cheaper (the paper robot's, from its
            points); else ``pin.centerOfMass`` per sample.
    """
    com, zmp = multibody_zmp_xy(model, q, t, points, contact, com)
    return com, zmp[:, 0]


def multibody_zmp_xy(
    model: pin.Model,
    q: np.ndarray,
    t: np.ndarray,
    points: dict[str, np.ndarray],
    contact: np.ndarray,
    com: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """True centre of mass (n, 3) and multibody ZMP (n, 2) in x and y [m], as
    :func:`multibody_zmp` takes x; sideways ``y_zmp = (z0 f_y + n_x) / f_z``."""
    n = q.shape[0]
    if com is None:
        data = model.createData()
        com = np.array([pin.centerOfMass(model, data, qi) for qi in q]).reshape(n, 3)
    wrench = contact_wrench(model, q, t)
    z0 = ground_plane(points, contact)
    zmp = np.stack([z0 * wrench[:, 0] - wrench[:, 4], z0 * wrench[:, 1] + wrench[:, 3]], axis=1) / wrench[:, 2:3]
    return com, zmp


def contact_wrench(model: pin.Model, q: np.ndarray, t: np.ndarray) -> np.ndarray:
    """(n, 6) the contact wrench (force [N], then moment about the world origin [N m]) that the
    motion ``q`` (n, nq) at times ``t`` (n,) [s] needs, gravity included: RNEA's base wrench
    (:class:`~stairs.robot.base_wrench.BaseWrench`), velocities and accelerations as central
    differences of ``q`` (one-sided at the ends)."""
    return _dynamics(model).wrench(q, *motion(model, q, t))


def motion(model: pin.Model, q: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Velocities and accelerations (n, nv) of the sampled motion ``q`` (n, nq) at ``t`` (n,)
    [s]: central differences (one-sided at the ends), as the contact wrench takes them."""
    v = _velocities(model, q, t)
    a = np.asarray(np.gradient(v, t, axis=0)) if q.shape[0] > 1 else np.zeros_like(v)
    return v, a


def ground_plane(points: dict[str, np.ndarray], contact: np.ndarray) -> np.ndarray:
    """(n,) height [m] of the plane the ZMP is taken on: the lowest point (A when flat; S or T
    when it turns about them) of the feet in contact at each sample."""
    lowest = [np.min([points[f"{p}{k + 1}"][:, 1] for p in "AST" if f"{p}{k + 1}" in points], axis=0) for k in (0, 1)]
    heights = np.stack([np.where(contact[k] == AIRBORNE, np.inf, lowest[k]) for k in (0, 1)])
    return np.asarray(heights.min(axis=0))


def _dynamics(model: pin.Model) -> BaseWrench:
    """One :class:`BaseWrench` per model (building its pool costs more than a short plan)."""
    key = id(model)
    with _CACHE_LOCK:
        found = _CACHE.get(key)
        if found is None or found.model is not model:
            found = BaseWrench.build(model)
            _CACHE[key] = found
            while len(_CACHE) > _CACHE_SIZE:
                _CACHE.pop(next(iter(_CACHE)))
        return found


_CACHE: dict[int, BaseWrench] = {}  # holds each model, so its id is not reused meanwhile
_CACHE_SIZE = 8
_CACHE_LOCK = threading.Lock()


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
