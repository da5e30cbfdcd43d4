"""Robots: the :class:`Robot` interface, the paper's planar toe-foot biped (built in Pinocchio
from its URDF), and real bipeds from example-robot-data or from URDF text."""

from stairs.robot.model import JOINT_NAMES, POINTS, BipedModel
from stairs.robot.paper_robot import PaperRobot
from stairs.robot.parameters import BipedParameters, LegGeometry
from stairs.robot.robot import Robot
from stairs.robot.urdf import to_urdf

__all__ = ["JOINT_NAMES", "POINTS", "BipedModel", "BipedParameters", "LegGeometry", "PaperRobot", "Robot", "to_urdf"]
