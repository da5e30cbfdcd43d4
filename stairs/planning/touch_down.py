"""The double-support pose in closed form, from the rear (stance) ankle and sole: where the front
foot's real ankle is, and where the full model's CoM is (numbers or CasADi expressions alike)."""

from __future__ import annotations

from typing import Any

from stairs.robot.sagittal_geometry import SagittalGeometry
from stairs.robot.sagittal_mass import SagittalMass

__all__ = ["front_ankle", "pose_com"]


def front_ankle(rise: float, tread: float, g: SagittalGeometry, pitch: Any, ops: Any) -> tuple[Any, Any]:
    """The front foot's real ankle (x, z) [m] from the rear ankle and sole, on stairs of ``rise``
    x ``tread`` [m]: its toe on the next tread where the rear toe is on this one (the gait's
    periodic placement), the foot pitched toes-down about it by ``pitch`` [rad] (``ops``: math,
    numpy or casadi)."""
    c, s = ops.cos(pitch), ops.sin(pitch)
    return tread + g.foot_front * (1.0 - c) + g.ankle_height * s, -rise + g.foot_front * s + g.ankle_height * c


def pose_com(
    g: SagittalGeometry, mass: SagittalMass, hip: tuple[Any, Any], leans: tuple[Any, Any], front: tuple[Any, Any],
    pitch: Any, ops: Any,
) -> Any:  # fmt: skip
    """The full model's CoM x [m] with the hip at ``hip`` (f, h), the rear foot flat, the front
    one's real ankle at ``front`` pitched ``pitch`` [rad], each knee placed by its shank's lean
    forward of vertical ``leans`` (rear, front) [rad] (trunk upright, :class:`SagittalMass`)."""
    rear = (0.0, g.ankle_height)
    knees = [
        (a[0] + g.shank * ops.sin(lean), a[1] + g.shank * ops.cos(lean))
        for a, lean in zip((rear, front), leans, strict=True)
    ]
    return mass.com_x(hip, ((knees[0], rear, 0.0), (knees[1], front, pitch)))
