"""The stair-descent planner: feet, hip, inverse kinematics, kinematics, metrics."""

from __future__ import annotations

import math
import time

import numpy as np

from stairs.exceptions import (
    CollisionError,
    InfeasiblePlan,
    NoSolutionFound,
    RobotCannotFollow,
    TargetOutOfReach,
)
from stairs.ik import IKSolver, make_solver
from stairs.planning.adaptive_height import KNEE_LIMIT, adaptive_pose, check_height, hip_ceiling
from stairs.planning.clearance import foot_clearance
from stairs.planning.collision import StairsCollision
from stairs.planning.feet import AIRBORNE, FeetTrajectory
from stairs.planning.gait import Step, step_sequence
from stairs.planning.hip import STRATEGIES
from stairs.planning.hip_motion import HipMotion, HipPose
from stairs.planning.metrics import Metrics, joint_derivatives, support_interval
from stairs.planning.plan import Plan, StrategyPlan
from stairs.planning.planner_config import LIMITS, PlannerConfig
from stairs.planning.stairs import Stairs
from stairs.planning.whole_body import centroidal_zmp, real_ankles, solve_real_robot
from stairs.robot.catalogue import PAPER_ROBOT
from stairs.robot.model import POINTS, BipedModel
from stairs.robot.parameters import LegGeometry
from stairs.robot.real_robot import RealRobot

__all__ = ["LIMITS", "PlannerConfig", "plan"]  # the configuration is re-exported: callers plan with it

_MAX_LOWERING_PASSES = 6

COAL_BROAD_PHASE = 0.05
"""Coal measures a swinging foot's distance only where the planar clearance is under this, in
[m] (plus the foot's ``foot_reach`` for a real robot): the least distance and any penetration
are always there. It saves most coal queries for the paper's robot; for a real robot the margin
is wide enough to keep every swinging sample on the default stairs."""

IK_ALLOWANCE = 1e-5
"""Largest IK residual, in [m], that the collision checks forgive (the paper's network threshold)."""


class _Clock:
    """Accumulates wall time per stage name, in [s]."""

    def __init__(self) -> None:
        self.stages: dict[str, float] = {}
        self._last = time.perf_counter()

    def lap(self, stage: str) -> None:
        now = time.perf_counter()
        self.stages[stage] = self.stages.get(stage, 0.0) + now - self._last
        self._last = now


def plan(config: PlannerConfig) -> Plan:
    """Plan the descent of ``config`` with every requested hip strategy.

    Raises:
        RequestError: a field is malformed (raised when ``config`` is built).
        InfeasiblePlan: the stairs cannot be descended as asked; the message says why.
    """
    clock = _Clock()
    model = BipedModel.build(config.robot)
    legs = (config.robot.leg(1), config.robot.leg(2))
    stairs = config.stairs()
    steps = step_sequence(config.steps)
    dt = 1.0 / config.rate_hz
    duration = len(steps) * config.timing.t3 + config.timing.t2
    t = np.arange(round(duration / dt) + 1) * dt
    clock.lap("setup")
    initial_pose = adaptive_pose(stairs, legs, config.foot, config.timing)
    clock.lap("curves")
    feet = FeetTrajectory.plan(t, steps, stairs, legs, config.foot, config.timing)
    clock.lap("sampling")
    solver = make_solver(config.ik, config.ik_seed)
    clock.lap("ik")  # building a neural solver imports torch: count it as IK time
    warnings: list[str] = []
    real = RealRobot.load(config.robot_name) if config.robot_name != PAPER_ROBOT else None
    if real is not None and not real.description.toe_joint:
        warnings.append(
            f"{real.name} has no toe joint: its rigid foot rolls about its toe tip from the start of double "
            f"support to foot.theta_b = {config.foot.theta_b:.4f} rad at lift-off (foot.theta_a = 0)"
        )
    clock.lap("setup")
    plans = {}
    for name in config.strategies:
        plans[name] = _plan_strategy(
            name, t, dt, steps, stairs, legs, config, model, feet, initial_pose, solver, warnings, clock, real
        )
    return Plan(model, stairs, feet, plans, clock.stages, warnings, config.robot_name)


def _plan_strategy(
    name: str,
    t: np.ndarray,
    dt: float,
    steps: list[Step],
    stairs: Stairs,
    legs: tuple[LegGeometry, LegGeometry],
    config: PlannerConfig,
    model: BipedModel,
    feet: FeetTrajectory,
    initial: HipPose,
    solver: IKSolver,
    warnings: list[str],
    clock: _Clock,
    real: RealRobot | None,
) -> StrategyPlan:
    strategy = STRATEGIES[name]
    pose = initial
    motion = HipMotion.plan(t, steps, stairs, config.timing, pose, strategy)
    # Lower the whole hip path until both legs reach their ankles everywhere: the paper's
    # adaptive height, applied to the strategy's own curve.
    reach_legs, reach_ankles = legs, feet.ankle
    if real is not None:
        # A real ankle sits above its sole point: check the reach of the real thigh and shank.
        h = real.geometry.ankle_height
        reach_legs = tuple(LegGeometry(g.thigh, g.shank - h, g.sole, g.toe) for g in legs)  # type: ignore[assignment]
        reach_ankles = real_ankles(feet.ankle, feet.sole, h)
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
        pose = HipPose(pose.forward, pose.height - excess - 1e-9)
        check_height(pose.height, legs, stairs.rise)
        motion = HipMotion.plan(t, steps, stairs, config.timing, pose, strategy)
    clock.lap("curves")
    joints = np.empty((t.size, 9))
    iterations = np.empty((2, t.size), dtype=np.int64)
    residual = np.empty((2, t.size))
    for leg in (1, 2):
        try:
            sol = solver.solve(feet.ankle[leg - 1] - motion.hip, legs[leg - 1], leg)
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
            warnings.append(
                f"{name}: ik solver {solver.name!r} stopped unconverged at {int(np.sum(~sol.converged))} samples of "
                f"leg {leg}; largest residual {sol.residual[worst]:.3g} m at t = {t[worst]:.4f} s"
            )
    joints[:, 4] = 0.5 * math.pi
    joints[:, 5], joints[:, 6] = feet.sole[0], feet.toe[0]
    joints[:, 7], joints[:, 8] = feet.sole[1], feet.toe[1]
    clock.lap("ik")
    q_planar = model.configuration(motion.hip, joints)
    xyz = model.points(q_planar)
    points = {p: xyz[:, i] for i, p in enumerate(POINTS)}
    clock.lap("kinematics")
    if real is None:
        full_model, q_full, configuration = model.model, q_planar, None
    else:
        try:
            configuration = solve_real_robot(real, points, t).q
        except RobotCannotFollow as err:
            raise RobotCannotFollow(err.solver, err.leg, err.index, f"{name}: {err.problem}", err.time) from None
        full_model, q_full = real.model, configuration
    clock.lap("whole_body")
    com, zmp_multibody = centroidal_zmp(full_model, q_full, t, points, feet.contact)
    targets = {"A1": feet.ankle[0], "A2": feet.ankle[1]}
    ik_error = max(float(np.max(np.linalg.norm(points[k] - targets[k], axis=1))) for k in targets)
    ignore = _ignore_masks(feet, steps, t, config.timing.t3, stairs.profile().shape[0] - 1)
    clearance = _clearance(points, feet, stairs, ignore, t, residual)
    # Broad phase: coal looks only where the planar check finds a foot near the stairs; a real
    # foot reaches at most foot_reach beyond the planar one.
    if real is None:
        near = (feet.contact == AIRBORNE) & (clearance < COAL_BROAD_PHASE)
        distances = StairsCollision.planar(model, stairs).distances(q_planar, near, ignore)
    else:
        near = (feet.contact == AIRBORNE) & (clearance < COAL_BROAD_PHASE + real.geometry.foot_reach)
        distances = StairsCollision.real(real, stairs).distances(q_full, near, ignore)
    for leg, d in enumerate(distances, start=1):
        inside = d.depth - np.minimum(residual[leg - 1], IK_ALLOWANCE)
        if np.max(inside) > 1e-9:
            i = int(np.argmax(inside))
            raise CollisionError(leg, float(t[i]), -float(d.depth[i]))
    airborne = feet.contact == AIRBORNE
    min_clearance = float(np.min(clearance[airborne])) if np.any(airborne) else math.inf
    lo, hi = support_interval(points, feet.contact, 0.0 if real is None else real.geometry.foot_back)
    margin = float(np.min(np.minimum(motion.zmp - lo, hi - motion.zmp)))
    margin_multibody = float(np.min(np.minimum(zmp_multibody - lo, hi - zmp_multibody)))
    hip_xyz = np.column_stack([points["H"][:, 0], np.zeros(t.size), points["H"][:, 1]])
    _, acc, jerk = joint_derivatives(joints[:, :4], dt)
    hip = points["H"]
    metrics = Metrics(
        max_hip_height=float(np.max(hip[:, 1] - stairs.surface(hip[:, 0]))),
        max_abs_joint_acc=float(np.max(np.abs(acc))),
        max_abs_joint_jerk=float(np.max(np.abs(jerk))),
        min_foot_clearance=min_clearance,
        max_ik_error=ik_error,
        zmp_margin=margin,
        zmp_margin_multibody=margin_multibody,
        max_com_hip_distance=float(np.max(np.linalg.norm(com - hip_xyz, axis=1))),
    )
    if pose.height < initial.height - 1e-9:
        warnings.append(
            f"{name}: hip rest height lowered from the adaptive {initial.height:.4f} m to {pose.height:.4f} m "
            f"above the stance tread so that both legs stay within reach (knee >= {KNEE_LIMIT} rad)"
        )
    if margin < 0.0:
        warnings.append(f"{name}: the one-mass ZMP leaves the support polygon by {-margin:.4f} m")
    if margin_multibody < 0.0:
        warnings.append(
            f"{name}: the multibody ZMP (all link masses) leaves the support polygon by {-margin_multibody:.4f} m"
        )
    clock.lap("metrics")
    return StrategyPlan(
        strategy=name,
        t=t,
        joints=joints,
        points=points,
        targets=targets,
        zmp_x=motion.zmp,
        support=np.stack([lo, hi]),
        clearance=clearance,
        pose=pose,
        curves=tuple(c.parameters if c is not None else {} for c in motion.curves),
        ik_iterations=iterations,
        ik_residual=residual,
        metrics=metrics,
        com=com,
        zmp_x_multibody=zmp_multibody,
        configuration=configuration,
        foot_distance=distances,
    )


def _ignore_masks(feet: FeetTrajectory, steps: list[Step], t: np.ndarray, period: float, segments: int) -> np.ndarray:
    """(2, n, segments): per leg and sample, the outline segments a swinging foot may touch by
    design (the treads it leaves from and lands on)."""
    step_of = np.minimum((t // period).astype(int), len(steps)) + 1
    ignore = np.zeros((2, t.size, segments), dtype=bool)
    for leg in (1, 2):
        airborne = feet.contact[leg - 1] == AIRBORNE
        for step in steps:
            if step.swing_leg == leg:
                rows = np.flatnonzero(airborne & (step_of == step.index))
                ignore[leg - 1][np.ix_(rows, np.array([2 * step.swing_from, 2 * step.swing_to]))] = True
    return ignore


def _clearance(
    points: dict[str, np.ndarray],
    feet: FeetTrajectory,
    stairs: Stairs,
    ignore: np.ndarray,
    t: np.ndarray,
    ik_residual: np.ndarray,
) -> np.ndarray:
    """Signed clearance per leg and sample; raises CollisionError on penetration.

    A foot resting on a tread sits within its IK residual of it (1e-5 m for the paper's
    networks), so only penetration deeper than that residual, and never more than
    IK_ALLOWANCE, is a collision: an unconverged sample does not excuse a deeper one.
    """
    profile = stairs.profile()
    out = np.empty((2, t.size))
    for leg in (1, 2):
        foot = np.stack([points[f"A{leg}"], points[f"S{leg}"], points[f"T{leg}"]], axis=1)
        airborne = feet.contact[leg - 1] == AIRBORNE
        out[leg - 1] = foot_clearance(
            foot, profile, stairs.surface(foot[..., 0]), ignore[leg - 1], np.flatnonzero(airborne)
        )
        depth = out[leg - 1] + np.minimum(ik_residual[leg - 1], IK_ALLOWANCE)
        worst = int(np.argmin(depth))
        if depth[worst] < -1e-9:
            raise CollisionError(leg, float(t[worst]), float(out[leg - 1, worst]))
    return out
