"""A real leg seen from the side: the measures the planar planner takes from a 3-D biped."""

from __future__ import annotations

from dataclasses import dataclass

from stairs.robot.sagittal_mass import SagittalMass

__all__ = ["SagittalGeometry"]


@dataclass(frozen=True)
class SagittalGeometry:
    """A real leg seen from the side at the neutral pose, by Pinocchio forward kinematics.

    Attributes:
        thigh: hip pitch joint to knee, in the sagittal (x, z) plane, in [m].
        shank: knee to ankle pitch joint, in [m].
        ankle_height: ankle pitch joint above the lowest point of the foot, in [m].
        foot_front: ankle to the foremost point of the foot, along x, in [m].
        foot_back: ankle to the hindmost point of the foot (the heel), in [m].
        hip_height_max: hip above the soles standing with straight legs, in [m].
        hip_height_min: hip above the soles with the knee bent by ``min(pi/2, knee limit)``:
            the ankle height plus the hip-to-ankle distance at that bend, in [m].
        hip_offset: (x, z) of the hip point relative to the base frame, in [m].
        leg_y: lateral position of each sole relative to the base, in [m].
        knee_limit: largest knee bend the joint limits allow, in [rad].
        ankle_dorsiflexion: how far the ankle pitch joint lifts the toes towards the shank, and
        ankle_plantarflexion: how far it lowers them, from the neutral pose, in [rad].
        foot_reach: farthest point of the foot geometry, in the sagittal plane, from the
            planar foot (the segment from the sole point under the ankle to the toe tip), in
            [m]: a real foot is at most this much nearer the stairs than the planar foot.
        mass: where the robot's mass is, segment by segment (None: not measured, and the rest
            pose then keeps the hip, not the CoM, over the stance foot).
    """

    thigh: float
    shank: float
    ankle_height: float
    foot_front: float
    foot_back: float
    hip_height_max: float
    hip_height_min: float
    hip_offset: tuple[float, float]
    leg_y: tuple[float, float]
    knee_limit: float
    ankle_dorsiflexion: float
    ankle_plantarflexion: float
    foot_reach: float
    mass: SagittalMass | None = None
