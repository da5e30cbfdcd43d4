"""One hip strategy planned in stages: hip path, leg IK, kinematics, whole body, checks, metrics."""

from __future__ import annotations

import math
from dataclasses import replace
from typing import NamedTuple

import numpy as np

from stairs.exceptions import (
    CollisionError,
    InfeasiblePlan,
    NoSolutionFound,
    RobotCannotFollow,
    TargetOutOfReach,
    Unbalanced,
)
from stairs.planning.adaptive_height import KNEE_LIMIT, check_height, hip_ceiling
from stairs.planning.balance import BALANCE_MARGIN, BalanceReport, balance_hip
from stairs.planning.feet import AIRBORNE
from stairs.planning.full_model import GRAVITY, ground_plane, multibody_zmp, real_ankles
from stairs.planning.hip import STRATEGIES
from stairs.planning.hip_motion import HipMotion, HipPose
from stairs.planning.leg_limits import LegLimits
from stairs.planning.metrics import Metrics, joint_derivatives, support_interval
from stairs.planning.plan_result import StrategyPlan
from stairs.planning.planning_context import PlanningContext
from stairs.planning.rest_pose import rest_pose
from stairs.planning.swing_checks import IK_ALLOWANCE, foot_clearances, ignore_masks
from stairs.robot.model import POINTS
from stairs.robot.parameters import LegGeometry

__all__ = ["COAL_BROAD_PHASE", "plan_strategy"]

_MAX_LOWERING_PASSES = 30  # the rest pose moving back for the ankle asks more lowering: a slow fixed point

BALANCE_LOWERING = 0.06
"""Most the ``multibody`` balance lowers the hip's rest height [m] to find a balanced path."""

_LOWERING_STEP = 0.015  # [m] per try

COAL_BROAD_PHASE = 0.05
"""Coal measures a swinging foot's distance only where the planar clearance is under this, in
[m] (plus the foot's ``foot_reach`` for a real robot): the least distance and any penetration
are always there. For a real robot the margin is wide enough to keep every swinging sample on
the default stairs. (The paper robot's feet are segments: the planar clearance is exact for
them, and its distances are taken from it over the same samples, see Robot.segment_feet.)"""


def plan_strategy(name: str, ctx: PlanningContext) -> StrategyPlan:
    """Plan the hip strategy ``name`` over the feet of ``ctx``; each stage's time goes to ``ctx.clock``."""
    motion, pose = _hip_path(name, ctx)
    ctx.clock.lap("curves")
    body = _body(name, ctx, motion)
    com, zmp_multibody = _multibody(ctx, body)
    balance = None
    if ctx.config.balance == "multibody":
        motion, pose, body, com, zmp_multibody, balance = _balanced(name, ctx, motion, pose, body, com, zmp_multibody)
        ctx.clock.lap("balance")
    joints, iterations, residual, points, q_full = body
    clearance, distances = _swing_checks(ctx, points, q_full, residual)
    targets = {"A1": ctx.feet.ankle[0], "A2": ctx.feet.ankle[1]}
    if pose.height < ctx.initial.height - 1e-9:
        ctx.warnings.append(
            f"{name}: hip rest height lowered from the adaptive {ctx.initial.height:.4f} m to {pose.height:.4f} m "
            f"above the stance tread so that both legs stay within reach (knee >= {KNEE_LIMIT} rad)"
        )
    metrics, support = _metrics(name, ctx, motion, pose, joints, points, targets, clearance, com, zmp_multibody)
    ctx.clock.lap("metrics")
    return StrategyPlan(
        strategy=name,
        t=ctx.t,
        joints=joints,
        points=points,
        targets=targets,
        zmp_x=motion.zmp,
        support=support,
        clearance=clearance,
        pose=pose,
        curves=tuple(c.parameters if c is not None else {} for c in motion.curves),
        ik_iterations=iterations,
        ik_residual=residual,
        metrics=metrics,
        com=com,
        zmp_x_multibody=zmp_multibody,
        configuration=q_full,
        foot_distance=distances,
        zmp_plane_z=ground_plane(points, ctx.feet.contact),
        balance=balance,
    )


class _Body(NamedTuple):
    """The planar joints, IK iterations and residuals, points and full configuration of a hip path."""

    joints: np.ndarray
    iterations: np.ndarray
    residual: np.ndarray
    points: dict[str, np.ndarray]
    q_full: np.ndarray


def _body(name: str, ctx: PlanningContext, motion: HipMotion) -> _Body:
    """Leg IK, forward kinematics and the whole body for ``motion`` (the ik, kinematics and
    whole_body stages)."""
    joints, iterations, residual = _leg_ik(name, ctx, motion)
    ctx.clock.lap("ik")
    q_planar = ctx.model.configuration(motion.hip, joints)
    xyz = ctx.model.points(q_planar)
    points = {p: xyz[:, i] for i, p in enumerate(POINTS)}
    ctx.clock.lap("kinematics")
    try:
        q_full = ctx.robot.whole_body(points, ctx.t, q_planar)
    except RobotCannotFollow as err:
        raise RobotCannotFollow(err.solver, err.leg, err.index, f"{name}: {err.problem}", err.time) from None
    ctx.clock.lap("whole_body")
    return _Body(joints, iterations, residual, points, q_full)


def _multibody(ctx: PlanningContext, body: _Body) -> tuple[np.ndarray, np.ndarray]:
    """True CoM (n, 3) and multibody ZMP x (n,) [m] of ``body``."""
    points = body.points
    return multibody_zmp(
        ctx.robot.full_model, body.q_full, ctx.t, points, ctx.feet.contact, ctx.robot.centre_of_mass(points)
    )


def _balanced(
    name: str, ctx: PlanningContext, motion: HipMotion, pose: HipPose, body: _Body, com: np.ndarray, zmp: np.ndarray
) -> tuple[HipMotion, HipPose, _Body, np.ndarray, np.ndarray, BalanceReport]:
    """:func:`_balance`, and where the legs' reach or joints stop it, again with the hip's rest
    height lowered (the strategy's curve kept: it is the adaptive height's lever, and a lower
    hip leaves the legs room to move forward and back), up to BALANCE_LOWERING in all."""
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
                lipm, pose = _hip_path(name, ctx, HipPose(start.forward, start.height - lowered))
                motion, body = _shifted(name, ctx, lipm, shift)
                com, zmp = _multibody(ctx, body)
            last_x = motion.hip[:, 0].copy()
            moved, moved_body, moved_com, moved_zmp, report = _balance(name, ctx, motion, body, com, zmp, last_x)
            report = replace(report, shift=float(np.abs(moved.hip[:, 0] - lipm.hip[:, 0]).max()))
            return moved, pose, moved_body, moved_com, moved_zmp, report
        except (Unbalanced, TargetOutOfReach, RobotCannotFollow) as err:
            if isinstance(err, Unbalanced):
                shift = last_x - lipm.hip[:, 0]
                if closest is None or err.margin > closest.margin:
                    closest = err
            first = first or err
        except InfeasiblePlan as err:  # no lower rest (the squat limit, the ankle): stop lowering
            raise (closest or first or err) from None
        if lowered + _LOWERING_STEP > BALANCE_LOWERING + 1e-12:
            raise (closest or first) from None
        lowered += _LOWERING_STEP


def _shifted(name: str, ctx: PlanningContext, motion: HipMotion, shift: np.ndarray) -> tuple[HipMotion, _Body]:
    """``motion`` with its hip x moved by ``shift`` [m] and its body; where the shifted hip is
    out of the legs' reach or joints, the motion as it is."""
    if np.any(shift):
        moved = replace(motion, hip=np.column_stack([motion.hip[:, 0] + shift, motion.hip[:, 1]]))
        try:
            return moved, _body(name, ctx, moved)
        except (TargetOutOfReach, RobotCannotFollow):
            pass
    return motion, _body(name, ctx, motion)


def _balance(
    name: str, ctx: PlanningContext, motion: HipMotion, body: _Body, com: np.ndarray, zmp: np.ndarray,
    last_x: np.ndarray,
) -> tuple[HipMotion, _Body, np.ndarray, np.ndarray, BalanceReport]:  # fmt: skip
    """The hip path moved until the multibody ZMP is BALANCE_MARGIN inside the feet
    (:func:`~stairs.planning.balance.balance_hip`); raises Unbalanced where it cannot be.
    ``last_x`` (n,) is set to the hip x [m] of the last path evaluated on every sample."""
    plane = ground_plane(body.points, ctx.feet.contact)
    support = support_interval(body.points, ctx.feet.contact, ctx.robot.heel)  # the feet do not move
    latest: dict[str, tuple[HipMotion, _Body, np.ndarray, np.ndarray]] = {"path": (motion, body, com, zmp)}

    def evaluate(x: np.ndarray, index: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        moved = replace(motion, hip=np.column_stack([x, motion.hip[:, 1]]))
        if index is None:
            moved_body = _body(name, ctx, moved)
            moved_com, moved_zmp = _multibody(ctx, moved_body)
            latest["path"] = (moved, moved_body, moved_com, moved_zmp)
            return moved_zmp, moved_com[:, 2] - plane
        # The same stages on fewer samples: a context of its own (its warnings are not the plan's).
        few = replace(ctx, t=ctx.t[index], feet=ctx.feet.at(index), warnings=[])
        part = replace(moved, hip=moved.hip[index], zmp=moved.zmp[index])
        try:
            part_body = _body(name, few, part)
        except TargetOutOfReach as err:  # its sample numbered as the plan's
            raise TargetOutOfReach(
                err.leg, int(index[err.index]), err.distance, err.reach, err.time, err.shortest
            ) from None
        except RobotCannotFollow as err:
            raise RobotCannotFollow(err.solver, err.leg, int(index[err.index]), err.problem, err.time) from None
        part_com, part_zmp = _multibody(few, part_body)
        return part_zmp, part_com[:, 2] - plane[index]

    limits = LegLimits(ctx.feet, ctx.legs, motion.hip[:, 1], ctx.robot.ankle_height, ctx.robot.joint_geometry)
    _, report = balance_hip(
        ctx.t, motion.hip[:, 0], evaluate, limits, support, zmp, com[:, 2] - plane, limits.names
    )  # fmt: skip
    moved, moved_body, moved_com, moved_zmp = latest["path"]
    last_x[:] = moved.hip[:, 0]
    if report.residual > 0.0:
        raise Unbalanced(
            name, report.iterations, report.margin, BALANCE_MARGIN, report.index, float(ctx.t[report.index]),
            report.limit, passed=math.isinf(report.residual) and report.margin >= BALANCE_MARGIN,
        )  # fmt: skip
    # The one-mass ZMP of the moved hip, for the record beside the multibody one.
    hip = moved.hip
    acc = np.gradient(np.gradient(hip, ctx.t, axis=0), ctx.t, axis=0)
    one_mass = hip[:, 0] - (hip[:, 1] - plane) * acc[:, 0] / (acc[:, 1] + GRAVITY)
    return replace(moved, zmp=one_mass), moved_body, moved_com, moved_zmp, report


def _hip_path(name: str, ctx: PlanningContext, start: HipPose | None = None) -> tuple[HipMotion, HipPose]:
    """The strategy's hip path from the rest pose ``start`` (the plan's adaptive one when None),
    lowered until both legs reach their ankles everywhere: the paper's adaptive height, applied
    to the strategy's own curve. Every lower rest is held inside the stance ankle's limits
    (:func:`~stairs.planning.rest_pose.rest_pose`)."""
    strategy, legs, t = STRATEGIES[name], ctx.legs, ctx.t
    pose = ctx.initial if start is None else _held(ctx, start)
    motion = HipMotion.plan(t, ctx.steps, ctx.stairs, ctx.config.timing, pose, strategy)
    # A real ankle sits above its sole point: check the reach of the real thigh and shank (for
    # the paper's robot the height is 0 and these are its own legs and ankles).
    h = ctx.robot.ankle_height
    reach_legs = tuple(LegGeometry(g.thigh, g.shank - h, g.sole, g.toe) for g in legs)
    reach_ankles = real_ankles(ctx.feet.ankle, ctx.feet.sole, h) if h > 0.0 else ctx.feet.ankle
    for attempt in range(_MAX_LOWERING_PASSES + 1):
        ceiling = np.minimum(
            hip_ceiling(motion.hip, reach_ankles[0], reach_legs[0], 1, t),
            hip_ceiling(motion.hip, reach_ankles[1], reach_legs[1], 2, t),
        )
        excess = float(np.max(motion.hip[:, 1] - ceiling))
        if excess <= 1e-12:
            break
        if attempt == _MAX_LOWERING_PASSES:
            raise InfeasiblePlan("stairs", f"{name}: no hip height keeps both legs within reach")
        # Lower, and where the stance ankle cannot hold the lower hip, move it back too.
        pose = _held(ctx, HipPose(pose.forward, pose.height - excess - 1e-9))
        motion = HipMotion.plan(t, ctx.steps, ctx.stairs, ctx.config.timing, pose, strategy)
    return motion, pose


def _held(ctx: PlanningContext, pose: HipPose) -> HipPose:
    """``pose``, or the nearest rest pose no higher that the stance ankle holds; raises
    InfeasiblePlan below the squat limit or where none is held."""
    check_height(pose.height, ctx.legs, ctx.stairs.rise)
    held = rest_pose(
        pose, ctx.stairs, ctx.legs, ctx.config.foot, ctx.config.timing, ctx.robot.joint_geometry, ceiling=pose.height
    )  # fmt: skip
    check_height(held.height, ctx.legs, ctx.stairs.rise)
    return held


def _leg_ik(name: str, ctx: PlanningContext, motion: HipMotion) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Joint angles theta1..theta9 [rad], IK iterations and residuals [m] per leg and sample."""
    t, feet, solver = ctx.t, ctx.feet, ctx.solver
    joints = np.empty((t.size, 9))
    iterations = np.empty((2, t.size), dtype=np.int64)
    residual = np.empty((2, t.size))
    for leg in (1, 2):
        try:
            sol = solver.solve(feet.ankle[leg - 1] - motion.hip, ctx.legs[leg - 1], leg)
        except TargetOutOfReach as err:
            raise TargetOutOfReach(
                err.leg, err.index, err.distance, err.reach, float(t[err.index]), err.shortest
            ) from None
        except NoSolutionFound as err:
            raise NoSolutionFound(err.solver, err.leg, err.index, err.problem, float(t[err.index])) from None
        col = 0 if leg == 1 else 2
        joints[:, col] = sol.hip
        joints[:, col + 1] = sol.knee
        iterations[leg - 1] = sol.iterations
        residual[leg - 1] = sol.residual
        if not np.all(sol.converged):
            worst = int(np.argmax(np.where(sol.converged, -np.inf, sol.residual)))
            ctx.warnings.append(
                f"{name}: ik solver {solver.name!r} stopped unconverged at {int(np.sum(~sol.converged))} samples of "
                f"leg {leg}; largest residual {sol.residual[worst]:.3g} m at t = {t[worst]:.4f} s"
            )
    joints[:, 4] = 0.5 * math.pi
    joints[:, 5], joints[:, 6] = feet.sole[0], feet.toe[0]
    joints[:, 7], joints[:, 8] = feet.sole[1], feet.toe[1]
    return joints, iterations, residual


def _swing_checks(
    ctx: PlanningContext, points: dict[str, np.ndarray], q_full: np.ndarray, residual: np.ndarray
) -> tuple[np.ndarray, tuple]:
    """Planar clearance per leg and sample, and coal's distances; raises CollisionError."""
    from stairs.planning.coal_collision import FootDistance, StairsCollision

    feet, t, stairs = ctx.feet, ctx.t, ctx.stairs
    ignore = ignore_masks(feet, ctx.steps, t, ctx.config.timing.t3, stairs.profile().shape[0] - 1)
    clearance = foot_clearances(points, feet, stairs, ignore, t, residual)
    # Broad phase: coal looks only where the planar check finds a foot near the stairs; a real
    # foot reaches at most foot_reach beyond the planar one.
    near = (feet.contact == AIRBORNE) & (clearance < COAL_BROAD_PHASE + ctx.robot.foot_reach)
    if ctx.robot.segment_feet:  # the planar clearance is exact for them: coal would repeat it
        leg1, leg2 = (FootDistance.from_clearance(clearance[k], near[k]) for k in (0, 1))
        return clearance, (leg1, leg2)
    distances = StairsCollision.for_robot(ctx.robot, stairs).distances(q_full, near, ignore)
    for leg, d in enumerate(distances, start=1):
        inside = d.depth - np.minimum(residual[leg - 1], IK_ALLOWANCE)
        if np.max(inside) > 1e-9:
            i = int(np.argmax(inside))
            raise CollisionError(leg, float(t[i]), -float(d.depth[i]))
    return clearance, distances


def _metrics(
    name: str,
    ctx: PlanningContext,
    motion: HipMotion,
    pose: HipPose,
    joints: np.ndarray,
    points: dict[str, np.ndarray],
    targets: dict[str, np.ndarray],
    clearance: np.ndarray,
    com: np.ndarray,
    zmp_multibody: np.ndarray,
) -> tuple[Metrics, np.ndarray]:
    """The plan's metrics and its support interval (2, n) [m]; ZMP warnings go to ``ctx``."""
    feet, t = ctx.feet, ctx.t
    ik_error = max(float(np.max(np.linalg.norm(points[k] - targets[k], axis=1))) for k in targets)
    airborne = feet.contact == AIRBORNE
    min_clearance = float(np.min(clearance[airborne])) if np.any(airborne) else math.inf
    lo, hi = support_interval(points, feet.contact, ctx.robot.heel)
    margin = float(np.min(np.minimum(motion.zmp - lo, hi - motion.zmp)))
    margin_multibody = float(np.min(np.minimum(zmp_multibody - lo, hi - zmp_multibody)))
    hip = points["H"]
    hip_xyz = np.column_stack([hip[:, 0], np.zeros(t.size), hip[:, 1]])
    _, acc, jerk = joint_derivatives(joints[:, :4], ctx.dt)
    _, hip_acc, hip_jerk = joint_derivatives(hip[:, 1:2], ctx.dt)
    # Single support: the stance leg's hip and knee (theta1, theta2 or theta3, theta4) move
    # only because the hip does.
    stance = [(feet.contact[leg] != AIRBORNE) & (feet.contact[1 - leg] == AIRBORNE) for leg in (0, 1)]
    stance_acc = [np.abs(acc[stance[leg]][:, 2 * leg : 2 * leg + 2]) for leg in (0, 1)]
    stance_jerk = [np.abs(jerk[stance[leg]][:, 2 * leg : 2 * leg + 2]) for leg in (0, 1)]
    metrics = Metrics(
        initial_hip_height=pose.height,
        max_hip_height=float(np.max(hip[:, 1] - ctx.stairs.surface(hip[:, 0]))),
        max_abs_joint_acc=float(np.max(np.abs(acc))),
        max_abs_joint_jerk=float(np.max(np.abs(jerk))),
        max_abs_hip_z_acc=float(np.max(np.abs(hip_acc))),
        max_abs_hip_z_jerk=float(np.max(np.abs(hip_jerk))),
        max_abs_stance_joint_acc=max((float(np.max(a, initial=0.0)) for a in stance_acc), default=0.0),
        max_abs_stance_joint_jerk=max((float(np.max(j, initial=0.0)) for j in stance_jerk), default=0.0),
        min_foot_clearance=min_clearance,
        max_ik_error=ik_error,
        zmp_margin=margin,
        zmp_margin_multibody=margin_multibody,
        max_com_hip_distance=float(np.max(np.linalg.norm(com - hip_xyz, axis=1))),
    )
    if margin < 0.0:
        ctx.warnings.append(f"{name}: the one-mass ZMP leaves the support polygon by {-margin:.4f} m")
    if margin_multibody < 0.0:
        ctx.warnings.append(
            f"{name}: the multibody ZMP (all link masses) leaves the support polygon by {-margin_multibody:.4f} m"
        )
    return metrics, np.stack([lo, hi])
