"""Brachistochrone (paper eq. 10-12, corrected to descend): a cycloid arc ending at its lowest
point, or, on stairs steeper than dx/dz = pi/2, the cycloid from its cusp that ends before it."""

from __future__ import annotations

import math
from functools import lru_cache

import casadi as ca
import numpy as np

from stairs.exceptions import InfeasiblePlan
from stairs.planning.hip.hip_curve import HipCurve

__all__ = ["Brachistochrone"]

_TOL = 1e-13
_GUESS_S = np.linspace(0.0, math.pi, 257)
_GUESS_U = _GUESS_S + np.sin(_GUESS_S)
_GUESS_U_CUSP = _GUESS_S - np.sin(_GUESS_S)


@lru_cache(maxsize=1)
def _parameter_solver() -> ca.Function:
    # R (pi - tH + sin tH) = dx and R (1 + cos tH) = dz, unknowns (R, tH), parameters (dx, dz).
    v = ca.SX.sym("v", 2)
    p = ca.SX.sym("p", 2)
    residual = ca.vertcat(v[0] * (ca.pi - v[1] + ca.sin(v[1])) - p[0], v[0] * (1 + ca.cos(v[1])) - p[1])
    return ca.rootfinder("brachistochrone", "newton", ca.Function("g", [v, p], [residual]), {"abstol": _TOL})


@lru_cache(maxsize=1)
def _steep_solver() -> ca.Function:
    # (th - sin th) / (1 - cos th) = dx / dz for the end angle th in (0, pi), parameter dx / dz.
    th = ca.SX.sym("th")
    ratio = ca.SX.sym("k")
    residual = th - ca.sin(th) - ratio * (1 - ca.cos(th))
    return ca.rootfinder("brachistochrone_steep", "newton", ca.Function("g", [th, ratio], [residual]), {"abstol": _TOL})


@lru_cache(maxsize=16)
def _inversion_solver(n: int) -> ca.Function:
    # One batched solve for all samples: s_i + sin s_i = u_i, with s = pi - theta_b. The
    # Jacobian is diagonal, which CasADi's sparse Newton step exploits.
    s = ca.SX.sym("s", n)
    u = ca.SX.sym("u", n)
    residual = s + ca.sin(s) - u
    # fast_newton runs plain Newton steps without the line-search bookkeeping; convergence
    # is checked on the result in Brachistochrone.angle.
    return ca.rootfinder(
        "brachistochrone_inverse", "fast_newton", ca.Function("g", [s, u], [residual]), {"abstol": _TOL, "max_iter": 50}
    )


@lru_cache(maxsize=16)
def _cusp_solver(n: int) -> ca.Function:
    # th_i - sin th_i = u_i for every sample at once (diagonal Jacobian), th in [0, pi].
    th = ca.SX.sym("th", n)
    u = ca.SX.sym("u", n)
    return ca.rootfinder(
        "brachistochrone_cusp", "fast_newton", ca.Function("g", [th, u], [th - ca.sin(th) - u]),
        {"abstol": _TOL, "max_iter": 60},
    )  # fmt: skip


class Brachistochrone(HipCurve):
    """``x_b = x_f - R (pi - theta_b + sin theta_b)``, ``z_b = z_f + R (1 + cos theta_b)``.

    theta_b runs from theta_H at the start to pi at the end, where the curve is horizontal
    (the paper's arc). Such an arc exists only when ``dx / dz >= pi / 2``: the ratio
    ``(pi - t + sin t) / (1 + cos t)`` is at least pi/2, reached at the cusp t = 0. On steeper
    stairs the curve is the cycloid from its cusp at the start, ``x = x_i + R (th - sin th)``,
    ``z = z_i - R (1 - cos th)``, th from 0 to ``theta_end < pi``: the fastest descent from rest
    between the two points, which ends before its lowest point (the hip is at rest there, so
    the tangent need not be horizontal). The two agree at dx/dz = pi/2.

    Attributes:
        steep: whether the curve is the cusp-started arc (dx/dz < pi/2).
    """

    name = "brachistochrone"

    def __init__(self, start: tuple[float, float], end: tuple[float, float]) -> None:
        super().__init__(start, end)
        ratio = self.dx / self.dz
        self.steep = ratio < 0.5 * math.pi
        if self.steep:
            self._solve_steep(ratio)
            return
        # Newton needs a start in its basin: the best of a coarse grid of theta_H.
        grid = np.linspace(1e-3, math.pi - 1e-3, 512)
        f = (math.pi - grid + np.sin(grid)) / (1.0 + np.cos(grid))
        t0 = float(grid[np.argmin(np.abs(f - ratio))])
        guess = ca.DM([self.dz / (1.0 + math.cos(t0)), t0])
        try:
            solution = np.asarray(_parameter_solver()(guess, ca.DM([self.dx, self.dz]))).ravel()
        except RuntimeError as err:  # CasADi reports a failed Newton solve this way
            raise InfeasiblePlan("stairs", f"brachistochrone: R and theta_H did not converge ({err})") from None
        self.radius = float(solution[0])
        self.theta_h = float(solution[1])
        r, th = self.radius, self.theta_h
        residual = max(abs(r * (math.pi - th + math.sin(th)) - self.dx), abs(r * (1 + math.cos(th)) - self.dz))
        if not (residual <= 1e-9 and 0.0 <= th < math.pi and r > 0.0):
            raise InfeasiblePlan(
                "stairs", f"brachistochrone: no valid R, theta_H for dx = {self.dx:.4f} m, dz = {self.dz:.4f} m"
            )

    def _solve_steep(self, ratio: float) -> None:
        # (th - sin th) / (1 - cos th) rises from 0 at the cusp to pi/2 at th = pi.
        grid = np.linspace(1e-3, math.pi, 512)
        guess = float(grid[np.argmin(np.abs((grid - np.sin(grid)) / (1 - np.cos(grid)) - ratio))])
        try:
            th = float(_steep_solver()(guess, ratio))
        except RuntimeError as err:  # CasADi reports a failed Newton solve this way
            raise InfeasiblePlan("stairs", f"brachistochrone: theta_end did not converge ({err})") from None
        if not (0.0 < th <= math.pi and abs(th - math.sin(th) - ratio * (1 - math.cos(th))) <= 1e-10):
            raise InfeasiblePlan("stairs", f"brachistochrone: no cycloid from rest reaches dx/dz = {ratio:.4f}")
        self.theta_end = th
        self.radius = self.dz / (1 - math.cos(th))
        self.theta_h = 0.0

    def _cusp_angle(self, x: np.ndarray) -> np.ndarray:
        """th in [0, theta_end] at hip x [m] on the steep arc: R (th - sin th) = x - x_i."""
        flat = self._clip(x).ravel()
        u = (flat - self.start[0]) / self.radius
        th = np.zeros_like(u)
        # At the cusp th - sin th ~ th^3 / 6 has no slope for Newton: start from the series there,
        # and leave the cusp itself (u = 0) at th = 0.
        moving = u > 1e-15
        if np.any(moving):
            um = u[moving]
            guess = np.where(um < 0.05, np.cbrt(6.0 * um), np.interp(um, _GUESS_U_CUSP, _GUESS_S))
            th[moving] = np.asarray(_cusp_solver(int(um.size))(guess, um)).ravel()
        worst = float(np.max(np.abs(th - np.sin(th) - u), initial=0.0))
        if not worst <= 1e-10:
            raise InfeasiblePlan("strategies", f"brachistochrone: theta did not converge (residual {worst:.3g})")
        return th.reshape(np.shape(x))

    def angle(self, x: np.ndarray) -> np.ndarray:
        """theta_b for each hip x [m], in [rad], from one batched CasADi solve."""
        if self.steep:
            return self._cusp_angle(x)  # theta_b is the angle from the cusp on both branches
        x = self._clip(x)
        flat = x.ravel()
        u = (self.end[0] - flat) / self.radius
        # Start Newton from a table of s + sin s: two or three steps then reach 1e-13.
        guess = np.interp(u, _GUESS_U, _GUESS_S)
        s = np.asarray(_inversion_solver(flat.size)(guess, u)).ravel()
        worst = float(np.max(np.abs(s + np.sin(s) - u), initial=0.0))
        if not worst <= 1e-10:
            raise InfeasiblePlan("strategies", f"brachistochrone: theta_b did not converge (residual {worst:.3g})")
        return (math.pi - s).reshape(x.shape)

    def height(self, x: np.ndarray) -> np.ndarray:
        if self.steep:
            return self.start[1] - self.radius * (1.0 - np.cos(self._cusp_angle(x)))
        return self.end[1] + self.radius * (1.0 + np.cos(self.angle(x)))

    def slope(self, x: np.ndarray) -> np.ndarray:
        if self.steep:
            # dz/dx = -sin th / (1 - cos th) = -cot(th / 2): vertical at the cusp.
            with np.errstate(divide="ignore"):
                return -1.0 / np.tan(0.5 * self._cusp_angle(x))
        # dz/dx = -sin(tb) / (1 - cos(tb)) = -tan(s / 2) with s = pi - tb.
        return -np.tan(0.5 * (math.pi - self.angle(x)))

    @property
    def parameters(self) -> dict[str, float]:
        if self.steep:
            return {"R": self.radius, "theta_H": 0.0, "theta_end": self.theta_end}
        return {"R": self.radius, "theta_H": self.theta_h}
