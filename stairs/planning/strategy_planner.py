"""One hip strategy planned in stages: hip path, leg IK, kinematics, whole body, checks, metrics."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from stairs.exceptions import CollisionError, InfeasiblePlan
from stairs.planning.adaptive_height import KNEE_LIMIT
from stairs.planning.balance import BALANCED_MODES
from stairs.planning.contact_forces import ContactForces
from stairs.planning.feet import AIRBORNE
from stairs.planning.full_model import ground_plane
from stairs.planning.hip_motion import HipMotion, HipPose
from stairs.planning.metrics import Metrics, joint_derivatives, support_interval
from stairs.planning.plan_result import StrategyPlan
from stairs.planning.planning_context import PlanningContext
from stairs.planning.strategy_balance import balanced, balanced_in_3d
from stairs.planning.strategy_body import hip_path, multibody, strategy_body
from stairs.planning.swing_checks import IK_ALLOWANCE, foot_clearances, ignore_masks
from stairs.planning.swing_refit import refit_swings

__all__ = ["COAL_BROAD_PHASE", "plan_strategy"]

COAL_BROAD_PHASE = 0.05
"""Coal measures a swinging foot's distance only where the planar clearance is under this, in
[m] (plus the foot's ``foot_reach`` for a real robot): the least distance and any penetration
are always there. For a real robot the margin is wide enough to keep every swinging sample on
the default stairs. (The paper robot's feet are segments: the planar clearance is exact for
them, and its distances are taken from it over the same samples, see Robot.segment_feet.)"""


def plan_strategy(name: str, ctx: PlanningContext) -> StrategyPlan:
    """Plan the hip strategy ``name`` over the feet of ``ctx``; each stage's time goes to ``ctx.clock``.
    Where a swing breaks its leg's limits and no refit holds it, the swing stays as fitted and
    a refusal later on says what the refit found too."""
    motion, pose = hip_path(name, ctx)
    refit = refit_swings(ctx, motion.hip, name)
    if refit.notes:
        # This strategy's own feet: every later stage reads them from its context.
        ctx = replace(ctx, feet=refit.feet)
        ctx.warnings.extend(refit.notes)
    ctx.clock.lap("curves")
    try:
        return _planned(name, ctx, motion, pose)
    except InfeasiblePlan as err:
        for miss in refit.misses:
            err.extend(miss)
        raise


def _planned(name: str, ctx: PlanningContext, motion: HipMotion, pose: HipPose) -> StrategyPlan:
    """The stages after the hip path and the swings: balance or body, checks, metrics."""
    balance = None
    if ctx.config.balance in BALANCED_MODES:
        # The one-mass plan's whole body is not evaluated: the balance starts from its coarse samples.
        motion, pose, body, com, zmp_multibody, balance = balanced(name, ctx, motion, pose)
        ctx.clock.lap("balance")
    else:
        body = strategy_body(name, ctx, motion)
        com, zmp_multibody = multibody(ctx, body)
    joints, iterations, residual, points, q_full = body
    contact = ContactForces.of(ctx.robot.full_model, q_full, ctx.t)
    in_3d = balanced_in_3d(ctx)
    lost = contact.lost(name, ctx.t)
    if lost is None and not in_3d:  # the 3-D soles are the 3-D check's
        lost = contact.unheld(name, ctx.t, points, ctx.feet.contact, ctx.robot.heel)
    if lost is not None and ctx.config.balance in BALANCED_MODES:
        raise lost
    clearance, distances = _swing_checks(ctx, points, q_full, residual)
    targets = {"A1": ctx.feet.ankle[0], "A2": ctx.feet.ankle[1]}
    if pose.height < ctx.initial.height - 1e-9:
        ctx.warnings.append(
            f"{name}: hip rest height lowered from the adaptive {ctx.initial.height:.4f} m to {pose.height:.4f} m "
            f"above the stance tread so that both legs stay within reach (knee >= {KNEE_LIMIT} rad)"
        )
    metrics, support = _metrics(
        name, ctx, motion, pose, joints, points, targets, clearance, com, zmp_multibody, contact
    )
    if lost is not None:  # lipm: the paper's plan, answered with what it gets wrong
        ctx.warnings.append(f"{name}: the contact force leaves its bounds: {lost.what}")
    physics = None
    if ctx.robot.three_dimensional:
        # Constraints under multibody_3d (a plan that breaks one is refused), else warnings.
        from stairs.simulation.physics_report import PhysicsReport  # the simulation package builds on planning

        physics = PhysicsReport.of(ctx.robot, q_full, ctx.t, ctx.feet.contact, ctx.stairs)
        broken = physics.broken
        if in_3d and broken is not None:
            raise InfeasiblePlan("balance", broken.warning(name))
        ctx.warnings.extend(physics.warnings(name, constraints=not in_3d))
        metrics = replace(metrics, max_torque_ratio=physics.max_torque_ratio)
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
        swings=ctx.feet.shapes,
        events=ctx.feet.events,
        physics=physics,
    )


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
    contact: ContactForces,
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
        min_normal_load=float(np.min(contact.load)),
        max_friction_ratio=float(np.max(contact.friction)),
    )
    if margin < 0.0:
        ctx.warnings.append(f"{name}: the one-mass ZMP leaves the support polygon by {-margin:.4f} m")
    if margin_multibody < 0.0:
        ctx.warnings.append(
            f"{name}: the multibody ZMP (all link masses) leaves the support polygon by {-margin_multibody:.4f} m"
        )
    return metrics, np.stack([lo, hi])
