"""The one interface the planner, the checks and the outputs see of a robot."""

from __future__ import annotations

import functools
from abc import ABC, abstractmethod
from typing import Any

import numpy as np
import pinocchio as pin

from stairs.robot.model import BipedModel
from stairs.robot.parameters import BipedParameters
from stairs.robot.sagittal_geometry import SagittalGeometry

__all__ = ["Robot", "default_balance"]


def default_balance(three_dimensional: bool) -> str:
    """The balance mode a request gets when it names none (``stairs.planning.balance``): the
    full body balanced in every direction it can fall, or refused. ``multibody_3d`` for a 3-D
    body (its hip sways over each stance sole, the 3-D checks are constraints), ``multibody``
    for a planar one (``lipm``, the paper's one-mass plan, reproduces its Table IV when asked)."""
    return "multibody_3d" if three_dimensional else "multibody"


class Robot(ABC):
    """A biped to plan for: the planar 9-link biped the paper's planner plans with, and the full
    Pinocchio model the plan is checked on and carried to.

    A request resolves its robot once (:meth:`stairs.planning.request.PlanRequest.to_config`);
    every stage asks the robot instead of asking which kind of robot it is. Subclasses:
    :class:`~stairs.robot.paper_robot.PaperRobot` (the paper's planar biped, whose full model is
    the planar one) and :class:`~stairs.robot.real_robot.RealRobot` (a 3-D biped from
    example-robot-data or from a request's URDF).

    Attributes:
        visual: the visual geometry on :attr:`full_model` (a field or a property of the subclass).
    """

    visual: pin.GeometryModel

    @property
    @abstractmethod
    def name(self) -> str:
        """The request's ``robot.name`` for this robot."""

    @property
    @abstractmethod
    def summary(self) -> str:
        """One line for results and docs."""

    @property
    @abstractmethod
    def parameters(self) -> BipedParameters:
        """The planar biped planned for (Table I's numbering), lengths in [m], masses in [kg]."""

    @property
    @abstractmethod
    def full_model(self) -> pin.Model:
        """The Pinocchio model whose configurations :meth:`whole_body` returns (all link masses)."""

    @property
    @abstractmethod
    def toe_joint(self) -> bool:
        """Whether the feet bend at the toe (else a foot is rigid: ``foot.theta_a`` is 0)."""

    @property
    @abstractmethod
    def toe_off(self) -> float:
        """The default foot pitch at lift-off, ``foot.theta_b``, in [rad]."""

    @property
    def heel(self) -> float:
        """Foot length behind the planar ankle point, in [m] (the stairs leave room for it)."""
        return 0.0

    @property
    def ankle_height(self) -> float:
        """Height of the ankle joint above the planar ankle point (on the sole), in [m]."""
        return 0.0

    @property
    def joint_geometry(self) -> SagittalGeometry | None:
        """The real leg's sagittal measures and joint limits, which hold the rest pose
        (:func:`~stairs.planning.rest_pose.rest_pose`); None for a robot with no joint limits
        but the knee's (the paper's)."""
        return None

    @property
    def default_ik(self) -> str:
        """The planar leg IK solver a request gets when it names none: the closed form; the
        neural solvers are there to be chosen (the paper's robot defaults to one of them)."""
        return "analytic"

    @property
    def default_balance(self) -> str:
        """The balance mode a request gets when it names none (:func:`default_balance`)."""
        return default_balance(self.three_dimensional)

    @property
    def segment_feet(self) -> bool:
        """Whether the feet are the planar segments A-S-T themselves, with no volume: then the
        planar clearance measures them exactly and coal's 3D check would measure the same."""
        return False

    @property
    def foot_reach(self) -> float:
        """Farthest a foot's geometry comes from the planar foot segment, in [m]."""
        return 0.0

    @property
    def three_dimensional(self) -> bool:
        """Whether the full model moves in 3-D (a real robot's free root), so that the planner
        runs the 3-D checks of ``stairs.simulation.checks``; the paper robot is planar and keeps
        its 2-D ones."""
        return False

    @property
    def urdf_text(self) -> str | None:
        """A URDF of :attr:`full_model` that reads no file (primitive shapes only), shown through
        rerun's URDF support; None where the robot is shown with its package's meshes."""
        return None

    @property
    def urdf_name(self) -> str:
        """The ``<robot name>`` of :attr:`urdf_text` (the robot's name where it has none)."""
        return self.name

    @property
    def leg_joints(self) -> tuple[tuple[str, int], ...]:
        """Each leg joint of :attr:`full_model` as (name, index in q), leg 1's first; empty where
        the legs' joints are the paper's planar angles theta1..theta4 (the paper's robot)."""
        return ()

    @functools.cached_property
    def planar(self) -> BipedModel:
        """The planar biped's Pinocchio model (built once per robot)."""
        return BipedModel.build(self.parameters)

    @abstractmethod
    def foot_objects(self) -> tuple[list[tuple[int, pin.GeometryObject]], float]:
        """Each foot's collision geometry on :attr:`full_model`, as (leg 1 or 2, object) pairs,
        and the padding [m] added to every distance (a capsule's radius on a segment foot)."""

    @abstractmethod
    def whole_body(
        self, points: dict[str, np.ndarray], t: np.ndarray, q_planar: np.ndarray, lateral: np.ndarray | None = None
    ) -> np.ndarray:
        """Configurations (n, full_model.nq) that carry the planned points (``H`` and both feet,
        (n, 2) each in [m]) at times ``t`` [s] to the full model, the hip moved sideways by
        ``lateral`` (n,) [m] where given; ``q_planar`` are the planar model's. Raises
        RobotCannotFollow where the robot's joints cannot."""

    def centre_of_mass(self, points: dict[str, np.ndarray]) -> np.ndarray | None:
        """The full model's centre of mass (n, 3) in [m] at the planned ``points`` where this
        robot has it cheaper than Pinocchio per sample; None (the default): it has not."""
        return None

    def notes(self, theta_b: float, theta_l: float | None = None, heel_hold: float = 0.0) -> list[str]:
        """What a plan for this robot should say in its warnings: the plan's lift-off pitch
        ``theta_b`` and landing pitch ``theta_l`` [rad] (None: theta_b), its ``heel_hold`` [s]."""
        if self.toe_joint:
            return []
        landing = theta_b if theta_l is None else theta_l
        return [
            f"{self.name} has no toe joint: its rigid foot stays flat {heel_hold:g} s into double support, then "
            f"rolls about its toe tip to foot.theta_b = {theta_b:.4f} rad at lift-off, and lands on its toe at "
            f"foot.theta_l = {landing:.4f} rad (foot.theta_a = 0)"
        ]

    def describe(self) -> dict[str, Any]:
        """The result's ``robot`` section: the name, the planar links and masses used."""
        used = self.parameters
        return {
            "name": self.name,
            "links": {f"l{i}": getattr(used, f"l{i}") for i in range(1, 10)},
            "masses": {f"m{i}": getattr(used, f"m{i}") for i in range(1, 10)},
        }
