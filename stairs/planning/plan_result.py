"""Result of planning: one :class:`StrategyPlan` per hip strategy, and what they share."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from stairs.planning.balance import BalanceReport
from stairs.planning.coal_collision import FootDistance
from stairs.planning.feet import FeetTrajectory, PhaseEvent
from stairs.planning.gait_parameters import FootParameters
from stairs.planning.hip_motion import HipPose
from stairs.planning.metrics import Metrics
from stairs.planning.stairs import Stairs
from stairs.planning.swing_fit import SwingShape
from stairs.robot.robot import Robot

__all__ = ["Plan", "StrategyPlan"]


@dataclass(frozen=True)
class StrategyPlan:
    """The descent planned with one hip strategy.

    Attributes:
        strategy: hip strategy name.
        t: (n,) sample times in [s].
        joints: (n, 9) theta1..theta9 in [rad] (paper numbering; theta1, theta2, theta6,
            theta7 belong to leg 1 throughout).
        points: point name -> (n, 2) [x, z] in [m], from Pinocchio forward kinematics.
        targets: "A1", "A2" -> (n, 2) planned ankle positions in [m] given to IK.
        zmp_x: (n,) one-mass ZMP x in [m].
        support: (2, n) support polygon x-extent [lo, hi] in [m].
        clearance: (2, n) signed clearance of each foot from the stairs in [m] (meaningful
            while the foot swings; negative means penetration).
        pose: hip rest pose used (adaptive height, possibly lowered for reach).
        curves: per step, the solved hip curve parameters (empty for a step that holds the hip).
        ik_iterations: (2, n) solver iterations per sample and leg.
        ik_residual: (2, n) solver-reported ankle error per sample and leg, in [m].
        metrics: figures of merit.
        com: (n, 3) true centre of mass of the full model (the real robot, or the paper's
            nine links), in [m].
        zmp_x_multibody: (n,) ZMP x of the full model, in [m].
        configuration: (n, nq) the robot model's Pinocchio configurations (the paper robot's
            planar model, a real robot's model as example-robot-data loads it).
        foot_distance: per leg, coal's distance of the swinging foot from the stairs and its
            closest instant (stairs/planning/coal_collision.py).
        zmp_plane_z: (n,) height [m] of the ground plane both ZMPs are taken on.
        balance: how the ``multibody`` balance went (None with ``lipm``).
        swings: each step's swing as this strategy planned it: the feet's, or refitted to its
            hip (:func:`~stairs.planning.swing_refit.refit_swings`).
        events: the feet's phase changes as this strategy planned them (a refitted swing's
            cycloid begins at its own shape's instant).
        physics: the 3-D checks (a real robot's; None for the planar paper robot):
            :class:`~stairs.simulation.physics_report.PhysicsReport`.
        simulation: the plan played in MuJoCo where the request asked it (``outputs.simulation``):
            :class:`~stairs.simulation.simulation_report.SimulationReport`; else None.
    """

    strategy: str
    t: np.ndarray
    joints: np.ndarray
    points: dict[str, np.ndarray]
    targets: dict[str, np.ndarray]
    zmp_x: np.ndarray
    support: np.ndarray
    clearance: np.ndarray
    pose: HipPose
    curves: tuple[dict[str, float], ...]
    ik_iterations: np.ndarray
    ik_residual: np.ndarray
    metrics: Metrics
    com: np.ndarray
    zmp_x_multibody: np.ndarray
    configuration: np.ndarray | None
    foot_distance: tuple[FootDistance, FootDistance]
    zmp_plane_z: np.ndarray
    events: tuple[PhaseEvent, ...]
    balance: BalanceReport | None = None
    swings: tuple[SwingShape, ...] = ()
    physics: Any = None
    simulation: Any = None


@dataclass(frozen=True)
class Plan:
    """Everything one request produced.

    Attributes:
        robot: the robot planned for (``robot.planar`` is the planar model planned with).
        stairs: the stairs used.
        feet: the planned feet, shared by every strategy.
        plans: strategy name -> plan, in request order.
        timing: stage name -> seconds spent, measured in-process.
        warnings: what the caller should know (reduced hip height, ZMP outside support, ...).
        foot: the foot angles planned with (the configuration's, or the lift-off pitch of
            ``theta_b_alternatives``, or the touch-down pitch of ``theta_l_alternatives``, that
            planned); None where not recorded.
    """

    robot: Robot
    stairs: Stairs
    feet: FeetTrajectory
    plans: dict[str, StrategyPlan]
    timing: dict[str, float] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    foot: FootParameters | None = None

    @property
    def robot_name(self) -> str:
        """The request's ``robot.name``."""
        return self.robot.name
