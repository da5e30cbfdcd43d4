"""Measures of a real leg at the neutral pose, by Pinocchio forward kinematics: lengths, the
foot's extent from its geometry, which way its joints flex, and the segments' masses."""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from stairs.exceptions import InvalidRobotModel
from stairs.robot.robot_description import LegChain

__all__ = ["LegMeasures", "flexion_signs", "leg_measures", "segment_masses"]


class LegMeasures(NamedTuple):
    """One leg's measures at the neutral pose, in [m] and [rad] (SagittalGeometry averages them)."""

    thigh: float
    shank: float
    ankle_height: float
    foot_front: float
    foot_back: float
    hip_height: float
    sole_y: float
    knee_limit: float
    foot_reach: float


def leg_measures(
    model: pin.Model,
    data: pin.Data,
    collision: pin.GeometryModel,
    leg: LegChain,
    joint: Callable[[str], int],
    side: int,
) -> LegMeasures:
    """Leg ``side`` (0 left, 1 right)'s measures at the neutral pose ``data``, its foot's extent
    from the ``collision`` objects on its last joint."""
    hip = data.oMi[joint(leg.hip)].translation
    knee = data.oMi[joint(leg.knee)].translation
    ankle = data.oMi[joint(leg.ankle)].translation
    foot_joint = joint(leg.joints[-1])
    corners = []
    for obj in collision.geometryObjects:
        if obj.parentJoint != foot_joint:
            continue
        obj.geometry.computeLocalAABB()
        lo, hi = np.asarray(obj.geometry.aabb_local.min_), np.asarray(obj.geometry.aabb_local.max_)
        placement = data.oMi[foot_joint] * obj.placement
        for corner in np.array(np.meshgrid(*zip(lo, hi, strict=True))).T.reshape(-1, 3):
            corners.append(placement.act(corner))
    if not corners:
        raise InvalidRobotModel(
            f"legs.{side}.joints",
            f"the foot joint {leg.joints[-1]!r} carries no geometry (a box, cylinder or sphere; a "
            "request's URDF has its meshes left out)",
        )
    pts = np.array(corners)
    sole_z = float(pts[:, 2].min())
    sagittal = [0, 2]
    knee_id = joint(leg.knee)
    idx = model.joints[knee_id].idx_q
    # The knee bends one way; its limit on that side is how far it can bend.
    knee_limit = max(abs(float(model.upperPositionLimit[idx])), abs(float(model.lowerPositionLimit[idx])))
    # Sagittal distance of each corner from the planar foot, the segment under the ankle.
    front = float(pts[:, 0].max() - ankle[0])
    along = np.clip(pts[:, 0] - ankle[0], 0.0, front)
    reach = float(np.max(np.hypot(pts[:, 0] - ankle[0] - along, pts[:, 2] - sole_z)))
    return LegMeasures(
        float(np.linalg.norm((knee - hip)[sagittal])),
        float(np.linalg.norm((ankle - knee)[sagittal])),
        float(ankle[2] - sole_z),
        front,
        float(ankle[0] - pts[:, 0].min()),
        float(hip[2] - sole_z),
        float(data.oMf[model.getFrameId(leg.sole)].translation[1]),
        knee_limit,
        reach,
    )


def flexion_signs(model: pin.Model, leg: LegChain, joint: Callable[[str], int]) -> tuple[float, float, float]:
    """Which way the hip, knee and ankle pitch joints flex, by FK at the neutral pose."""
    data = model.createData()
    q0 = pin.neutral(model)

    def moved(jname: str) -> pin.Data:
        q = q0.copy()
        q[model.joints[joint(jname)].idx_q] += 1e-3
        pin.framesForwardKinematics(model, data, q)
        return data

    pin.framesForwardKinematics(model, data, q0)
    knee_x = float(data.oMi[joint(leg.knee)].translation[0])
    ankle_x = float(data.oMi[joint(leg.ankle)].translation[0] - data.oMi[joint(leg.knee)].translation[0])
    sole = model.getFrameId(leg.sole)
    forward = np.array(data.oMf[sole].rotation).T @ np.array([1.0, 0.0, 0.0])  # world x in the sole frame
    hip = 1.0 if float(moved(leg.hip).oMi[joint(leg.knee)].translation[0]) > knee_x else -1.0
    d = moved(leg.knee)
    shank_x = float(d.oMi[joint(leg.ankle)].translation[0] - d.oMi[joint(leg.knee)].translation[0])
    knee = 1.0 if shank_x < ankle_x else -1.0
    ankle = 1.0 if float((moved(leg.ankle).oMf[sole].rotation @ forward)[2]) > 0.0 else -1.0
    return hip, knee, ankle


def segment_masses(model: pin.Model, legs: tuple[LegChain, LegChain], joint: Callable[[str], int]) -> dict[str, float]:
    """Masses [kg] of the thigh (up to the knee), shank, foot and the rest (torso), from leg 1."""

    def body(jname: str) -> float:
        return float(model.inertias[joint(jname)].mass)

    total = float(pin.computeTotalMass(model))
    leg = legs[0]
    knee_at = leg.joints.index(leg.knee)
    thigh = sum(body(j) for j in leg.joints[:knee_at])
    shank = body(leg.knee)
    foot = sum(body(j) for j in leg.joints[knee_at + 1 :])
    return {"thigh": thigh, "shank": shank, "foot": foot, "torso": total - 2 * (thigh + shank + foot)}
