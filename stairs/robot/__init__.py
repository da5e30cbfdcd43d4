"""Robot models: the paper's 9-link planar toe-foot biped in Pinocchio, and its URDF."""

from stairs.robot.model import POINTS, BipedModel
from stairs.robot.parameters import BipedParameters, LegGeometry
from stairs.robot.urdf import to_urdf

__all__ = ["POINTS", "BipedModel", "BipedParameters", "LegGeometry", "to_urdf"]
