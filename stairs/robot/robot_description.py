"""What the planner must know about a robot of example-robot-data: which joints make each leg."""

from __future__ import annotations

from dataclasses import dataclass

import pinocchio as pin

from stairs.exceptions import InvalidRobotModel

__all__ = ["LegChain", "RobotDescription"]


@dataclass(frozen=True)
class LegChain:
    """One leg of a real robot, named as in its URDF.

    Attributes:
        joints: the leg's joints from the pelvis to the foot (6 for the robots listed).
        hip: the joint whose centre is the sagittal hip point (the hip pitch joint).
        knee: the knee joint. ankle: the ankle pitch joint.
        sole: a frame on the foot whose pose the IK drives (at or under the ankle).
    """

    joints: tuple[str, ...]
    hip: str
    knee: str
    ankle: str
    sole: str


@dataclass(frozen=True)
class RobotDescription:
    """A biped of example-robot-data, by its loader name.

    Attributes:
        name: the loader name (``example_robot_data.load(name)``), also the request's ``robot.name``.
        summary: one line for ``stairs/info`` and the docs.
        legs: leg 1 (left) and leg 2 (right).
        toe_off: the foot's pitch at lift-off (the default ``foot.theta_b``), in [rad]: the
            whole rigid foot turns this far about its toe tip; too little and the rear ankle
            reaches its dorsiflexion limit in double support, too much and the swing ankle its
            plantar-flexion limit (docs/robots.md gives the window measured on the default stairs).
        toe_joint: whether the feet have a toe joint (none of the listed robots does).
    """

    name: str
    summary: str
    legs: tuple[LegChain, LegChain]
    toe_off: float
    toe_joint: bool = False

    def check(self, model: pin.Model) -> None:
        """Raise InvalidRobotModel (``legs.<side>.<what>``, with the valid names) unless every
        name exists in ``model`` and each leg is one chain of 1-DoF joints."""
        joints = tuple(model.names[j] for j in range(2, model.njoints))  # after the universe and the base
        frames = tuple(f.name for f in model.frames)
        for side, leg in enumerate(self.legs):
            for i, name in enumerate(leg.joints):
                if not model.existJointName(name):
                    raise InvalidRobotModel(f"legs.{side}.joints.{i}", f"the model has no joint {name!r}", joints)
                if model.joints[model.getJointId(name)].nq != 1:
                    raise InvalidRobotModel(f"legs.{side}.joints.{i}", f"joint {name!r} is not a 1-DoF joint")
            ids = [model.getJointId(name) for name in leg.joints]
            for i in range(1, len(ids)):
                if model.parents[ids[i]] != ids[i - 1]:
                    raise InvalidRobotModel(
                        f"legs.{side}.joints.{i}", f"joint {leg.joints[i]!r} is not a child of {leg.joints[i - 1]!r}"
                    )
            for role in ("hip", "knee", "ankle"):
                name = getattr(leg, role)
                if name not in leg.joints:
                    raise InvalidRobotModel(
                        f"legs.{side}.{role}", f"{name!r} is not one of the leg's joints", leg.joints
                    )
            if not model.existFrame(leg.sole):
                raise InvalidRobotModel(f"legs.{side}.sole", f"the model has no frame {leg.sole!r}", frames)
