"""A real biped's mass seen from the side: trunk, thighs, shanks and feet, for a closed-form CoM."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from stairs.robot.robot_description import LegChain

__all__ = ["SagittalMass", "SegmentMass"]


@dataclass(frozen=True)
class SegmentMass:
    """One segment's mass [kg] and its centre of mass [m] in the segment's own frame: ``forward``
    and ``up`` from its upper joint, the frame turning with the segment (at the neutral pose,
    world x and z)."""

    mass: float
    forward: float
    up: float


@dataclass(frozen=True)
class SagittalMass:
    """Where a biped's mass is, segment by segment, from Pinocchio's bodies at the neutral pose
    (both legs averaged, as the rest of :class:`~stairs.robot.sagittal_geometry.SagittalGeometry`
    is: exact where they mirror each other across the sagittal plane, as every catalogue robot's
    do).

    The trunk is everything the hip pitch joints do not carry, from the hip point (the mean of the hip pitch joints),
    upright; a thigh runs from its hip pitch joint to its knee, a shank from the knee to the ankle
    pitch joint, a foot is the ankle's subtree, from the ankle. With the legs' joints in the
    sagittal plane this is the full model's CoM x exactly for any pitch of the thighs, shanks and
    feet (tested against Pinocchio's ``centerOfMass`` through the whole-body IK), closed form, so
    that an optimiser (CasADi) can hold it over a foot.
    """

    trunk: SegmentMass
    thigh: SegmentMass
    shank: SegmentMass
    foot: SegmentMass

    @property
    def total(self) -> float:
        """[kg] the whole robot."""
        return self.trunk.mass + 2.0 * (self.thigh.mass + self.shank.mass + self.foot.mass)

    @classmethod
    def measure(
        cls, model: pin.Model, data: pin.Data, legs: tuple[LegChain, LegChain], joint: Callable[[str], int]
    ) -> SagittalMass:
        """The segments of ``model`` at its neutral pose (``data`` is overwritten)."""
        pin.forwardKinematics(model, data, pin.neutral(model))

        def subtree(jname: str) -> tuple[float, np.ndarray]:
            """Mass and world CoM (x, z) of the bodies a joint carries, its own and below."""
            bodies = list(model.subtrees[joint(jname)])
            masses = np.array([model.inertias[i].mass for i in bodies])
            coms = np.array([data.oMi[i].act(model.inertias[i].lever) for i in bodies])[:, [0, 2]]
            total = float(masses.sum())
            return total, masses @ coms / total if total > 0.0 else np.zeros(2)

        def at(jname: str) -> np.ndarray:
            return np.asarray(data.oMi[joint(jname)].translation)[[0, 2]]

        def less(a: tuple[float, np.ndarray], b: tuple[float, np.ndarray]) -> tuple[float, np.ndarray]:
            mass = a[0] - b[0]
            return mass, (a[0] * a[1] - b[0] * b[1]) / mass if mass > 0.0 else np.zeros(2)

        def link(mass: tuple[float, np.ndarray], upper: np.ndarray, lower: np.ndarray) -> SegmentMass:
            if mass[0] <= 0.0:  # a massless segment adds nothing wherever it is
                return SegmentMass(0.0, 0.0, 0.0)
            e_up = (upper - lower) / np.linalg.norm(upper - lower)
            e_forward = np.array([e_up[1], -e_up[0]])
            d = mass[1] - upper
            return SegmentMass(mass[0], float(d @ e_forward), float(d @ e_up))

        parts: list[list[SegmentMass]] = [[], [], []]
        rest = subtree("universe")
        for leg in legs:
            # From the hip pitch joint down: the bodies above it (TALOS's, Romeo's hip yaw and
            # roll) move with the pelvis when the leg pitches, so they are the trunk's.
            whole, below_knee, below_ankle = subtree(leg.hip), subtree(leg.knee), subtree(leg.ankle)
            rest = less(rest, whole)
            parts[0].append(link(less(whole, below_knee), at(leg.hip), at(leg.knee)))
            parts[1].append(link(less(below_knee, below_ankle), at(leg.knee), at(leg.ankle)))
            d = below_ankle[1] - at(leg.ankle)
            parts[2].append(SegmentMass(below_ankle[0], float(d[0]), float(d[1])))
        hip = np.mean([at(leg.hip) for leg in legs], axis=0)
        trunk = SegmentMass(rest[0], float(rest[1][0] - hip[0]), float(rest[1][1] - hip[1]))
        thigh, shank, foot = (
            SegmentMass(*np.mean([(m.mass, m.forward, m.up) for m in p], axis=0).tolist()) for p in parts
        )
        return cls(trunk, thigh, shank, foot)

    def com_x(self, hip: Sequence[Any], legs: Sequence[tuple[Sequence[Any], Sequence[Any], float]]) -> Any:
        """The CoM x [m] with the hip point at ``hip`` (x, z) and each leg's ``(knee, ankle,
        foot pitch)``: knee and ankle (x, z) [m], the foot pitched toes-down by the pitch [rad];
        numpy arrays or CasADi expressions alike (only sums and products of them)."""
        m = self.trunk
        moment = m.mass * (hip[0] + m.forward)
        for knee, ankle, pitch in legs:
            for seg, upper, lower in ((self.thigh, hip, knee), (self.shank, knee, ankle)):
                # The segment's frame from its ends: up along lower -> upper, forward its normal.
                length = ((upper[0] - lower[0]) ** 2 + (upper[1] - lower[1]) ** 2) ** 0.5
                up_x, up_z = (upper[0] - lower[0]) / length, (upper[1] - lower[1]) / length
                moment = moment + seg.mass * (upper[0] + seg.forward * up_z + seg.up * up_x)
            c, s = _cos_sin(pitch)
            f = self.foot
            moment = moment + f.mass * (ankle[0] + f.forward * c + f.up * s)
        return moment / self.total


def _cos_sin(angle: Any) -> tuple[Any, Any]:
    """cos and sin of a number, an array or a CasADi expression (numpy's would warn on one)."""
    if isinstance(angle, (float, int, np.ndarray, np.floating)):
        return np.cos(angle), np.sin(angle)
    import casadi as ca

    return ca.cos(angle), ca.sin(angle)
