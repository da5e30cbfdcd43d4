"""The ``multibody`` balance of one hip strategy: its hip path moved until the full model's ZMP
is BALANCE_MARGIN inside the feet, the rest lowered where the legs stop it, or a refusal."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from stairs.exceptions import ContactLost, InfeasiblePlan, RobotCannotFollow, TargetOutOfReach, Unbalanced
from stairs.planning.balance import BALANCE_MARGIN, BalanceReport, balance_hip
from stairs.planning.contact_forces import ContactForces
from stairs.planning.full_model import GRAVITY, ground_plane
from stairs.planning.hip_motion import HipMotion, HipPose
from stairs.planning.lateral_balance import LateralBalance, balance_lateral
from stairs.planning.leg_limits import LegLimits
from stairs.planning.metrics import support_interval
from stairs.planning.planning_context import PlanningContext
from stairs.planning.strategy_body import StrategyBody, hip_path, multibody, strategy_body
from stairs.planning.support_region import support_region
from stairs.planning.weight_transfer import transfer_note

__all__ = ["BALANCE_LOWERING", "balanced", "balanced_in_3d"]

BALANCE_LOWERING = 0.06
"""Most the ``multibody`` balance lowers the hip's rest height [m] to find a balanced path."""

_LOWERING_STEP = 0.015  # [m] per try
_ROUNDS = 2  # sagittal and lateral balances in turn, at most, after the first of each


_Balanced = tuple[HipMotion, StrategyBody, np.ndarray, np.ndarray, BalanceReport]


def balanced(
    name: str, ctx: PlanningContext, motion: HipMotion, pose: HipPose
) -> tuple[HipMotion, HipPose, StrategyBody, np.ndarray, np.ndarray, BalanceReport]:
    """The one-mass plan ``motion`` balanced (:func:`_balance`), and where the legs' reach or
    joints stop it, again with the hip's rest height lowered (the strategy's curve kept: it is
    the adaptive height's lever, and a lower hip leaves the legs room to move forward and back),
    up to BALANCE_LOWERING in all: the path, rest, body, CoM (n, 3) and multibody ZMP x (n,) [m]
    and the report. Raises where the legs cannot follow the one-mass plan on the coarse samples
    (as ``lipm`` refuses it, see :func:`_first`), ContactLost where an attempt's feet would pull
    on the stairs, or the refusal of the attempt that came closest."""
    attempt: _Balanced | InfeasiblePlan | None = _first(name, ctx, motion)
    lowered = 0.0
    # What to refuse with when no height works: the attempt that came closest to the margin
    # (its constraint named), else the first failure.
    closest: Unbalanced | None = None
    first: InfeasiblePlan | None = None
    shift = np.zeros(ctx.t.size)  # the last attempt's hip shift [m], where each lower one starts
    start, lipm = pose, motion
    while True:
        try:
            if lowered > 0.0:
                lipm, pose = hip_path(name, ctx, HipPose(start.forward, start.height - lowered))
                # None: this rest's own path turns an ankle past its joint; the next lower one is tried.
                found = _shifted(name, ctx, lipm, shift)
                attempt = None if found is None else _balance(name, ctx, *found, *multibody(ctx, found[1]))
            if isinstance(attempt, InfeasiblePlan):  # the first attempt's: the legs stopped it
                raise attempt
            if attempt is None:
                first = first or InfeasiblePlan(
                    "balance", f"{name}: with the hip's rest {lowered:.3f} m lower an ankle turns past its joint"
                )
            else:
                moved, moved_body, moved_com, moved_zmp, report = attempt
                shift = moved.hip[:, 0] - lipm.hip[:, 0]
                if report.residual == 0.0 and balanced_in_3d(ctx):
                    side = _in_3d(name, ctx, moved, moved_body, moved_com)
                    if isinstance(side, LateralBalance):
                        shift = side.motion.hip[:, 0] - lipm.hip[:, 0]
                        report = replace(report, shift=float(np.abs(shift).max()))
                        return side.motion, pose, side.body, side.com, side.zmp[:, 0], report
                    report = side
                elif report.residual == 0.0:
                    report = replace(report, shift=float(np.abs(shift).max()))
                    return moved, pose, moved_body, moved_com, moved_zmp, report
                refusal = Unbalanced(
                    name, report.iterations, report.margin, BALANCE_MARGIN, report.index, float(ctx.t[report.index]),
                    report.limit, passed=math.isinf(report.residual) and report.margin >= BALANCE_MARGIN,
                )  # fmt: skip
                if closest is None or refusal.margin > closest.margin:
                    closest = refusal
                first = first or refusal
                # Feet that would pull on the stairs: the ZMP, a moment over that force, means
                # nothing, and no hip x or lower rest mends it (the load is the height curve's: g
                # plus the CoM's vertical acceleration). A load merely under MIN_LOAD goes on: a
                # balanced path is checked for it after (strategy_planner).
                pulled = ContactForces.of(ctx.robot.full_model, moved_body.q_full, ctx.t).lost(name, ctx.t)
                if pulled is not None and pulled.constraint == "normal load" and not pulled.value >= 0.0:
                    raise pulled
        except (TargetOutOfReach, RobotCannotFollow) as err:
            first = first or err
        except ContactLost:
            raise
        except InfeasiblePlan as err:  # no lower rest (the squat limit, the ankle): stop lowering
            raise _explained(closest or first or err, ctx) from None
        if lowered + _LOWERING_STEP > BALANCE_LOWERING + 1e-12:
            raise _explained(closest or first, ctx) from None
        lowered += _LOWERING_STEP


def balanced_in_3d(ctx: PlanningContext) -> bool:
    """Whether the plan is balanced in 3-D (``multibody_3d`` on a 3-D robot)."""
    return ctx.config.balance == "multibody_3d" and ctx.robot.three_dimensional


def _in_3d(
    name: str, ctx: PlanningContext, motion: HipMotion, body: StrategyBody, com: np.ndarray
) -> LateralBalance | BalanceReport:
    """The sagittally balanced ``motion`` balanced sideways too (:func:`balance_lateral`), and
    where the sway moves the ZMP's x off its margin, balanced in x again at the ZMP's new y
    and then sideways again, up to _ROUNDS times: the result, or the report of what failed
    (:func:`_sideways`)."""
    side = balance_lateral(name, ctx, motion, body, com)
    for _ in range(_ROUNDS):
        if side.report.residual > 0.0:
            return _sideways(ctx, side)
        x_lo, x_hi = support_region(ctx.robot, ctx.feet, ctx.legs, ctx.dt).sagittal_bounds(
            side.zmp[:, 1], BALANCE_MARGIN
        )
        if float(np.min(np.minimum(side.zmp[:, 0] - x_lo, x_hi - side.zmp[:, 0]))) >= 0.0:
            return side
        moved, moved_body, moved_com, _, report = _balance(
            name, ctx, side.motion, side.body, side.com, side.zmp[:, 0], side.zmp[:, 1]
        )
        if report.residual > 0.0:
            return report
        side = balance_lateral(name, ctx, moved, moved_body, moved_com)
    return _sideways(ctx, side) if side.report.residual > 0.0 else side


def _sideways(ctx: PlanningContext, side: LateralBalance) -> BalanceReport:
    """The failed lateral balance's report, its limit said for the refusal: where the support's
    sides held the ZMP back, how far apart they are at the ZMP's x there, or where they come
    closer than twice the margin (no ZMP is the margin inside them: the QP's one slack spreads
    that shortfall over the samples, so the least margin may lie elsewhere), the narrowest."""
    if side.report.limit != "support":
        return side.report
    region = support_region(ctx.robot, ctx.feet, ctx.legs, ctx.dt)
    lo, hi = region.lateral_bounds(side.zmp[:, 0], 0.0)
    width = hi - lo
    i = side.report.index
    narrowest = int(np.argmin(width))
    depth = region.depth(narrowest) if width[narrowest] < 2.0 * BALANCE_MARGIN else np.inf
    if depth < BALANCE_MARGIN:  # a proof: no ZMP of these feet is the margin inside there
        limit = (
            f"the support polygon at t = {ctx.t[narrowest]:.4f} s (sample {narrowest}), no point of which is "
            f"{BALANCE_MARGIN * 1e3:.0f} mm inside it (the deepest {depth * 1e3:.1f} mm)"
        )
    elif width[narrowest] < 2.0 * BALANCE_MARGIN:
        limit = (
            f"the support's sides, {width[narrowest] * 1e3:.1f} mm apart at the ZMP's x at t = "
            f"{ctx.t[narrowest]:.4f} s (sample {narrowest}), under twice the margin"
        )
    else:
        limit = f"the support's sides, {width[i] * 1e3:.1f} mm apart at the ZMP's x there"
    return replace(side.report, limit=limit)


def _explained(err: InfeasiblePlan | None, ctx: PlanningContext) -> InfeasiblePlan:
    """``err``, with why no balance exists where the weight transfer bound says so."""
    if err is None:  # every attempt is recorded as closest or first before the loop ends
        raise RuntimeError("the balance ended without a refusal")
    note = transfer_note(ctx, BALANCE_MARGIN) if isinstance(err, Unbalanced) else None
    if note is not None:
        err.explain(note)
    return err


def _first(name: str, ctx: PlanningContext, motion: HipMotion) -> _Balanced | InfeasiblePlan:
    """The balance at the strategy's own rest, started from the coarse samples (the one-mass
    plan's whole body and multibody ZMP on every sample are not evaluated: 0.24 s of a TALOS
    plan at 1 kHz), or what stopped the legs in it. Where they cannot follow the one-mass plan on the coarse
    samples, its whole body on every sample raises the refusal, naming the sample and the joint
    (at once where the path asks an ankle past its joint: the coarse samples would fail there
    first). Where they fail only between the coarse samples, the balance goes on: what it
    returns, or refuses, is a path evaluated on every sample."""
    if _limits(ctx, motion).ankle_passed(motion.hip[:, 0]) is None:
        try:
            return _balance(name, ctx, motion, None)
        except (TargetOutOfReach, RobotCannotFollow):
            pass
    body = strategy_body(name, ctx, motion)  # raises where the one-mass plan fails
    try:
        return _balance(name, ctx, motion, body, *multibody(ctx, body))
    except (TargetOutOfReach, RobotCannotFollow) as err:
        return err


def _shifted(
    name: str, ctx: PlanningContext, motion: HipMotion, shift: np.ndarray
) -> tuple[HipMotion, StrategyBody] | None:
    """``motion`` with its hip x moved by ``shift`` [m] and its body; where the shifted hip is
    out of the legs' reach or joints, the motion as it is; None where that too asks an ankle
    past its joint's limit (the whole-body IK, which stops there, is not run: 0.7-0.9 s for
    nothing on a 1 kHz TALOS plan)."""
    limits = _limits(ctx, motion)
    if np.any(shift):
        moved = replace(motion, hip=np.column_stack([motion.hip[:, 0] + shift, motion.hip[:, 1]]))
        if limits.ankle_passed(moved.hip[:, 0]) is None:
            try:
                return moved, strategy_body(name, ctx, moved)
            except (TargetOutOfReach, RobotCannotFollow):
                pass
    if limits.ankle_passed(motion.hip[:, 0]) is not None:
        return None
    return motion, strategy_body(name, ctx, motion)


def _limits(ctx: PlanningContext, motion: HipMotion) -> LegLimits:
    """The legs' limits along ``motion``'s hip height."""
    return LegLimits(ctx.feet, ctx.legs, motion.hip[:, 1], ctx.robot.ankle_height, ctx.robot.joint_geometry)


def _balance(
    name: str, ctx: PlanningContext, motion: HipMotion, body: StrategyBody | None,
    com: np.ndarray | None = None, zmp: np.ndarray | None = None, zmp_y: np.ndarray | None = None,
) -> _Balanced:  # fmt: skip
    """The hip path moved until the multibody ZMP is BALANCE_MARGIN inside the feet
    (:func:`~stairs.planning.balance.balance_hip`), from ``motion`` and its ``body``, CoM and
    multibody ZMP (None: not evaluated yet): the last path evaluated on every sample, its body,
    CoM, multibody ZMP and the report (``residual`` > 0: not balanced)."""
    feet = ctx.feet.points(ctx.legs)  # the feet do not move with the hip
    plane = ground_plane(feet, ctx.feet.contact)
    if balanced_in_3d(ctx):  # the soles' own polygons: the sagittal points overhang them
        region = support_region(ctx.robot, ctx.feet, ctx.legs, ctx.dt)
        lo, hi = region.sagittal_bounds(zmp_y, BALANCE_MARGIN)
        support = (lo - BALANCE_MARGIN, hi + BALANCE_MARGIN)  # the margin as a distance, as the lateral's
    else:
        support = support_interval(feet, ctx.feet.contact, ctx.robot.heel)
    latest: dict[str, tuple] = {"path": (motion, body, com, zmp)}

    def evaluate(x: np.ndarray, index: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        moved = replace(motion, hip=np.column_stack([x, motion.hip[:, 1]]))
        if index is None:
            moved_body = strategy_body(name, ctx, moved)
            moved_com, moved_zmp = multibody(ctx, moved_body)
            latest["path"] = (moved, moved_body, moved_com, moved_zmp)
            return moved_zmp, moved_com[:, 2] - plane
        # The same stages on fewer samples: a context of its own (its warnings are not the plan's).
        few = replace(ctx, t=ctx.t[index], feet=ctx.feet.at(index), warnings=[])
        side = None if moved.lateral is None else moved.lateral[index]
        part = replace(moved, hip=moved.hip[index], zmp=moved.zmp[index], lateral=side)
        try:
            part_body = strategy_body(name, few, part)
        except TargetOutOfReach as err:  # its sample numbered as the plan's
            raise TargetOutOfReach(
                err.leg, int(index[err.index]), err.distance, err.reach, err.time, err.shortest
            ) from None
        except RobotCannotFollow as err:
            raise RobotCannotFollow(err.solver, err.leg, int(index[err.index]), err.problem, err.time) from None
        part_com, part_zmp = multibody(few, part_body)
        return part_zmp, part_com[:, 2] - plane[index]

    limits = _limits(ctx, motion)
    height = None if com is None else com[:, 2] - plane
    _, report = balance_hip(ctx.t, motion.hip[:, 0], evaluate, limits, support, zmp, height, limits.names)
    moved, moved_body, moved_com, moved_zmp = latest["path"]
    if report.residual > 0.0:
        return moved, moved_body, moved_com, moved_zmp, report
    # The one-mass ZMP of the moved hip, for the record beside the multibody one.
    hip = moved.hip
    acc = np.gradient(np.gradient(hip, ctx.t, axis=0), ctx.t, axis=0)
    one_mass = hip[:, 0] - (hip[:, 1] - plane) * acc[:, 0] / (acc[:, 1] + GRAVITY)
    return replace(moved, zmp=one_mass), moved_body, moved_com, moved_zmp, report
