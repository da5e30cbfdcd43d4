"""How far a rigid-footed robot can carry its CoM over the rear foot while both feet are flat (IPOPT).

A rigid foot without a toe joint rolls about its toe once its heel rises: from then on the
support starts at the rear toe, and the full model's ZMP must stay ``margin`` ahead of it. A
plan can only keep it there if the CoM is there too, or is moving towards it fast enough (see
:attr:`WeightTransfer.crossing_speed`). Before the heel rises, both feet are flat, the trunk
upright: the rear ankle's dorsiflexion and the front leg's reach bound how far forward the hip,
and with it the CoM, can go. :func:`weight_transfer` finds that bound by optimisation; where it
lies behind the rear toe, the gait cannot hand the weight over quasi-statically on these stairs,
and where it lies behind the midpoint of the rear heel and toe (each with the margin), not from
rest over the rear foot either (:meth:`WeightTransfer.moving_gap`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from stairs.planning.full_model import GRAVITY
from stairs.planning.leg_limits import thigh_shank_angles
from stairs.planning.rest_pose import highest_rest
from stairs.planning.touch_down import front_ankle, pose_com
from stairs.robot.sagittal_geometry import SagittalGeometry
from stairs.robot.sagittal_mass import SagittalMass

if TYPE_CHECKING:
    from stairs.planning.planning_context import PlanningContext

__all__ = ["WeightTransfer", "transfer_note", "weight_transfer"]

_GRID = 0.002  # [m] spacing of the exhaustive grid over the hip (forward, height) IPOPT starts from
_PITCH_STEP = 0.05  # [rad] of the front foot's pitch on that grid
# [m] how far short the bound must fall for a refusal to say so: its optimum and its ceiling are
# a grid's polished by IPOPT, each certain to about the grid's spacing, not global maxima.
_SLACK = 0.005


@dataclass(frozen=True)
class WeightTransfer:
    """The farthest the CoM reaches over the rear foot with both feet flat on the stairs.

    Attributes:
        com: [m] the full model's CoM x ahead of the rear ankle at the best pose (negative:
            behind it).
        toe: [m] the rear toe ahead of the rear ankle: where the support starts once the rear
            heel rises.
        heel: [m] the rear heel behind the rear ankle: where the support starts before.
        hip: (forward, height) [m] of the hip at that pose, from the rear ankle and the rear sole.
        front_pitch: [rad] the front foot's pitch (toes down, about its toe on its tread) there.
        status: IPOPT's return status.
        grid_com: [m] the best of the exhaustive grid IPOPT started from (the independent check
            that the optimum is the global one, to the grid's spacing).
    """

    com: float
    toe: float
    heel: float
    hip: tuple[float, float]
    front_pitch: float
    status: str
    grid_com: float

    def gap(self, margin: float) -> float:
        """[m] how far the CoM falls short of ``margin`` ahead of the rear toe (<= 0: none)."""
        return self.toe + margin - self.com

    def crossing_speed(self, margin: float, height: float) -> float:
        """[m/s] the least forward speed the CoM needs as the rear heel rises, from the best
        pose, to pass ``margin`` ahead of the rear toe with the ZMP held there: the linear
        inverted pendulum of CoM ``height`` [m], whose capture point x + v/omega must reach it."""
        return max(0.0, self.gap(margin)) * math.sqrt(GRAVITY / height)

    def moving_gap(self, margin: float) -> float:
        """[m] how far the capture point falls short of ``margin`` ahead of the rear toe as the
        rear heel rises, at best, where the CoM has been at rest over the rear foot since the
        other foot last stood behind it (<= 0: none).

        The linear pendulum's capture point xi = x + v/omega moves as d(xi)/dt = omega (xi - p),
        with p, the ZMP, no further back than a = ``margin`` past the rear heel while that foot
        is the rearmost. While the CoM moves forward, u = xi - x >= 0 grows at omega (x - p) <=
        omega (x - a) while x - a grows at omega u, so (x - a)^2 - u^2 never falls: from rest
        (u = 0, x >= a) u <= x - a, and xi <= 2 X - a at the bound's X, for any constant pendulum
        height (omega), the rate of the centroidal angular momentum neglected."""
        farthest = 2.0 * self.com - (margin - self.heel)
        return self.toe + margin - farthest

    def unstopped_speed(self, margin: float, height: float) -> float:
        """[m/s] the least speed the CoM must have kept all along, where it has not stopped since
        the other foot last stood behind the rear one and still reaches the crossing speed at the
        bound's X (0: it need not): (x - a)^2 - u^2 never falls (:meth:`moving_gap`), so before
        u^2 >= gap^2 - (X - a)^2 + (x - a)^2, least where x = a, on the pendulum of CoM
        ``height`` [m]."""
        least = self.gap(margin) ** 2 - (self.com - (margin - self.heel)) ** 2
        return math.sqrt(max(0.0, least) * GRAVITY / height)


def weight_transfer(
    rise: float, tread: float, g: SagittalGeometry, landing: float, margin: float, ceiling: float = math.inf
) -> WeightTransfer:
    """The bound for stairs of ``rise`` x ``tread`` [m] and the robot's sagittal geometry ``g``
    (its mass measured): the hip (f, h) from the rear ankle and sole, both legs as thigh-shank
    chains (knees forward) from their real ankles, the rear foot flat on its tread, the front
    foot's toe on the next tread as the rear toe is on this one (the gait's periodic
    placement), pitched toes-down by at most ``landing`` [rad] (the gait lands it at that pitch
    and turns it flat while the rear heel is down); maximised: the full model's CoM x (the
    closed form of :class:`~stairs.robot.sagittal_mass.SagittalMass`, trunk upright) under the
    joints' own limits only (ankle pitch, knee between straight and its limit; none of the
    planner's margins) and the CoM ``margin`` [m] behind the front toe (where the support ends:
    ahead of it no ZMP holds the robot still either). The problem is not convex: IPOPT starts
    from the best pose of an exhaustive grid (2 mm, 0.05 rad in the front pitch), and the bound
    is the larger of the two."""
    import casadi as ca

    mass = g.mass
    if mass is None:
        raise ValueError("the weight transfer needs the robot's mass measured (SagittalGeometry.mass)")
    best = _grid(rise, tread, g, mass, landing, margin, ceiling)
    opti = ca.Opti()
    f, h, pitch = opti.variable(), opti.variable(), opti.variable()
    lean, back, lean_f, back_f = (opti.variable() for _ in range(4))
    ankle = (0.0, g.ankle_height)
    front = front_ankle(rise, tread, g, pitch, ca)
    for (ax, az), sl, bk, foot in ((ankle, lean, back, 0.0), (front, lean_f, back_f, pitch)):
        opti.subject_to(f - ax == g.shank * ca.sin(sl) - g.thigh * ca.sin(bk))
        opti.subject_to(h - az == g.shank * ca.cos(sl) + g.thigh * ca.cos(bk))
        opti.subject_to(opti.bounded(-g.ankle_plantarflexion, sl - foot, g.ankle_dorsiflexion))
        opti.subject_to(opti.bounded(0.0, sl + bk, g.knee_limit))
    opti.subject_to(opti.bounded(0.0, pitch, landing))
    if math.isfinite(ceiling):
        opti.subject_to(h <= ceiling)
    com = pose_com(g, mass, (f, h), (lean, lean_f), front, pitch, ca)
    opti.subject_to(com <= tread + g.foot_front - margin)
    opti.minimize(-com)
    bf, bh, bp = best[1]
    for var, value in ((f, bf), (h, bh), (pitch, bp)):
        opti.set_initial(var, value)
    for (ax, az), sl, bk in ((ankle, lean, back), (front_ankle(rise, tread, g, bp, np), lean_f, back_f)):
        s, k = thigh_shank_angles(np.array(bf - ax), np.array(bh - az), g, clip=True)
        opti.set_initial(sl, float(s))
        opti.set_initial(bk, float(k - s))
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes"})
    try:
        sol = opti.solve()
        status = str(opti.stats().get("return_status", ""))
        found = (float(sol.value(com)), (float(sol.value(f)), float(sol.value(h)), float(sol.value(pitch))))
    except RuntimeError:
        status, found = str(opti.stats().get("return_status", "failed")), best
    com_x, (fx, hz, p) = max(found, best, key=lambda c: c[0])
    return WeightTransfer(com_x, g.foot_front, g.foot_back, (fx, hz), p, status, best[0])


def _grid(
    rise: float, tread: float, g: SagittalGeometry, mass: SagittalMass, landing: float, margin: float, ceiling: float
) -> tuple[float, tuple[float, float, float]]:
    """The best CoM x [m] of the exhaustive grid, and its (f, h, pitch)."""
    reach = g.thigh + g.shank
    f = np.arange(-reach, reach + tread, _GRID)
    h = np.arange(g.ankle_height, min(g.ankle_height + reach, ceiling) + 1e-9, _GRID)
    ff, hh = np.meshgrid(f, h, indexing="ij")
    lean, knee = thigh_shank_angles(ff, hh - g.ankle_height, g)
    rear = (lean >= -g.ankle_plantarflexion) & (lean <= g.ankle_dorsiflexion) & (knee <= g.knee_limit)
    best: tuple[float, tuple[float, float, float]] = (-math.inf, (0.0, g.ankle_height, 0.0))
    for pitch in np.linspace(0.0, landing, 1 + math.ceil(landing / _PITCH_STEP)):
        front = front_ankle(rise, tread, g, float(pitch), np)
        lean_f, knee_f = thigh_shank_angles(ff - front[0], hh - front[1], g)
        ok = rear & (lean_f - pitch >= -g.ankle_plantarflexion) & (lean_f - pitch <= g.ankle_dorsiflexion)
        ok &= knee_f <= g.knee_limit  # NaN (out of reach) compares False
        if not ok.any():
            continue
        com = pose_com(g, mass, (ff, hh), (np.nan_to_num(lean), np.nan_to_num(lean_f)), front, float(pitch), np)
        com = np.where(ok & (com <= tread + g.foot_front - margin), com, -np.inf)
        i = np.unravel_index(int(np.argmax(com)), com.shape)
        if com[i] > best[0]:
            best = (float(com[i]), (float(ff[i]), float(hh[i]), float(pitch)))
    return best


def transfer_note(ctx: PlanningContext, margin: float) -> str | None:
    """Why a rigid-footed robot's balance failed, where :func:`weight_transfer` says so: its
    CoM cannot reach ``margin`` [m] past the rear toe before the rear heel must rise, with the
    front foot pitched at most its landing pitch and the hip no higher than its rest (the
    plan's, or the highest the rest problems hold: a step only lowers the hip from it), by more
    than _SLACK, and where the capture point from rest cannot reach there either
    (:meth:`WeightTransfer.moving_gap`, by more than _SLACK too), that it cannot moving; None
    where it can, or the robot's mass or foot says nothing."""
    g = ctx.robot.joint_geometry
    foot = ctx.config.foot
    if g is None or g.mass is None or not foot.rigid:
        return None
    landing = foot.landing().theta_b
    highest = highest_rest(ctx.stairs, ctx.legs, foot, ctx.config.timing, g, ctx.config.rest_over_foot)
    ceiling = max(ctx.initial.height, highest if highest is not None else -math.inf)
    bound = weight_transfer(ctx.stairs.rise, ctx.stairs.tread, g, landing, margin, ceiling)
    if bound.gap(margin) <= _SLACK or not math.isfinite(bound.com):  # no pose at all: the rest refuses that
        return None
    still = (
        f"with the rear foot flat, the front one on its tread (pitched at most {landing:g} rad, as it lands) and "
        f"the hip no higher than its highest rest ({ceiling:.3f} m), the full model's CoM reaches at most "
        f"{1e3 * bound.com:.1f} mm "
        f"ahead of the rear ankle (IPOPT: {bound.status}), {1e3 * bound.gap(margin):.1f} mm short of "
        f"{1e3 * margin:g} mm past the rear toe, where the support starts once the rear heel rises: the weight "
        "cannot be handed over standing still on these stairs"
    )
    if bound.moving_gap(margin) <= _SLACK:
        return f"{still} (docs/robots.md, weight transfer)"
    # The pendulum's height: the highest the CoM can be (the hip at its ceiling, the trunk's
    # CoM above it, upright), so that the least speed said is never overstated.
    since = ctx.config.timing.t3 - ctx.config.timing.t2 + foot.heel_hold
    speed = bound.unstopped_speed(margin, ceiling + g.mass.trunk.up)
    return (
        f"{still}, nor moving: from rest over the rear foot the linear pendulum's capture point reaches at most "
        f"{1e3 * (bound.toe + margin - bound.moving_gap(margin)):.1f} mm ahead of the rear ankle as the heel rises "
        f"({1e3 * bound.moving_gap(margin):.1f} mm short), and a CoM that has not stopped since the other foot "
        f"lifted off ({since:g} s before) would have had to keep {speed:.2f} m/s or more all along "
        f"({speed * since:.2f} m travelled in that time) (docs/robots.md, weight transfer)"
    )
