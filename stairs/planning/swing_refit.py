"""Swings refitted to one strategy's hip, where under it the swinging leg would fold past its
knee's limit or turn its ankle past its pitch limits (a short leg under a low hip: G1's)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np

from stairs.exceptions import InfeasiblePlan
from stairs.planning.feet import FeetTrajectory, retimed_cycloid
from stairs.planning.full_model import real_ankles
from stairs.planning.gait import Step
from stairs.planning.leg_limits import ANKLE_ROOM
from stairs.planning.planar_clearance import foot_clearance
from stairs.planning.planning_context import PlanningContext
from stairs.planning.swing import BRIDGE_LIFT, SwingPath, foot_points
from stairs.planning.swing_fit import CLEARANCE_MARGIN, SwingShape
from stairs.planning.swing_pitch import held_pitch, leg_angles
from stairs.planning.time_law import smoothstep
from stairs.robot.sagittal_geometry import SagittalGeometry

__all__ = ["KNEE_ROOM", "LIFTS", "Refit", "refit_swings"]

KNEE_ROOM = 0.02
"""[rad] a refitted swing keeps its knee this far inside the joint's limit (the whole-body IK
stops at the limit itself)."""

LIFTS = (BRIDGE_LIFT, 0.6, 0.45, 0.3, 0.2, 0.1)
"""The bridge lifts [bridge lengths] a refit tries, the paper-like one first."""

_SCREEN = 0.01  # [s] candidates are screened on samples this far apart, then confirmed on all
_REFINE_WITHIN = 0.02  # [rad or m] the finer grid is searched only where the coarse one came this near


@dataclass(frozen=True)
class _Swing:
    """One step's swing as sampled: rows ``a`` (the last lift-off sample) to ``b`` (the first
    landing one) inclusive, their times [s] and swing path parameters."""

    step: Step
    rows: np.ndarray
    t: np.ndarray
    s: np.ndarray


class Refit(NamedTuple):
    """What :func:`refit_swings` made of a strategy's feet.

    Attributes:
        feet: the feet to plan with (the context's own where nothing was refitted).
        notes: one warning per swing refitted.
        misses: per swing that breaks its leg's limits and that no shape holds (kept as it
            was), what the nearest shape breaks: a refusal later on adds it to its reason.
    """

    feet: FeetTrajectory
    notes: list[str]
    misses: list[str]


def refit_swings(ctx: PlanningContext, hip: np.ndarray, name: str) -> Refit:
    """The feet of ``ctx`` for the hip path ``hip`` (n, 2) [m] of strategy ``name``: every
    swing whose leg keeps its knee :data:`KNEE_ROOM` inside its limit and its ankle
    :data:`~stairs.planning.leg_limits.ANKLE_ROOM` inside its pitch limits as planned is
    kept (for every robot and stair set that planned before, all of them); any other is
    replaced by the nearest shape (theta_c0, cycloid radius, bridge lift from
    :data:`LIFTS`) that keeps them, with the foot's pitch turned with the shank where its own
    law would not (:func:`~stairs.planning.swing_pitch.held_pitch`) and the foot
    :data:`~stairs.planning.swing_fit.CLEARANCE_MARGIN` clear of the stairs. Only a real
    robot's rigid foot is refitted (the paper's legs have no such limits).

    Where no shape of the grid keeps them, the swing stays as it was and ``misses`` says
    which step's swing, the constraint its nearest shape breaks, by how much and when (the
    whole-body IK or the clearance check then refuses the plan in its own words, with its
    hints, or plans it where the swing keeps the joints' limits but not the rooms).
    """
    g = ctx.robot.joint_geometry
    if g is None or not ctx.config.foot.rigid:
        return Refit(ctx.feet, [], [])
    feet = ctx.feet
    ankle, sole = feet.ankle.copy(), feet.sole.copy()
    swings, shapes = list(feet.swings), list(feet.shapes)
    events = feet.events
    notes: list[str] = []
    misses: list[str] = []
    for k, swing in enumerate(_swings(ctx)):
        w = swing.step.swing_leg - 1
        rows, h = swing.rows, hip[swing.rows]
        inner = slice(1, -1)  # the ends are the lift-off's and the landing's: no swing changes them
        if _breaks(feet.ankle[w, rows][inner], feet.sole[w, rows][inner], h[inner], g)[0] <= 0.0:
            continue
        try:
            path, lift, pitch, clearance = _refit(ctx, swing, h, g, shapes[k])
        except InfeasiblePlan as err:
            misses.append(f"{name}: {err.reason}")
            continue
        ankle[w, rows[1:-1]] = path.ankle(swing.s[1:-1])
        sole[w, rows[1:-1]] = pitch[1:-1]
        events = retimed_cycloid(events, swing.step, swings[k], path, ctx.config.timing)
        swings[k] = path
        changed = {"theta_c0": path.theta_c0 - shapes[k].theta_c0, "radius": path.radius - shapes[k].radius}
        adapted = tuple(n for n, d in changed.items() if abs(d) > 1e-9) + (("lift",) if lift != BRIDGE_LIFT else ())
        shapes[k] = SwingShape(path.theta_c0, path.radius, adapted + ("pitch",), clearance, shapes[k].clearance, lift)
        notes.append(
            f"{name}: swing of step {swing.step.index} (leg {swing.step.swing_leg}) refitted to this hip: theta_c0 "
            f"{path.theta_c0:.4f} rad, cycloid radius {path.radius:.4f} m, bridge lift {lift:g} bridge lengths, the "
            f"foot's pitch following the shank, so that the leg keeps its knee {KNEE_ROOM} rad and its ankle "
            f"{ANKLE_ROOM} rad inside their limits (the foot {clearance:.4f} m clear of the stairs)"
        )
    if not notes:
        return Refit(feet, [], misses)
    refitted = replace(
        feet, ankle=ankle, sole=sole, toe=sole.copy(), swings=tuple(swings), shapes=tuple(shapes), events=events
    )
    return Refit(refitted, notes, misses)


def _swings(ctx: PlanningContext) -> list[_Swing]:
    """Each step's swing rows, bracketed by the last lift-off and the first landing sample."""
    timing, t = ctx.config.timing, ctx.t
    out = []
    for k, step in enumerate(ctx.steps):
        tau = t - k * timing.t3
        inside = np.flatnonzero((tau > timing.t2) & (tau < timing.t3))
        rows = np.concatenate([[inside[0] - 1], inside, [inside[-1] + 1]])
        s = smoothstep((tau[rows] - timing.t2) / (timing.t3 - timing.t2))
        out.append(_Swing(step, rows, t[rows], s))
    return out


def _breaks(a: np.ndarray, pitch: np.ndarray, hip: np.ndarray, g: SagittalGeometry) -> tuple[float, int, str]:
    """The largest excess [rad] of the leg over its knee's and ankle's limits less their room
    (negative: all held), its sample and the constraint, with the foot's sole point at ``a``
    (m, 2) [m] pitched ``pitch`` (m,) [rad] under the hip ``hip`` (m, 2) [m]."""
    lean, knee = leg_angles(a, pitch, hip, g)
    ankle = lean - pitch
    reach = np.hypot(*(hip - real_ankles(a, pitch, g.ankle_height)).T) - (g.thigh + g.shank)
    families = {
        "knee bend": knee - (g.knee_limit - KNEE_ROOM),
        "ankle dorsiflexion": ankle - (g.ankle_dorsiflexion - ANKLE_ROOM),
        "ankle plantar flexion": -ankle - (g.ankle_plantarflexion - ANKLE_ROOM),
        "reach": reach,
    }
    worst = max(families, key=lambda f: float(np.max(families[f])))
    i = int(np.argmax(families[worst]))
    return float(families[worst][i]), i, worst


@dataclass(frozen=True)
class _Candidate:
    """One shape tried: how far it is from holding (``score`` [rad or m], <= 0 holds), the
    constraint and instant that bind, and what it would plan."""

    score: float
    binds: str
    time: float
    shape: tuple[float, float, float]
    path: SwingPath | None = None
    pitch: np.ndarray | None = None
    clearance: float = -math.inf


class _Refit:
    """The grid of shapes around a swing's fitted one, evaluated under one hip path."""

    def __init__(self, ctx: PlanningContext, swing: _Swing, hip: np.ndarray, g: SagittalGeometry) -> None:
        self.ctx, self.swing, self.hip, self.g = ctx, swing, hip, g
        step = swing.step
        self.leg = ctx.legs[step.swing_leg - 1]
        self.origin, self.target = ctx.stairs.ankle(step.swing_from), ctx.stairs.ankle(step.swing_to)
        self.profile = ctx.stairs.profile()
        self.ignore = np.zeros(self.profile.shape[0] - 1, dtype=bool)
        self.ignore[[2 * step.swing_from, 2 * step.swing_to]] = True
        self.pitch = ctx.feet.sole[step.swing_leg - 1, swing.rows]  # the foot's own law: the time law is kept

    def evaluate(self, c0: float, r: float, lift: float, every: int = 1) -> _Candidate:
        """The shape (theta_c0 [rad], radius [m], lift) on every ``every``-th inner sample (its
        pitch at the swing's rows where ``every`` is 1)."""
        ctx, swing, g = self.ctx, self.swing, self.g
        try:
            path = SwingPath.between(
                self.origin, self.target, self.leg, replace(ctx.config.foot, theta_c0=c0), ctx.config.timing,
                radius=r, lift=lift,
            )  # fmt: skip
        except InfeasiblePlan:  # no room for the bridge
            return _Candidate(math.inf, "bridge", float(swing.t[0]), (c0, r, lift))
        # The ends (the lift-off's and the landing's) stay: the pitch's blend starts from them.
        n = swing.rows.size
        idx = np.unique(np.concatenate([[0], np.arange(1, n - 1, every), [n - 1]]))
        a = ctx.feet.ankle[swing.step.swing_leg - 1, swing.rows[idx]].copy()
        a[1:-1] = path.ankle(swing.s[idx[1:-1]])
        t, hip = swing.t[idx], self.hip[idx]
        pitch = held_pitch(a, self.pitch[idx], hip, t, g)
        inner = slice(1, -1)
        excess, i, binds = _breaks(a[inner], pitch[inner], hip[inner], g)
        points = foot_points(a[inner], pitch[inner], pitch[inner], self.leg)
        # The real heel too: under a low hip the foot passes close behind the nosing it left.
        back = ctx.robot.heel * np.stack([np.cos(pitch[inner]), -np.sin(pitch[inner])], axis=-1)
        points = np.concatenate([(a[inner] - back)[:, None], points], axis=1)
        mask = np.broadcast_to(self.ignore, (points.shape[0], self.ignore.size))
        clearance = foot_clearance(points, self.profile, ctx.stairs.surface(points[..., 0]), mask)
        short = CLEARANCE_MARGIN - 1e-6 - clearance
        if float(short.max()) > excess:
            i, binds, excess = int(np.argmax(short)), "clearance from the stairs", float(short.max())
        t_bind = float(t[inner][i])
        return _Candidate(excess, binds, t_bind, (c0, r, lift), path, pitch, float(clearance.min()))


def _refit(
    ctx: PlanningContext, swing: _Swing, hip: np.ndarray, g: SagittalGeometry, fitted: SwingShape
) -> tuple[SwingPath, float, np.ndarray, float]:
    """The nearest shape to ``fitted`` that holds the leg and clears the stairs, on a grid
    (theta_c0 over [pi, 2 pi), radii 0.75-4 times the fitted one, :data:`LIFTS`) and, where
    none of it does, on a finer grid around the five nearest to holding: its path, lift, the
    pitch at the swing's rows and its clearance [m]. (A coarse grid that misses by more than
    ``_REFINE_WITHIN``, G1's 0.12 m rises by 0.1-0.6 rad, is not refined: a refusal costs less.)"""
    refit = _Refit(ctx, swing, hip, g)

    def cost(shape: tuple[float, float, float]) -> float:
        c0, r, lift = shape
        return (
            (c0 - fitted.theta_c0) ** 2
            + ((r - fitted.radius) / fitted.radius) ** 2
            + ((lift - BRIDGE_LIFT) / BRIDGE_LIFT) ** 2
        )

    c0s = np.union1d(np.linspace(math.pi, 2 * math.pi - 0.05, 16), [fitted.theta_c0])
    radii = fitted.radius * np.array([0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0])
    grid = sorted(((float(c0), float(r), lift) for c0 in c0s for r in radii for lift in LIFTS), key=cost)
    tried: list[_Candidate] = []
    every = max(1, round(_SCREEN * ctx.config.rate_hz))
    for shapes in (grid, None):
        top = BRIDGE_LIFT  # a refit lowers the bridge, never raises it
        if shapes is None:  # around the nearest to holding, finer, where they come near it
            best = sorted(tried, key=lambda c: c.score)[:5]
            if best[0].score > _REFINE_WITHIN:
                break
            shapes = sorted(
                {
                    (min(max(c0 + dc, math.pi), 2 * math.pi - 0.05), r * (1 + dr), min(max(lift + dl, 0.05), top))
                    for c0, r, lift in (c.shape for c in best)
                    for dc in np.linspace(-0.1, 0.1, 7) for dr in np.linspace(-0.1, 0.1, 7) for dl in (-0.05, 0.0, 0.05)
                },
                key=cost,
            )  # fmt: skip
        for shape in shapes:
            screened = refit.evaluate(*shape, every=every)
            tried.append(screened)
            if screened.score > 0.0:
                continue
            full = refit.evaluate(*shape)
            if full.score <= 0.0 and full.path is not None and full.pitch is not None:
                return full.path, shape[2], full.pitch, full.clearance
    nearest = min(tried, key=lambda c: c.score)
    step = swing.step
    raise InfeasiblePlan(
        "stairs",
        f"the swing of leg {step.swing_leg} (step {step.index}, tread {step.swing_from} to {step.swing_to}) cannot "
        f"keep its knee {KNEE_ROOM} rad and its ankle {ANKLE_ROOM} rad inside their limits under this hip path "
        f"with the foot {CLEARANCE_MARGIN} m clear of the stairs: of {len(tried)} shapes (theta_c0, cycloid radius, "
        f"bridge lift) the nearest to it, theta_c0 {nearest.shape[0]:.4f} rad, radius {nearest.shape[1]:.4f} m, "
        f"lift {nearest.shape[2]:.3g}, breaks its {nearest.binds} by {nearest.score:.4f} (rad, m for reach and "
        f"clearance) at t = {nearest.time:.4f} s",
    )
