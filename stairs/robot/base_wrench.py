"""The ground's wrench on a model's motion, for every sample at once, from Pinocchio's parallel RNEA."""

from __future__ import annotations

import os
import threading
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

__all__ = ["BaseWrench", "openmp_threads"]

_MAX_THREADS = 4  # OpenMP threads per call: past the cores it only adds contention


def openmp_threads() -> int:
    """Threads for an OpenMP call: the cores this process may use, at most ``_MAX_THREADS``, and
    no more than ``$OMP_NUM_THREADS`` where it is set. Pinocchio's call sets the process's
    OpenMP thread count, which torch shares: ignoring the variable made every process that
    had set it to 1 (a test worker beside another) run torch on two threads, 4-6x slower."""
    limit = len(os.sched_getaffinity(0))
    setting = os.environ.get("OMP_NUM_THREADS", "")
    if setting.isdigit() and int(setting) > 0:
        limit = min(limit, int(setting))
    return max(1, min(_MAX_THREADS, limit))


@dataclass(frozen=True)
class BaseWrench:
    """The total external wrench that makes a model move as sampled, in the world frame.

    The model is copied below a free flyer held at the origin (``world``): RNEA's torque on
    that joint is then the wrench the environment must exert, at the world origin, for the
    accelerations asked, gravity included: for a biped on its feet, the contact wrench, whose
    zero-moment point is the multibody ZMP. ``pin.rneaInParallel`` (OpenMP over a
    ``pin.ModelPool``) runs it for all samples in C++. Any model works, with or without its own
    floating base (the paper robot's root is two prismatic joints).

    Attributes:
        model: the model the configurations are for.
        floating: the copy below the world free flyer (7 more configuration variables).
        threads: OpenMP threads per call.
    """

    model: pin.Model
    floating: pin.Model = field(repr=False)
    threads: int
    _pool: pin.ModelPool = field(repr=False)
    _lock: threading.Lock = field(default_factory=threading.Lock, repr=False)  # one pool, one call at a time

    @classmethod
    def build(cls, model: pin.Model) -> BaseWrench:
        floating = pin.Model()
        floating.gravity = model.gravity
        root = floating.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "world")
        ids = {0: root}
        for j in range(1, model.njoints):
            ids[j] = floating.addJoint(ids[model.parents[j]], model.joints[j], model.jointPlacements[j], model.names[j])
            floating.appendBodyToJoint(ids[j], model.inertias[j], pin.SE3.Identity())
        threads = openmp_threads()
        return cls(model, floating, threads, pin.ModelPool(floating, threads))

    def wrench(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """(n, 6) force [N] then moment about the world origin [N m], world axes, for
        configurations ``q`` (n, nq), velocities ``v`` and accelerations ``a`` (n, nv) of :attr:`model`."""
        n = q.shape[0]
        qs = np.zeros((self.floating.nq, n), order="F")
        qs[6] = 1.0  # the world joint at the identity (quaternion x, y, z, w)
        qs[7:] = q.T
        vs = np.zeros((self.floating.nv, n), order="F")
        vs[6:] = v.T
        acc = np.zeros((self.floating.nv, n), order="F")
        acc[6:] = a.T
        tau = np.zeros((self.floating.nv, n), order="F")
        with self._lock:
            pin.rneaInParallel(self.threads, self._pool, qs, vs, acc, tau)
        return np.ascontiguousarray(tau[:6].T)
