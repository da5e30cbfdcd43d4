"""The multibody ZMP and contact force the other way: Pinocchio's centroidal momentum, differenced (for tests)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from stairs.planning.full_model import GRAVITY


def _momentum(model: pin.Model, t: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """CoM (n, 3) [m] and the centroidal momentum's rate (n, 6) of ``q`` (n, nq): velocities
    by central differences on the configuration space (``pin.difference``, one-sided at the
    ends), the momentum's rate by central differences."""
    data = model.createData()
    n = q.shape[0]
    v = np.empty((n, model.nv))
    for i in range(n):
        a, b = max(0, i - 1), min(n - 1, i + 1)
        v[i] = pin.difference(model, q[a], q[b]) / (t[b] - t[a])
    h = np.array([pin.computeCentroidalMomentum(model, data, qi, vi).vector for qi, vi in zip(q, v, strict=True)])
    com = np.array([pin.centerOfMass(model, data, qi) for qi in q])
    return com, np.gradient(h, t, axis=0)


def centroidal_zmp(model: pin.Model, t: np.ndarray, q: np.ndarray, plane: np.ndarray) -> np.ndarray:
    """ZMP x [m] on the ground heights ``plane`` (n,) from Pinocchio's CoM and centroidal
    momentum of ``q`` (n, nq)."""
    com, rate = _momentum(model, t, q)
    mass = pin.computeTotalMass(model)
    return com[:, 0] - ((com[:, 2] - plane) * rate[:, 0] + rate[:, 4]) / (rate[:, 2] + mass * GRAVITY)


def centroidal_force(model: pin.Model, t: np.ndarray, q: np.ndarray) -> np.ndarray:
    """(n, 3) the contact force [N] of ``q`` (n, nq) by Newton's law on the whole robot: the
    linear momentum's rate plus its weight."""
    _, rate = _momentum(model, t, q)
    return rate[:, :3] + np.array([0.0, 0.0, pin.computeTotalMass(model) * GRAVITY])


def centroidal_zmp_y(model: pin.Model, t: np.ndarray, q: np.ndarray, plane: np.ndarray) -> np.ndarray:
    """ZMP y [m] on the ground heights ``plane`` (n,), as :func:`centroidal_zmp` takes x."""
    com, rate = _momentum(model, t, q)
    mass = pin.computeTotalMass(model)
    return com[:, 1] - ((com[:, 2] - plane) * rate[:, 1] - rate[:, 3]) / (rate[:, 2] + mass * GRAVITY)
