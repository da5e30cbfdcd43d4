"""Hip x from the ZMP cubic and the closed-form linear inverted pendulum (paper eq. 6-9, 18)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["GRAVITY", "PendulumSegment"]

GRAVITY = 9.81
"""[m/s^2] gravitational acceleration."""


@dataclass(frozen=True)
class PendulumSegment:
    """CoG x on [0, duration] with a cubic ZMP, ``p = x - (z_c / g) x''``.

    ``x(t) = C1 e^(w (t - T)) + C2 e^(-w t) + p(t) + p''(t) / w^2`` with ``w = sqrt(g / z_c)``
    solves the ZMP equation exactly. (C1 is scaled by e^(-w T) against the paper's form to
    keep the system well conditioned.)

    Attributes:
        coefficients: a0..a3 of the ZMP cubic, in [m], [m/s], [m/s^2], [m/s^3].
        c1: coefficient of e^(w (t - T)), in [m].
        c2: coefficient of e^(-w t), in [m].
        omega: pendulum rate w, in [1/s].
        height: CoG height z_c used by the pendulum, in [m].
        duration: T, in [s].
    """

    coefficients: np.ndarray
    c1: float
    c2: float
    omega: float
    height: float
    duration: float

    @classmethod
    def solve(
        cls, zmp: tuple[float, float], cog: tuple[float, float], height: float, duration: float
    ) -> PendulumSegment:
        """The paper's six boundary conditions as one linear system.

        ZMP position ``zmp`` [m] and zero ZMP velocity at both ends; CoG position ``cog`` [m]
        at both ends.
        """
        w = math.sqrt(GRAVITY / height)
        big_t = duration
        decay = math.exp(-w * big_t)
        # Unknowns: a0, a1, a2, a3, C1, C2.
        m = np.array(
            [
                [1, 0, 0, 0, 0, 0],
                [0, 1, 0, 0, 0, 0],
                [1, big_t, big_t**2, big_t**3, 0, 0],
                [0, 1, 2 * big_t, 3 * big_t**2, 0, 0],
                [1, 0, 2 / w**2, 0, decay, 1],
                [1, big_t, big_t**2 + 2 / w**2, big_t**3 + 6 * big_t / w**2, 1, decay],
            ],
            dtype=float,
        )
        rhs = np.array([zmp[0], 0.0, zmp[1], 0.0, cog[0], cog[1]])
        sol = np.linalg.solve(m, rhs)
        return cls(sol[:4].copy(), float(sol[4]), float(sol[5]), w, height, duration)

    @classmethod
    def rest_to_rest(cls, start: float, end: float, height: float, duration: float) -> PendulumSegment:
        """CoG from rest at ``start`` [m] to rest at ``end`` [m].

        The ZMP starts ``delta`` behind the CoG and ends ``delta`` ahead of it; ``delta`` is
        the one value for which the CoG velocity vanishes at both ends (the system is linear
        in ``delta``, and by symmetry one condition gives both).
        """

        def segment(delta: float) -> PendulumSegment:
            return cls.solve((start - delta, end + delta), (start, end), height, duration)

        v0 = segment(0.0).velocity(np.zeros(1))[0]
        v1 = segment(1.0).velocity(np.zeros(1))[0]
        if v1 == v0:
            return segment(0.0)
        return segment(-v0 / (v1 - v0))

    @property
    def zmp_offset(self) -> float:
        """CoG minus ZMP at t = 0, in [m] (the ``delta`` of :meth:`rest_to_rest`)."""
        return float(self.position(np.zeros(1))[0] - self.zmp(np.zeros(1))[0])

    def _parts(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        t = np.asarray(t, dtype=float)
        return np.exp(self.omega * (t - self.duration)), np.exp(-self.omega * t)

    def zmp(self, t: np.ndarray) -> np.ndarray:
        """ZMP x p(t), in [m]."""
        a0, a1, a2, a3 = self.coefficients
        t = np.asarray(t, dtype=float)
        return a0 + t * (a1 + t * (a2 + t * a3))

    def position(self, t: np.ndarray) -> np.ndarray:
        """CoG x(t), in [m]."""
        grow, decay = self._parts(t)
        a2, a3 = self.coefficients[2:]
        p_dd = 2 * a2 + 6 * a3 * np.asarray(t, dtype=float)
        return self.c1 * grow + self.c2 * decay + self.zmp(t) + p_dd / self.omega**2

    def velocity(self, t: np.ndarray) -> np.ndarray:
        """CoG x'(t), in [m/s]."""
        grow, decay = self._parts(t)
        a1, a2, a3 = self.coefficients[1:]
        t = np.asarray(t, dtype=float)
        w = self.omega
        return w * (self.c1 * grow - self.c2 * decay) + a1 + 2 * a2 * t + 3 * a3 * t**2 + 6 * a3 / w**2

    def acceleration(self, t: np.ndarray) -> np.ndarray:
        """CoG x''(t), in [m/s^2], from the closed form (not from the ZMP equation)."""
        grow, decay = self._parts(t)
        a2, a3 = self.coefficients[2:]
        w2 = self.omega**2
        return w2 * (self.c1 * grow + self.c2 * decay) + 2 * a2 + 6 * a3 * np.asarray(t, dtype=float)
