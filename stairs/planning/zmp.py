"""Hip x from a polynomial ZMP and the closed-form linear inverted pendulum (paper eq. 6-9, 18)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as poly

__all__ = ["GRAVITY", "PendulumSegment"]

GRAVITY = 9.81
"""[m/s^2] gravitational acceleration."""


@dataclass(frozen=True)
class PendulumSegment:
    """CoG x on [0, duration] with a polynomial ZMP ``p``, ``p = x - (z_c / g) x''``.

    ``x(t) = C1 e^(w (t - T)) + C2 e^(-w t) + p(t) + p''(t) / w^2 + p''''(t) / w^4 + ...``
    with ``w = sqrt(g / z_c)`` solves the ZMP equation exactly (the series ends: p is a
    polynomial). (C1 is scaled by e^(-w T) against the paper's form to keep the system well
    conditioned.) :meth:`solve` is the paper's cubic, :meth:`rest_to_rest` the quintic the
    planner uses.

    Attributes:
        coefficients: a0, a1, ... of the ZMP polynomial, in [m], [m/s], [m/s^2], ...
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
    def _fit(
        cls, degree: int, zmp: list[tuple[int, float, float]], cog: list[tuple[int, float, float]], height: float,
        duration: float,
    ) -> PendulumSegment:  # fmt: skip
        """The ZMP polynomial of ``degree`` and C1, C2 from conditions ``(derivative order, time
        [s], value)`` on the ZMP and on the CoG: degree + 3 of them in all, one linear system."""
        w = math.sqrt(GRAVITY / height)
        n = degree + 1

        def row(order: int, t: float) -> np.ndarray:
            # d^order/dt^order of t^k at t, for k = 0..degree.
            out = np.zeros(n)
            for k in range(order, n):
                out[k] = math.perm(k, order) * t ** (k - order)
            return out

        def cog_row(order: int, t: float) -> np.ndarray:
            # The particular solution p + p''/w^2 + p''''/w^4 + ..., then the two exponentials.
            particular = sum(row(order + 2 * j, t) / w ** (2 * j) for j in range(n // 2 + 1))
            grow, fall = math.exp(w * (t - duration)), math.exp(-w * t)
            return np.concatenate([particular, [w**order * grow, (-w) ** order * fall]])

        m = [np.concatenate([row(order, t), [0.0, 0.0]]) for order, t, _ in zmp]
        m += [cog_row(order, t) for order, t, _ in cog]
        rhs = [value for *_, value in zmp + cog]
        sol = np.linalg.solve(np.array(m), np.array(rhs))
        return cls(sol[:n].copy(), float(sol[n]), float(sol[n + 1]), w, height, duration)

    @classmethod
    def solve(
        cls, zmp: tuple[float, float], cog: tuple[float, float], height: float, duration: float
    ) -> PendulumSegment:
        """The paper's cubic ZMP and six boundary conditions as one linear system.

        ZMP position ``zmp`` [m] and zero ZMP velocity at both ends; CoG position ``cog`` [m]
        at both ends.
        """
        rows = [(0, 0.0, zmp[0]), (1, 0.0, 0.0), (0, duration, zmp[1]), (1, duration, 0.0)]
        return cls._fit(3, rows, [(0, 0.0, cog[0]), (0, duration, cog[1])], height, duration)

    @classmethod
    def rest_to_rest(cls, start: float, end: float, height: float, duration: float) -> PendulumSegment:
        """CoG from rest at ``start`` [m] to rest at ``end`` [m], the ZMP joining rest too.

        At rest the ZMP is under the CoG (``x'' = 0``): the quintic ZMP starts at ``start`` and
        ends at ``end`` with zero velocity, and the CoG starts and ends there with zero
        velocity. So the CoG's velocity, acceleration and jerk are zero at both ends, and the
        motion joins the holds before and after it with a continuous acceleration and ZMP
        (the paper's cubic starts the ZMP ``delta`` behind the CoG: its acceleration jumps by
        ``w^2 delta``).
        """
        rest = [(0, 0.0, start), (1, 0.0, 0.0), (0, duration, end), (1, duration, 0.0)]
        return cls._fit(5, rest, rest, height, duration)

    @property
    def zmp_offset(self) -> float:
        """CoG minus ZMP at t = 0, in [m] (0 for :meth:`rest_to_rest`)."""
        return float(self.position(np.zeros(1))[0] - self.zmp(np.zeros(1))[0])

    def _derivative(self, order: int, t: np.ndarray) -> np.ndarray:
        """d^order x / dt^order at times ``t`` [s], from the closed form."""
        t = np.asarray(t, dtype=float)
        w = self.omega
        grow = np.exp(w * (t - self.duration))
        fall = np.exp(-w * t)
        total = w**order * self.c1 * grow + (-w) ** order * self.c2 * fall
        c = poly.polyder(self.coefficients, order) if order else self.coefficients
        while c.size and np.any(c != 0.0):
            total = total + poly.polyval(t, c)
            c = poly.polyder(c, 2) / w**2
        return total

    def zmp(self, t: np.ndarray) -> np.ndarray:
        """ZMP x p(t), in [m]."""
        return poly.polyval(np.asarray(t, dtype=float), self.coefficients)

    def position(self, t: np.ndarray) -> np.ndarray:
        """CoG x(t), in [m]."""
        return self._derivative(0, t)

    def velocity(self, t: np.ndarray) -> np.ndarray:
        """CoG x'(t), in [m/s]."""
        return self._derivative(1, t)

    def acceleration(self, t: np.ndarray) -> np.ndarray:
        """CoG x''(t), in [m/s^2], from the closed form (not from the ZMP equation)."""
        return self._derivative(2, t)

    def jerk(self, t: np.ndarray) -> np.ndarray:
        """CoG x'''(t), in [m/s^3], from the closed form."""
        return self._derivative(3, t)
