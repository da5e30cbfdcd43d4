"""Swing-foot trajectory: toe-foot lift-off, Bezier bridge, cycloid, and the reverse landing."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import casadi as ca
import numpy as np

from stairs.exceptions import InfeasiblePlan
from stairs.planning.gait_parameters import FootParameters, Timing
from stairs.planning.time_law import smoothstep, smoothstep_between
from stairs.robot.parameters import LegGeometry

__all__ = [
    "BRIDGE_LIFT", "DEGREE", "MIN_BRIDGE", "SwingPath", "bridge_control", "derive_theta_c0", "foot_points", "lift_off",
    "sole_return", "swing_angles",
]  # fmt: skip

MIN_BRIDGE = 1e-3
"""[m] shortest horizontal extent of the Bezier bridge that we accept."""

TWO_PI = 2.0 * math.pi

DEGREE = 7
"""Degree of the Bezier bridge: four points lift it, four join the cycloid."""

BRIDGE_LIFT = 0.75
"""Height of the bridge's lifting control points above its start, in bridge lengths. Measured
(circular, 500 Hz; least foot clearance [mm] / max |joint acc| [rad/s^2]) on 0.17 x 0.29,
0.15 x 0.30, 0.18 x 0.30, 0.16 x 0.27 m stairs: 0.5 gives 5.5/35, 10/35, 2.3/35, 3.0/35;
0.75 gives 6.0/36, 10/40, 2.7/36, 3.4/35; 1.0 gives 6.3/43, 10/47, 2.9/42, 3.7/39 (the paper's
C1 cubic: 5.9/38, 10/37, 3.3/38, 3.9/38 at 200 Hz). The swing's shape is solved per stair in
the stair-coverage work; this is its start."""


def lift_off(
    tau: np.ndarray, leg: LegGeometry, foot: FootParameters, timing: Timing
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Double-support lift-off of a foot that starts flat with its ankle at the origin.

    The toe tip T stays at ``(leg.foot, 0)``. The sole link turns about S up to theta_a by t1;
    during [t1, t2] the toe link turns about T up to theta_b while the sole link returns to
    level, halfway back at tp. Each angle follows a quintic with zero end velocity and
    acceleration (the sole's return through the time warp of :func:`sole_return`). The ankle
    follows from eq. 1-2 with absolute link angles. A rigid foot (``foot.rigid``) turns as one
    body about T, from flat at ``foot.heel_hold`` to theta_b at t2, on one quintic.

    Args:
        tau: times in [s] from the step's start, within [0, t2].

    Returns:
        (ankle (n, 2) in [m], theta_sole (n,), theta_toe (n,) in [rad]).
    """
    tau = np.asarray(tau, dtype=float)
    if foot.rigid:
        theta_toe = foot.theta_b * smoothstep_between(tau, foot.heel_hold, timing.t2)
        theta_sole = theta_toe
    else:
        rise = smoothstep_between(tau, 0.0, timing.t1)
        fall = smoothstep(sole_return(tau, timing))
        theta_sole = foot.theta_a * (rise - fall)
        theta_toe = foot.theta_b * smoothstep_between(tau, timing.t1, timing.t2)
    ankle = np.empty((tau.size, 2))
    ankle[:, 0] = leg.foot - leg.toe * np.cos(theta_toe) - leg.sole * np.cos(theta_sole)
    ankle[:, 1] = leg.toe * np.sin(theta_toe) + leg.sole * np.sin(theta_sole)
    return ankle, theta_sole, theta_toe


def swing_angles(s: np.ndarray, foot: FootParameters) -> tuple[np.ndarray, np.ndarray]:
    """Absolute sole and toe link angles (n,) [rad] of a swinging foot at path parameters ``s``
    in [0, 1]: its lift-off angles, turned to its landing angles (``foot.theta_l``) on a
    quintic of ``s``, which is flat at both ends: at touch-down the toe's drop from the turn,
    O((1 - s)^3), stays under the ankle's rise above its landing, O((1 - s)^2) on the
    cycloid's cusp (a linear turn put the toe into the tread just before touch-down)."""
    (sole0, toe0), (sole1, toe1) = _lifted(foot), _lifted(foot.landing())
    w = smoothstep(np.asarray(s, dtype=float))
    return sole0 + (sole1 - sole0) * w, toe0 + (toe1 - toe0) * w


def _lifted(foot: FootParameters) -> tuple[float, float]:
    """Sole and toe link angles [rad] at the end of :func:`lift_off` (t2): a rigid foot turned
    as one to theta_b; a toe-foot's sole back to level, its toe at theta_b."""
    return (foot.theta_b if foot.rigid else 0.0), foot.theta_b


def sole_return(tau: np.ndarray, timing: Timing) -> np.ndarray:
    """Progress in [0, 1] of the sole's return to level over [t1, t2], 1/2 at tp.

    ``u = a s + b s^2`` with ``s = (tau - t1) / (t2 - t1)``, ``u(1) = 1`` and ``u(s_p) = 1/2``
    (``s_p`` for tp). It is a smooth monotone warp (Timing checks ``s_p`` keeps ``u' > 0``),
    so the quintic of ``u`` keeps zero velocity and acceleration at t1 and t2.
    """
    s = np.clip((np.asarray(tau, dtype=float) - timing.t1) / (timing.t2 - timing.t1), 0.0, 1.0)
    sp = (timing.tp - timing.t1) / (timing.t2 - timing.t1)
    a = (0.5 - sp * sp) / (sp - sp * sp)
    return a * s + (1.0 - a) * s * s


def foot_points(ankle: np.ndarray, theta_sole: np.ndarray, theta_toe: np.ndarray, leg: LegGeometry) -> np.ndarray:
    """Polyline A, S, T of a foot, (n, 3, 2) in [m], from the ankle and absolute link angles."""
    sole = ankle + leg.sole * np.stack([np.cos(theta_sole), -np.sin(theta_sole)], axis=-1)
    toe = sole + leg.toe * np.stack([np.cos(theta_toe), -np.sin(theta_toe)], axis=-1)
    return np.stack([ankle, sole, toe], axis=1)


@lru_cache(maxsize=1)
def _theta_c0_solver() -> ca.Function:
    # Covered horizontal distance of the cycloid from theta_c0 to 2 pi equals the target.
    tc0 = ca.SX.sym("tc0")
    params = ca.SX.sym("p", 2)  # radius [m], distance [m]
    residual = params[0] * (TWO_PI - tc0 + ca.sin(tc0)) - params[1]
    return ca.rootfinder("theta_c0", "newton", ca.Function("f", [tc0, params], [residual]), {"abstol": 1e-14})


def derive_theta_c0(radius: float, distance: float) -> float:
    """Cycloid start parameter when the request leaves theta_c0 open (corrected eq. 5).

    The cycloid from theta_c0 to 2 pi covers ``distance`` [m] horizontally,
    ``r (2 pi - theta_c0 + sin theta_c0) = distance``, solved by CasADi; if ``distance``
    exceeds the half arch ``pi r`` the cycloid starts at its top, theta_c0 = pi.
    """
    if distance >= math.pi * radius:
        return math.pi
    # The covered distance decreases from pi r at pi to 0 at 2 pi, so a guess in the
    # middle of that interval lies in Newton's basin.
    guess = 1.5 * math.pi
    try:
        tc0 = float(_theta_c0_solver()(guess, ca.DM([radius, distance])))
    except RuntimeError as err:  # CasADi reports a failed Newton solve this way
        raise InfeasiblePlan("foot.theta_c0", f"deriving theta_c0 did not converge ({err})") from None
    if not (math.pi <= tc0 < 2 * math.pi and abs(radius * (TWO_PI - tc0 + math.sin(tc0)) - distance) <= 1e-9):
        raise InfeasiblePlan("foot.theta_c0", f"no cycloid start covers {distance:.4f} m with r = {radius:.4f} m")
    return tc0


def bridge_control(
    p0: tuple[Any, Any], landing: tuple[Any, Any], c0: Any, radius: Any, ops: Any, lift: float = BRIDGE_LIFT
) -> tuple[list[tuple[Any, Any]], Any]:
    """The bridge's control points P0..P7 and the blend parameter, for numbers (``ops`` =
    :mod:`math`) or CasADi expressions (``ops`` = :mod:`casadi`, to solve the swing's shape);
    ``lift`` is the height of P1..P3 above P0 in bridge lengths (:data:`BRIDGE_LIFT`).

    The cycloid of ``radius`` ends at ``landing`` at theta_c = 2 pi and starts at ``c0``; the
    path parameter is split between bridge and cycloid in proportion to their lengths (chord
    and arc), so the speed is even along the path.
    """
    sin, cos = ops.sin, ops.cos
    end = (landing[0] + radius * (c0 - sin(c0) - TWO_PI), landing[1] + radius * (1.0 - cos(c0)))
    bridge_length = ops.sqrt((end[0] - p0[0]) ** 2 + (end[1] - p0[1]) ** 2)
    cycloid_length = 4.0 * radius * (1.0 + cos(0.5 * c0))
    blend = bridge_length / (bridge_length + cycloid_length)
    # The cycloid's first three derivatives at theta_c0 per unit of path parameter.
    rate = (TWO_PI - c0) / (1.0 - blend)
    derivatives = (
        (radius * (1.0 - cos(c0)) * rate, radius * sin(c0) * rate),
        (radius * sin(c0) * rate**2, radius * cos(c0) * rate**2),
        (radius * cos(c0) * rate**3, -radius * sin(c0) * rate**3),
    )
    # The last four points match the cycloid's position, velocity, acceleration and jerk:
    # the blend is C3 (C2 is what a bounded jerk needs; C3 also makes the sampled jerk
    # converge there). The paper's cubic bridge matches the velocity only, and cannot match
    # the acceleration: with P2 level with P3 its end acceleration points down, as the
    # cycloid's does, only if P1 is below P3 ~ P0, and then the toe enters its tread. Near
    # its top the cycloid is concave, so the bridge reaches it from a little below; the
    # first points lift it first: P1 straight above P0 (the toe lifts off vertically).
    points = [end]  # P7, P6, ...
    for k, d in enumerate(derivatives, start=1):
        # d^k B / du^k at u = 1 is n! / (n - k)! * sum_i (-1)^i C(k, i) P_{n-i}: solve for P_{n-k}.
        scale = blend**k / math.perm(DEGREE, k)
        rest = [d[0] * scale, d[1] * scale]
        for i in range(k):
            w = (-1) ** i * math.comb(k, i)
            rest = [rest[0] - w * points[i][0], rest[1] - w * points[i][1]]
        points.append(((-1) ** k * rest[0], (-1) ** k * rest[1]))
    up = lift * bridge_length
    lifting = [(p0[0], p0[1] + up), (p0[0] + 0.5 * bridge_length, p0[1] + up), (p0[0] + bridge_length, p0[1] + up)]
    return [p0, *lifting, *points[::-1]], blend


@dataclass(frozen=True)
class SwingPath:
    """Single-support swing of the ankle from the end of lift-off to the landing touch-down.

    The path is a degree-7 Bezier bridge (P0..P7) followed by the cycloid of radius
    ``r = drop / 2`` from ``theta_c0`` to ``2 pi``, ending where the reverse landing starts.
    One quintic time law drives a path parameter over both pieces, so the ankle leaves and
    reaches rest with zero velocity and acceleration, and its velocity, acceleration and jerk
    are continuous at the blend (the paper's cubic bridge matches the velocity only).

    Attributes:
        control: (8, 2) Bezier control points in [m].
        radius: cycloid radius r in [m].
        theta_c0: cycloid parameter at the blend, in [rad].
        landing: (2,) ankle position where the cycloid ends (landing touch-down), in [m].
        blend: path parameter in (0, 1) where the bridge meets the cycloid.
    """

    control: np.ndarray
    radius: float
    theta_c0: float
    landing: np.ndarray
    blend: float

    @classmethod
    def between(
        cls,
        start: np.ndarray,
        end: np.ndarray,
        leg: LegGeometry,
        foot: FootParameters,
        timing: Timing,
        radius: float | None = None,
        lift: float = BRIDGE_LIFT,
    ) -> SwingPath:
        """Swing from a flat foot with its ankle at ``start`` to one with its ankle at ``end``.

        ``radius`` [m] is the cycloid's (the paper's ``drop / 2`` when None); a None
        ``foot.theta_c0`` is derived from the swing's length (corrected eq. 5); ``lift`` is the
        bridge's, in bridge lengths (:func:`bridge_control`).
        """
        offset, _, _ = lift_off(np.array([timing.t2]), leg, foot, timing)
        p0 = start + offset[0]
        landing = end + lift_off(np.array([timing.t2]), leg, foot.landing(), timing)[0][0]
        # The ankle's own travel: the feet's distance where the foot lands at its lift-off
        # pitch, less what a flatter landing pitch puts its ankle back.
        travel = float(landing[0] - p0[0])
        r = 0.5 * float(start[1] - end[1]) if radius is None else radius
        c0 = foot.theta_c0
        if c0 is None:
            c0 = derive_theta_c0(r, travel - float(offset[0, 0]))
        covered = r * (TWO_PI - c0 + math.sin(c0))
        if travel - covered < MIN_BRIDGE:
            raise InfeasiblePlan(
                "foot.theta_c0",
                f"the cycloid from theta_c0 = {c0:.4f} rad covers {covered:.4f} m but the swing is only "
                f"{travel:.4f} m long, leaving no room for the Bezier bridge; use a larger theta_c0 "
                "or null to derive it from the stairs",
            )
        control, blend = bridge_control(tuple(p0), tuple(landing), c0, r, math, lift)
        return cls(np.array(control, dtype=float), r, c0, landing, blend)

    def ankle(self, s: np.ndarray) -> np.ndarray:
        """Ankle positions (n, 2) in [m] at path parameters ``s`` in [0, 1]."""
        s = np.asarray(s, dtype=float)
        out = np.empty((s.size, 2))
        bridge = s < self.blend
        u = (s[bridge] / self.blend)[:, None]
        out[bridge] = sum(
            math.comb(DEGREE, i) * (1 - u) ** (DEGREE - i) * u**i * self.control[i] for i in range(DEGREE + 1)
        )
        tc = self.theta_c0 + (TWO_PI - self.theta_c0) * (s[~bridge] - self.blend) / (1.0 - self.blend)
        out[~bridge, 0] = self.landing[0] + self.radius * (tc - np.sin(tc) - TWO_PI)
        out[~bridge, 1] = self.landing[1] + self.radius * (1.0 - np.cos(tc))
        return out

    def cycloid_parameter(self, s: np.ndarray) -> np.ndarray:
        """theta_c at path parameters ``s`` (NaN on the bridge), in [rad]."""
        s = np.asarray(s, dtype=float)
        tc = self.theta_c0 + (TWO_PI - self.theta_c0) * (s - self.blend) / (1.0 - self.blend)
        return np.where(s < self.blend, np.nan, tc)
