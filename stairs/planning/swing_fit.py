"""The swing's shape solved for the stair it must clear: theta_c0 and the cycloid's radius, by CasADi."""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, replace
from typing import Any

import casadi as ca
import numpy as np

from stairs.exceptions import InfeasiblePlan
from stairs.planning.fit_cache import FitCache
from stairs.planning.gait import Step
from stairs.planning.gait_parameters import FootParameters, Timing
from stairs.planning.planar_clearance import foot_clearance
from stairs.planning.stairs import Stairs
from stairs.planning.swing import (
    BRIDGE_LIFT,
    DEGREE,
    MIN_BRIDGE,
    TWO_PI,
    SwingPath,
    bridge_control,
    derive_theta_c0,
    foot_points,
    lift_off,
    swing_angles,
)  # fmt: skip
from stairs.robot.parameters import LegGeometry

__all__ = ["CLEARANCE_MARGIN", "SwingShape", "fit_swing", "swing_clearance", "swing_notes"]

CLEARANCE_MARGIN = 0.01
"""Least distance [m] between the whole swinging foot (A-S-T) and the stairs: the toe's own
setback behind the nosing at lift-off, kept over the whole swing."""

_SAMPLES = 48  # per piece (bridge, cycloid) in the NLP; the exact check samples 2001 points
_GRID_SAMPLES = np.linspace(0.0, 1.0, 301)  # the starting grid's quicker look
_TOLERANCE = 1e-6  # [m] the exact check may fall short of the margin by this (the NLP's own tolerance)
_REFINE_ROUNDS = 6  # splits of the intervals the clearance bound leaves open
_SPLIT = 8  # sub-intervals per split
_BOUND_GAP = 1e-6  # [m] how far the bound may stay below the least sampled clearance (or the need)
_RADIUS_MAX = 8.0  # times the paper's drop / 2: a short steep tread needs a nearly vertical drop


@dataclass(frozen=True)
class SwingShape:
    """The swing's free parameters for one step.

    Attributes:
        theta_c0: cycloid parameter at the blend, in [rad].
        radius: cycloid radius, in [m].
        adapted: which of them differ from the request's (Table III's) values.
        clearance: least distance of the whole foot from the stairs over the swing, in [m].
        reference_clearance: the same with the request's values (negative: inside the stairs;
            None where they leave no room for the bridge); for a swing refitted to a hip, the
            clearance of the swing it replaced.
        lift: the bridge's lift, in bridge lengths (:data:`~stairs.planning.swing.BRIDGE_LIFT`
            but where a refit lowered it).
    """

    theta_c0: float
    radius: float
    adapted: tuple[str, ...]
    clearance: float
    reference_clearance: float | None
    lift: float = BRIDGE_LIFT


def swing_clearance(
    path: SwingPath, leg: LegGeometry, foot: FootParameters, stairs: Stairs, ignore: np.ndarray,
    s: np.ndarray | None = None, need: float = math.inf,
) -> float:  # fmt: skip
    """Least signed clearance [m] of the foot (its links at :func:`~stairs.planning.swing.swing_angles`)
    over the whole swing, not only at samples: the planner's planar check at path parameters
    ``s`` (2001 over [0, 1] by default), then a bound between them. No point of the foot moves
    farther than its ankle's chord ``L`` plus each link's length times the angle it turns
    (zero where the foot keeps its angles), so between samples ``d_i``, ``d_j`` its distance
    from the stairs is at least ``(d_i + d_j - L) / 2`` with that ``L``. Where
    that bound falls below the least sampled value the interval is split, a few rounds, and
    what remains of the bound is returned (a sparse grid let an ankle cut a nosing between two
    samples). ``ignore`` marks the outline segments it may touch. With ``need`` [m] the answer
    is exact only below it: intervals bound to stay above ``need`` are not split (a yes/no
    question costs less); the value returned is a lower bound of the clearance either way."""
    s = np.linspace(0.0, 1.0, 2001) if s is None else np.asarray(s, dtype=float)
    ankle, d = _clearance_at(path, leg, foot, stairs, ignore, s)
    ends = np.stack([s[:-1], s[1:]], axis=1)  # open intervals, (k, 2) path parameters
    da, db = d[:-1], d[1:]
    chord = _travel(ankle[1:] - ankle[:-1], s[:-1], s[1:], leg, foot)
    least = float(d.min())
    for _ in range(_REFINE_ROUNDS):
        bound = 0.5 * (da + db - chord)
        split = bound < min(least, need) - _BOUND_GAP
        if not split.any():
            return min(least, float(bound.min()))
        ends, bound = ends[split], bound[split]
        sub = ends[:, :1] + (ends[:, 1:] - ends[:, :1]) * np.linspace(0.0, 1.0, _SPLIT + 1)  # (k, _SPLIT + 1)
        ankle, d = _clearance_at(path, leg, foot, stairs, ignore, sub.ravel())
        ankle, d = ankle.reshape(*sub.shape, 2), d.reshape(sub.shape)
        least = min(least, float(d.min()))
        ends = np.stack([sub[:, :-1], sub[:, 1:]], axis=-1).reshape(-1, 2)
        da, db = d[:, :-1].ravel(), d[:, 1:].ravel()
        moved = (ankle[:, 1:] - ankle[:, :-1]).reshape(-1, 2)
        chord = _travel(moved, sub[:, :-1].ravel(), sub[:, 1:].ravel(), leg, foot)
    return min(least, float((0.5 * (da + db - chord)).min()))


def _travel(moved: np.ndarray, s0: np.ndarray, s1: np.ndarray, leg: LegGeometry, foot: FootParameters) -> np.ndarray:
    """The most any point of the foot moves [m] between path parameters ``s0`` and ``s1``
    (``moved``: the ankle's displacement, (k, 2)): the ankle's chord, plus each link's length
    times its turn (the toe tip's bound; the angles are monotone in ``s``, so a turn is their
    difference)."""
    sole0, toe0 = swing_angles(s0, foot)
    sole1, toe1 = swing_angles(s1, foot)
    return np.hypot(*moved.T) + leg.sole * np.abs(sole1 - sole0) + leg.toe * np.abs(toe1 - toe0)


def _clearance_at(
    path: SwingPath, leg: LegGeometry, foot: FootParameters, stairs: Stairs, ignore: np.ndarray, s: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """Ankle positions (n, 2) [m] and the foot's signed clearance (n,) [m] at path parameters ``s``."""
    ankle = path.ankle(s)
    points = foot_points(ankle, *swing_angles(s, foot), leg)
    mask = np.broadcast_to(ignore, (points.shape[0], ignore.size))
    return ankle, foot_clearance(points, stairs.profile(), stairs.surface(points[..., 0]), mask)


def fit_swing(
    start: np.ndarray,
    end: np.ndarray,
    leg: LegGeometry,
    foot: FootParameters,
    timing: Timing,
    stairs: Stairs,
    treads: tuple[int, int],
) -> SwingShape:
    """See :func:`_solve_swing`; solved once per swing geometry: kept in the process (steps and
    requests of the same stairs repeat it) and on disk for the next one (:class:`FitCache`)."""
    return _fit_swing(tuple(map(float, start)), tuple(map(float, end)), leg, foot, timing, stairs, treads)


@functools.lru_cache(maxsize=256)
def _fit_swing(*inputs: Any) -> SwingShape:
    """:func:`_solve_swing`'s answer for ``inputs``, from the disk cache where it is there."""
    cache = FitCache()
    key = cache.key(*inputs)
    found = cache.get(key)
    if found is not None:
        try:
            return SwingShape(**{**found, "adapted": tuple(found["adapted"])})
        except (TypeError, KeyError):
            pass  # a file of another shape: fitted again and replaced
    shape = _solve_swing(*inputs)
    cache.put(key, dataclasses.asdict(shape))
    return shape


def _solve_swing(
    start_xz: tuple[float, ...],
    end_xz: tuple[float, ...],
    leg: LegGeometry,
    foot: FootParameters,
    timing: Timing,
    stairs: Stairs,
    treads: tuple[int, int],
) -> SwingShape:
    """The request's swing (theta_c0, radius drop / 2) where it clears the stairs by
    :data:`CLEARANCE_MARGIN`; else the nearest (theta_c0, radius) that does, by CasADi (IPOPT,
    the foot's distance from every nosing, riser and tread it passes as constraints at sampled
    path points). ``treads`` are the tread it leaves and the one it lands on (touched by design).

    Raises:
        InfeasiblePlan: on ``stairs`` when no shape clears the stairs, with the best clearance.
    """
    start, end = np.array(start_xz), np.array(end_xz)
    offset = lift_off(np.array([timing.t2]), leg, foot, timing)[0]
    landing = lift_off(np.array([timing.t2]), leg, foot.landing(), timing)[0]
    drop = float(start[1] - end[1])
    travel = float(end[0] + landing[0, 0] - start[0] - offset[0, 0])  # the ankle's, as SwingPath.between has it
    r_ref = 0.5 * drop
    c0_ref = foot.theta_c0 if foot.theta_c0 is not None else derive_theta_c0(r_ref, travel - float(offset[0, 0]))
    segments = stairs.profile().shape[0] - 1
    ignore = np.zeros(segments, dtype=bool)
    ignore[[2 * treads[0], 2 * treads[1]]] = True
    reference = None
    try:
        path = SwingPath.between(start, end, leg, replace(foot, theta_c0=c0_ref), timing)
        reference = swing_clearance(path, leg, foot, stairs, ignore, need=CLEARANCE_MARGIN)
    except InfeasiblePlan:  # Table III's theta_c0 leaves no room for the bridge here
        pass
    if reference is not None and reference >= CLEARANCE_MARGIN - _TOLERANCE:
        return SwingShape(c0_ref, r_ref, (), reference, reference)
    # The NLP sees the foot at sampled path points; where the exact check finds it nearer
    # between them, ask the NLP for that much more.
    ask = CLEARANCE_MARGIN + 5e-4
    bridge = max(MIN_BRIDGE, float(offset[0, 0])) + 1e-6  # the bridge covers at least the ankle's own lift-off travel
    guess = _scan(start, end, leg, foot, timing, stairs, ignore, (c0_ref, r_ref), travel - bridge)
    nlp = _SwingNLP(start + offset[0], end + landing[0], leg, foot, stairs, ignore, (c0_ref, r_ref), travel - bridge)
    for _ in range(4):
        c0, r = nlp.solve(guess, ask)
        path = SwingPath.between(start, end, leg, replace(foot, theta_c0=c0), timing, radius=r)
        clearance = swing_clearance(path, leg, foot, stairs, ignore, need=CLEARANCE_MARGIN)
        if clearance >= CLEARANCE_MARGIN - _TOLERANCE:
            break
        ask += CLEARANCE_MARGIN - clearance + 2e-4
    else:
        # IPOPT's shapes keep missing the margin between its samples: the grid's own shape, if
        # it clears at the full check, is the answer (not the nearest, but clear).
        c0, r = guess
        path = SwingPath.between(start, end, leg, replace(foot, theta_c0=c0), timing, radius=r)
        clearance = swing_clearance(path, leg, foot, stairs, ignore, need=CLEARANCE_MARGIN)
        if clearance < CLEARANCE_MARGIN - _TOLERANCE:
            raise InfeasiblePlan(
                "stairs",
                f"no swing of theta_c0 in [pi, 2 pi) and cycloid radius up to {_RADIUS_MAX * r_ref:.4f} m keeps the "
                f"foot {CLEARANCE_MARGIN} m from the stairs: the best found, theta_c0 = {c0:.4f} rad and radius "
                f"{r:.4f} m, leaves {clearance:.4f} m",
            )
    adapted = tuple(n for n, v, ref in (("theta_c0", c0, c0_ref), ("radius", r, r_ref)) if abs(v - ref) > 1e-9)
    return SwingShape(c0, r, adapted, clearance, reference)


def _point_segment_sq(px: ca.SX, pz: ca.SX, ax: ca.SX, az: ca.SX, bx: ca.SX, bz: ca.SX) -> ca.SX:
    """Squared distances from points p to segments a-b, elementwise over CasADi vectors (any of
    them may be constants)."""
    abx, abz = bx - ax, bz - az
    apx, apz = px - ax, pz - az
    u = ca.fmin(ca.fmax((apx * abx + apz * abz) / (abx * abx + abz * abz + 1e-12), 0.0), 1.0)
    return (apx - u * abx) ** 2 + (apz - u * abz) ** 2


def _scan(
    start: np.ndarray, end: np.ndarray, leg: LegGeometry, foot: FootParameters, timing: Timing, stairs: Stairs,
    ignore: np.ndarray, ref: tuple[float, float], reach: float,
) -> tuple[float, float]:  # fmt: skip
    """IPOPT is local and the clearance constraints are not convex: start it from the shape
    nearest ``ref`` on a grid that clears the stairs by the margin (a coarse grid first, a fine
    one where the coarse finds none; the best one found where neither does). Raises
    InfeasiblePlan when no grid shape comes within 5 mm of it."""
    c0_ref, r_ref = ref
    best, nearest = (-math.inf, ref), (math.inf, ref)
    coarse = (
        r_ref * np.array([0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.5, 8.0]),
        np.linspace(math.pi, TWO_PI - 0.05, 16),
    )
    fine = (r_ref * np.linspace(0.75, _RADIUS_MAX, 30), np.linspace(math.pi, TWO_PI - 0.05, 48))
    for radii, angles_c0 in (coarse, fine):
        for r in radii:
            for c0 in angles_c0:
                if r * (TWO_PI - c0 + math.sin(c0)) > reach:
                    continue
                path = SwingPath.between(start, end, leg, replace(foot, theta_c0=float(c0)), timing, radius=float(r))
                clearance = swing_clearance(path, leg, foot, stairs, ignore, _GRID_SAMPLES, CLEARANCE_MARGIN)
                cost = (c0 - c0_ref) ** 2 + ((r - r_ref) / r_ref) ** 2
                if clearance > best[0]:
                    best = (clearance, (float(c0), float(r)))
                if clearance >= CLEARANCE_MARGIN - _TOLERANCE and cost < nearest[0]:
                    nearest = (cost, (float(c0), float(r)))
        if math.isfinite(nearest[0]):
            break
    if math.isfinite(nearest[0]):
        return nearest[1]
    if best[0] < CLEARANCE_MARGIN - 5e-3:
        c0, r = best[1]
        raise InfeasiblePlan(
            "stairs",
            f"no swing keeps the foot {CLEARANCE_MARGIN} m from the stairs: over theta_c0 in [pi, 2 pi) and "
            f"cycloid radius {0.75 * r_ref:.4f}-{_RADIUS_MAX * r_ref:.4f} m the best, theta_c0 = {c0:.4f} rad "
            f"and radius {r:.4f} m, leaves {best[0]:.4f} m",
        )
    return best[1]


class _SwingNLP:
    """The swing-shape NLP of one swing, built once: minimise the distance of (theta_c0, radius)
    from the request's, the cycloid covering at most ``reach`` [m], every sampled foot point
    ``margin`` from the stair segments it may not touch and every stair corner ``margin`` from
    the foot's links (vectorised over the samples)."""

    def __init__(
        self, p0: np.ndarray, landing: np.ndarray, leg: LegGeometry, foot: FootParameters, stairs: Stairs,
        ignore: np.ndarray, ref: tuple[float, float], reach: float,
    ) -> None:  # fmt: skip
        c0, r = ca.SX.sym("c0"), ca.SX.sym("r")
        control, blend = bridge_control(
            (float(p0[0]), float(p0[1])), (float(landing[0]), float(landing[1])), c0, r, ca
        )  # fmt: skip
        u = np.linspace(0.0, 1.0, _SAMPLES)[1:]  # the bridge's start is the lift-off end, at rest
        bernstein = np.array([math.comb(DEGREE, i) * (1 - u) ** (DEGREE - i) * u**i for i in range(DEGREE + 1)]).T
        cx = ca.vertcat(*[p[0] for p in control])
        cz = ca.vertcat(*[p[1] for p in control])
        v = np.linspace(0.0, 1.0, _SAMPLES)[1:-1]
        tc = c0 + (TWO_PI - c0) * ca.DM(v)
        ax = ca.vertcat(ca.mtimes(ca.DM(bernstein), cx), landing[0] + r * (tc - ca.sin(tc) - TWO_PI))
        az = ca.vertcat(ca.mtimes(ca.DM(bernstein), cz), landing[1] + r * (1 - ca.cos(tc)))
        # Samples beside a touch by design (the toe 1 cm from a nosing at lift-off and landing).
        self.near_end = np.concatenate([u < 0.15, v > 0.85])
        # The links' angles at each sample's path parameter (the bridge's u and the cycloid's v
        # mapped through the blend, which moves with the shape): swing_angles, in CasADi.
        path_s = ca.vertcat(ca.DM(u) * blend, blend + ca.DM(v) * (1 - blend))
        turn = path_s**3 * (10 + path_s * (-15 + 6 * path_s))
        (sole0, sole1), (toe0, toe1) = swing_angles(np.array([0.0, 1.0]), foot)
        sole = float(sole0) + float(sole1 - sole0) * turn
        toe = float(toe0) + float(toe1 - toe0) * turn
        ds = (leg.sole * ca.cos(sole), -leg.sole * ca.sin(sole))
        dt = (ds[0] + leg.toe * ca.cos(toe), ds[1] - leg.toe * ca.sin(toe))
        points = ((ax, az), (ax + ds[0], az + ds[1]), (ax + dt[0], az + dt[1]))
        profile = stairs.profile()
        lo, hi = float(p0[0]) - 0.05, float(landing[0]) + leg.foot + 0.05
        m = profile.shape[0]
        kept = [
            k for k in range(m - 1)
            if not ignore[k] and max(profile[k : k + 2, 0]) >= lo and min(profile[k : k + 2, 0]) <= hi
        ]  # fmt: skip
        corners = [k for k in range(m) if lo <= profile[k, 0] <= hi
                   and not ((k == 0 or ignore[k - 1]) and (k == m - 1 or ignore[k]))]  # fmt: skip
        g = [_point_segment_sq(px, pz, *profile[k], *profile[k + 1]) for px, pz in points for k in kept]
        g += [
            _point_segment_sq(profile[k, 0], profile[k, 1], *points[i], *points[i + 1]) for k in corners for i in (0, 1)
        ]
        self.blocks = len(g)
        room = reach - r * (TWO_PI - c0 + ca.sin(c0))  # the bridge goes forward
        self.ref = ref
        c0_ref, r_ref = ref
        objective = (c0 - c0_ref) ** 2 + ((r - r_ref) / r_ref) ** 2
        nlp = {"x": ca.vertcat(c0, r), "f": objective, "g": ca.vertcat(room, *g)}
        options: dict[str, Any] = {
            "ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.max_iter": 100,
            "ipopt.tol": 1e-10, "ipopt.bound_relax_factor": 0.0,
            # Exact Hessians of the thousands of clearance constraints cost seconds per solve.
            "ipopt.hessian_approximation": "limited-memory",
        }  # fmt: skip
        self.solver = ca.nlpsol("swing", "ipopt", nlp, options)

    def solve(self, guess: tuple[float, float], margin: float) -> tuple[float, float]:
        """The shape nearest the request's that keeps the sampled foot ``margin`` [m] clear
        (the touches by design only :data:`CLEARANCE_MARGIN`); ``guess`` where IPOPT fails."""
        per_block = np.where(self.near_end, CLEARANCE_MARGIN, margin) ** 2
        lbg = np.concatenate([[0.0], np.tile(per_block, self.blocks)])
        r_ref = self.ref[1]
        sol = self.solver(
            x0=guess, lbx=[math.pi, 0.5 * r_ref], ubx=[TWO_PI - 0.05, _RADIUS_MAX * r_ref], lbg=lbg, ubg=ca.inf
        )
        if not self.solver.stats()["success"]:
            return guess  # the grid's shape clears the stairs; IPOPT could not bring it nearer the request's
        x = np.asarray(sol["x"]).ravel()
        return min(max(float(x[0]), math.pi), TWO_PI - 0.05), float(x[1])


def swing_notes(shapes: tuple[SwingShape, ...], steps: list[Step]) -> list[str]:
    """One warning per swing geometry whose shape (one per step, ``FeetTrajectory.shapes``) was
    adapted to the stairs."""
    notes: list[str] = []
    seen: set[tuple[float, float]] = set()
    for step, shape in zip(steps, shapes, strict=True):
        key = (round(shape.theta_c0, 6), round(shape.radius, 6))
        if not shape.adapted or key in seen:
            continue
        seen.add(key)
        before = (
            "leave no room for the bridge" if shape.reference_clearance is None
            else f"keep it {shape.reference_clearance:.4f} m from them"
        )  # fmt: skip
        notes.append(
            f"swing of step {step.index} (leg {step.swing_leg}, tread {step.swing_from} to {step.swing_to}): "
            f"theta_c0 {shape.theta_c0:.4f} rad and cycloid radius {shape.radius:.4f} m, adapted so that the whole "
            f"foot clears the stairs by {shape.clearance:.4f} m (the request's values {before})"
        )
    return notes
