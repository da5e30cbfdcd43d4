"""One hip strategy's path and body: the hip path held in reach and the ankle's limits, the
leg IK, the kinematics, the whole body and its multibody ZMP."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from stairs.exceptions import InfeasiblePlan, NoSolutionFound, RobotCannotFollow, TargetOutOfReach
from stairs.planning.adaptive_height import check_height, hip_ceiling
from stairs.planning.balance import BALANCED_MODES
from stairs.planning.full_model import multibody_zmp, real_ankles
from stairs.planning.hip import STRATEGIES
from stairs.planning.hip_motion import HipMotion, HipPose
from stairs.planning.planning_context import PlanningContext
from stairs.planning.rest_pose import rest_pose
from stairs.robot.model import POINTS
from stairs.robot.parameters import LegGeometry

__all__ = ["StrategyBody", "hip_path", "multibody", "strategy_body"]

_MAX_LOWERING_PASSES = 30  # the rest pose moving back for the ankle asks more lowering: a slow fixed point


class StrategyBody(NamedTuple):
    """The planar joints, IK iterations and residuals, points and full configuration of a hip path."""

    joints: np.ndarray
    iterations: np.ndarray
    residual: np.ndarray
    points: dict[str, np.ndarray]
    q_full: np.ndarray


def strategy_body(name: str, ctx: PlanningContext, motion: HipMotion) -> StrategyBody:
    """Leg IK, forward kinematics and the whole body for ``motion`` (the ik, kinematics and
    whole_body stages; what a balance did since its last body, its QPs and ZMPs, is its own)."""
    ctx.clock.lap("balance" if ctx.config.balance in BALANCED_MODES else "curves")
    joints, iterations, residual = _leg_ik(name, ctx, motion)
    ctx.clock.lap("ik")
    q_planar = ctx.model.configuration(motion.hip, joints)
    xyz = ctx.model.points(q_planar)
    points = {p: xyz[:, i] for i, p in enumerate(POINTS)}
    ctx.clock.lap("kinematics")
    try:
        q_full = ctx.robot.whole_body(points, ctx.t, q_planar, motion.lateral)
    except RobotCannotFollow as err:
        raise RobotCannotFollow(err.solver, err.leg, err.index, f"{name}: {err.problem}", err.time) from None
    ctx.clock.lap("whole_body")
    return StrategyBody(joints, iterations, residual, points, q_full)


def multibody(ctx: PlanningContext, body: StrategyBody) -> tuple[np.ndarray, np.ndarray]:
    """True CoM (n, 3) and multibody ZMP x (n,) [m] of ``body``."""
    points = body.points
    return multibody_zmp(
        ctx.robot.full_model, body.q_full, ctx.t, points, ctx.feet.contact, ctx.robot.centre_of_mass(points)
    )


def hip_path(name: str, ctx: PlanningContext, start: HipPose | None = None) -> tuple[HipMotion, HipPose]:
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
        pose, ctx.stairs, ctx.legs, ctx.config.foot, ctx.config.timing, ctx.robot.joint_geometry, ceiling=pose.height,
        over_foot=ctx.config.rest_over_foot,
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
