"""What every strategy of one plan shares: the request, the robot, the stairs, the feet, the clock."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from stairs.ik import IKSolver
from stairs.planning.feet import FeetTrajectory
from stairs.planning.gait import Step
from stairs.planning.hip_motion import HipPose
from stairs.planning.planner_config import PlannerConfig
from stairs.planning.stage_clock import StageClock
from stairs.planning.stairs import Stairs
from stairs.robot.model import BipedModel
from stairs.robot.parameters import LegGeometry
from stairs.robot.robot import Robot

__all__ = ["PlanningContext"]


@dataclass
class PlanningContext:
    """The shared state of one :func:`~stairs.planning.planner.plan` call.

    Attributes:
        config: the validated request. model: the planar Pinocchio model. legs: both legs.
        stairs: the staircase. steps: the gait's steps. t: sample times [s]. dt: their spacing [s].
        feet: both feet over the whole plan. initial: the adaptive hip rest pose.
        solver: the leg IK solver. robot: the robot planned for (``config.robot``).
        warnings: what the plan reports (appended to by every stage). clock: the stage times.
    """

    config: PlannerConfig
    model: BipedModel
    legs: tuple[LegGeometry, LegGeometry]
    stairs: Stairs
    steps: list[Step]
    t: np.ndarray
    dt: float
    feet: FeetTrajectory
    initial: HipPose
    solver: IKSolver
    robot: Robot
    warnings: list[str] = field(default_factory=list)
    clock: StageClock = field(default_factory=StageClock)
