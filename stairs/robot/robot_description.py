"""What the planner must know about a robot of example-robot-data: which joints make each leg."""

from __future__ import annotations

from dataclasses import dataclass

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
