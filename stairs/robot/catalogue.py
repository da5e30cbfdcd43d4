"""The real bipeds the planner knows, from example-robot-data."""

from __future__ import annotations

from stairs.robot.robot_description import LegChain, RobotDescription

__all__ = ["PAPER_ROBOT", "REAL_ROBOTS", "ROBOT_NAMES", "URDF_ROBOT"]

PAPER_ROBOT = "paper_toe_foot"
"""The paper's planar 9-link toe-foot biped (Table I)."""

URDF_ROBOT = "urdf"
"""A biped described by the request itself: URDF text (``robot.urdf``) and its legs."""


def _leg(prefix: str, names: tuple[str, ...], hip: str, knee: str, ankle: str, sole: str) -> LegChain:
    full = tuple(prefix + n for n in names)
    return LegChain(full, prefix + hip, prefix + knee, prefix + ankle, sole)


REAL_ROBOTS: dict[str, RobotDescription] = {
    "talos_legs": RobotDescription(
        "talos_legs",
        "PAL Robotics TALOS, legs and pelvis (1.75 m humanoid)",
        tuple(  # type: ignore[arg-type]  # exactly two legs
            LegChain(
                tuple(f"leg_{side}_{k}_joint" for k in range(1, 7)),
                f"leg_{side}_3_joint",
                f"leg_{side}_4_joint",
                f"leg_{side}_5_joint",
                f"{side}_sole_link",
            )
            for side in ("left", "right")
        ),
        toe_off=0.6,
        landing=0.3,
        toe_off_alternatives=(0.9, 0.75),
    ),
    "romeo": RobotDescription(
        "romeo",
        "SoftBank Robotics Romeo (1.46 m humanoid)",
        tuple(  # type: ignore[arg-type]
            _leg(
                s,
                ("HipYaw", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll"),
                "HipPitch",
                "KneePitch",
                "AnklePitch",
                f"{s.lower()}_sole",
            )
            for s in ("L", "R")
        ),
        toe_off=0.3,
    ),
    "g1": RobotDescription(
        "g1",
        "Unitree G1 (1.32 m humanoid)",
        tuple(  # type: ignore[arg-type]
            _leg(
                f"{s}_",
                (
                    "hip_pitch_joint",
                    "hip_roll_joint",
                    "hip_yaw_joint",
                    "knee_joint",
                    "ankle_pitch_joint",
                    "ankle_roll_joint",
                ),
                "hip_pitch_joint",
                "knee_joint",
                "ankle_pitch_joint",
                f"{s}_ankle_roll_link",
            )
            for s in ("left", "right")
        ),
        toe_off=0.8,
        landing=0.3,
        landing_alternatives=(0.0,),
        lowers_at_lift_off=True,
    ),
    "human": RobotDescription(
        "human",
        "human body model of example-robot-data (1.75 m, 74.7 kg)",
        tuple(  # type: ignore[arg-type]
            _leg(
                f"{s}_",
                ("hip_Z", "hip_X", "hip_Y", "knee_Z", "ankle_Z", "ankle_X"),
                "hip_Z",
                "knee_Z",
                "ankle_Z",
                f"{s}_foot",
            )
            for s in ("left", "right")
        ),
        toe_off=1.0,
        landing=0.8,
    ),
}
"""Loader name -> description; leg 1 is the left leg."""

ROBOT_NAMES = (PAPER_ROBOT, *REAL_ROBOTS, URDF_ROBOT)
"""Every valid ``robot.name``."""
