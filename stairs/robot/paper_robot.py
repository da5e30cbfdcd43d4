"""The paper's planar 9-link toe-foot biped (Table I) as a :class:`~stairs.robot.robot.Robot`."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import coal
import numpy as np
import pinocchio as pin

from stairs.robot.catalogue import PAPER_ROBOT
from stairs.robot.parameters import BipedParameters
from stairs.robot.robot import Robot
from stairs.robot.urdf import to_urdf

__all__ = ["DEFAULT_PAPER_IK", "FOOT_RADIUS", "PaperRobot"]

DEFAULT_PAPER_IK = "neural-amortised"
"""The paper robot's default leg IK solver (:attr:`PaperRobot.default_ik`)."""

FOOT_RADIUS = 1e-6
"""Radius of the capsule around each planar foot link, in [m]: the paper's feet are segments,
and coal's distance from a capsule plus this radius is the distance from the segment."""

_DEFAULT_TOE_OFF = math.pi / 3.0  # [rad] Table III's theta_b (FootParameters' default, tested equal)


@dataclass(frozen=True)
class PaperRobot(Robot):
    """The planar biped of ``params``; its full model is its planar model, which Pinocchio
    builds from the robot's URDF (:func:`~stairs.robot.urdf.to_urdf`, the one description).

    Attributes:
        params: link lengths [m] and masses [kg] (Table I by default).
    """

    params: BipedParameters = field(default_factory=BipedParameters)

    @property
    def parameters(self) -> BipedParameters:
        return self.params

    @property
    def name(self) -> str:
        return PAPER_ROBOT

    @property
    def summary(self) -> str:
        return f"the paper's planar 9-link toe-foot biped ({self.parameters.total_mass:g} kg)"

    @property
    def full_model(self) -> pin.Model:
        return self.planar.model

    @functools.cached_property
    def visual(self) -> pin.GeometryModel:
        """The URDF's link cylinders."""
        return pin.buildGeomFromUrdfString(self.full_model, self.urdf_text, pin.GeometryType.VISUAL)

    @property
    def toe_joint(self) -> bool:
        return True

    @property
    def toe_off(self) -> float:
        return _DEFAULT_TOE_OFF

    @property
    def segment_feet(self) -> bool:
        return True

    @property
    def default_ik(self) -> str:
        """``neural-amortised``: the paper computes its IK with a neural network, and this one
        (one network per leg geometry, then Gauss-Newton on the exact FK) agrees with the
        closed form to 1e-9 rad over the stair envelope (tested), for a few ms more per plan
        once its network is trained and cached (``stairs warm``)."""
        return DEFAULT_PAPER_IK

    @functools.cached_property
    def urdf_text(self) -> str:
        return to_urdf(self.parameters, name=PAPER_ROBOT)

    def foot_objects(self) -> tuple[list[tuple[int, pin.GeometryObject]], float]:
        """A thin capsule along each foot link (sole A->S, toe S->T), padded by its radius."""
        p, model = self.parameters, self.planar.model
        feet = []
        for leg, (sole, toe) in ((1, (p.l6, p.l7)), (2, (p.l8, p.l9))):
            for joint, length in ((f"A{leg}", sole), (f"S{leg}", toe)):
                jid = model.getJointId(joint)
                # The capsule's axis is its local z; the link runs along the joint's local x.
                turn = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.5 * np.pi, 0.0), np.array([0.5 * length, 0.0, 0.0]))
                feet.append(
                    (leg, pin.GeometryObject(f"foot{leg}_{joint}", jid, turn, coal.Capsule(FOOT_RADIUS, length)))
                )
        return feet, FOOT_RADIUS

    def whole_body(
        self, points: dict[str, np.ndarray], t: np.ndarray, q_planar: np.ndarray, lateral: np.ndarray | None = None
    ) -> np.ndarray:
        if lateral is not None and np.any(lateral):
            raise ValueError("the paper's robot is planar: its hip cannot move sideways")
        return q_planar

    def centre_of_mass(self, points: dict[str, np.ndarray]) -> np.ndarray:
        """The mass-weighted midpoints of the nine links (each link's mass sits at its middle in
        the URDF; tested equal to Pinocchio's), (n, 3) with y = 0."""
        p = self.parameters
        links = (("H", "K1", p.m1), ("K1", "A1", p.m2), ("H", "K2", p.m3), ("K2", "A2", p.m4), ("H", "U", p.m5),
                 ("A1", "S1", p.m6), ("S1", "T1", p.m7), ("A2", "S2", p.m8), ("S2", "T2", p.m9))  # fmt: skip
        xz = np.zeros_like(points["H"], dtype=float)
        for a, b, m in links:
            xz += 0.5 * m * (points[a] + points[b])
        xz /= p.total_mass
        return np.column_stack([xz[:, 0], np.zeros(xz.shape[0]), xz[:, 1]])
