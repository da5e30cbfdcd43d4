"""A biped of example-robot-data loaded in Pinocchio, with the sagittal geometry the planner needs."""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from stairs.exceptions import RequestError
from stairs.robot.catalogue import REAL_ROBOTS
from stairs.robot.parameters import BipedParameters, LegGeometry
from stairs.robot.robot_description import LegChain, RobotDescription

__all__ = ["RealRobot", "SagittalGeometry"]

# Share of the foot ahead of the ankle given to the planar toe link (it never bends: no toe joint).
_TOE_SHARE = 0.3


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
        hip_height_min: hip above the soles with the knee bent by ``min(pi/2, knee limit)``
            and the shank vertical, in [m].
        hip_offset: (x, z) of the hip point relative to the base frame, in [m].
        leg_y: lateral position of each sole relative to the base, in [m].
        knee_limit: largest knee bend the joint limits allow, in [rad].
        ankle_dorsiflexion: how far the ankle pitch joint lifts the toes towards the shank, and
        ankle_plantarflexion: how far it lowers them, from the neutral pose, in [rad].
        foot_reach: farthest point of the foot geometry, in the sagittal plane, from the
            planar foot (the segment from the sole point under the ankle to the toe tip), in
            [m]: a real foot is at most this much nearer the stairs than the planar foot.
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


@dataclass(frozen=True)
class RealRobot:
    """A real biped: its Pinocchio models, the legs' indices and the derived geometry.

    Build with :meth:`load` (models are loaded once per process).
    """

    description: RobotDescription
    model: pin.Model = field(repr=False)
    collision: pin.GeometryModel = field(repr=False)
    visual: pin.GeometryModel = field(repr=False)
    foot_geometry: pin.GeometryModel = field(repr=False)
    """The collision model, or the visual one where the feet have no collision geometry."""
    urdf_path: str
    geometry: SagittalGeometry
    leg_q: tuple[np.ndarray, np.ndarray] = field(repr=False)
    leg_v: tuple[np.ndarray, np.ndarray] = field(repr=False)
    sole_ids: tuple[int, int] = field(repr=False)
    masses: dict[str, float] = field(repr=False)
    sole_offsets: tuple[pin.SE3, pin.SE3] = field(repr=False)
    """Per leg, the sole frame relative to the foot point (under the ankle, on the sole, level)."""
    flexion: tuple[tuple[float, float, float], tuple[float, float, float]] = field(repr=False)
    """Per leg, the sign (+1 or -1) of the hip, knee and ankle pitch angles that flex them: the
    hip moves the knee forward, the knee moves the ankle back, the ankle lifts the toes. Models
    differ (and a model may mirror its legs' axes)."""

    @classmethod
    def load(cls, name: str) -> RealRobot:
        """The robot called ``name`` (a key of REAL_ROBOTS); a clear error lists the names otherwise."""
        if name not in REAL_ROBOTS:
            raise RequestError("robot.name", f"unknown robot {name!r}; valid choices: {', '.join(REAL_ROBOTS)}")
        return _load(name)

    @property
    def name(self) -> str:
        return self.description.name

    def neutral(self) -> np.ndarray:
        """The neutral configuration (base at the origin, upright), shape (nq,)."""
        return pin.neutral(self.model)

    def parameters(self) -> BipedParameters:
        """The planar biped the planner plans for this robot (Table I's numbering).

        The planar ankle point is the sole point under the real ankle, so the planar shank is
        the real shank plus the ankle height (exact with the foot at right angles to the shank,
        as at the neutral pose); the foot is the part ahead of the ankle. Masses are the sums
        of the model's bodies per segment.
        """
        g = self.geometry
        toe = _TOE_SHARE * g.foot_front
        sole = g.foot_front - toe
        m = self.masses
        shank = g.shank + g.ankle_height
        return BipedParameters(
            g.thigh, shank, g.thigh, shank, 0.3, sole, toe, sole, toe,
            m["thigh"], m["shank"], m["thigh"], m["shank"], m["torso"], (1 - _TOE_SHARE) * m["foot"],
            _TOE_SHARE * m["foot"], (1 - _TOE_SHARE) * m["foot"], _TOE_SHARE * m["foot"],
        )  # fmt: skip


@functools.cache
def _load(name: str) -> RealRobot:
    import example_robot_data  # imported here: loading it costs ~0.5 s and only real robots need it

    description = REAL_ROBOTS[name]
    wrapper = example_robot_data.load(name)
    model = wrapper.model
    data = model.createData()
    q = pin.neutral(model)
    pin.framesForwardKinematics(model, data, q)
    pin.updateGeometryPlacements(model, data, wrapper.collision_model, wrapper.collision_model.createData())

    def joint(jname: str) -> int:
        if not model.existJointName(jname):
            raise RuntimeError(f"{name}: the model has no joint {jname!r}")
        return int(model.getJointId(jname))

    legs = description.legs
    # The foot's extent comes from its collision geometry, or its visual mesh where a model has
    # no collision geometry on the foot (the human model).
    feet = wrapper.collision_model
    if not any(o.parentJoint == joint(legs[0].joints[-1]) for o in feet.geometryObjects):
        feet = wrapper.visual_model
    per_leg = [_leg_geometry(model, data, feet, leg, joint) for leg in legs]
    thigh, shank, ankle_h, front, back, hip, _, knee_limit, _ = (
        float(np.mean(values)) for values in zip(*per_leg, strict=True)
    )
    reach = max(m.foot_reach for m in per_leg)  # a bound: the larger foot's
    flexion = tuple(_flexion_signs(model, leg, joint) for leg in legs)
    ankle_q = model.joints[joint(legs[0].ankle)].idx_q
    ankle_limits = (float(model.lowerPositionLimit[ankle_q]), float(model.upperPositionLimit[ankle_q]))
    dorsi, plantar = (abs(ankle_limits[1]), abs(ankle_limits[0])) if flexion[0][2] > 0 else (
        abs(ankle_limits[0]), abs(ankle_limits[1]))  # fmt: skip
    hip_x = float(np.mean([data.oMi[joint(leg.hip)].translation[0] for leg in legs]))
    hip_z = float(np.mean([data.oMi[joint(leg.hip)].translation[2] for leg in legs]))
    bend = min(0.5 * math.pi, knee_limit)
    geometry = SagittalGeometry(
        thigh=thigh,
        shank=shank,
        ankle_height=ankle_h,
        foot_front=front,
        foot_back=back,
        hip_height_max=hip,
        hip_height_min=ankle_h + LegGeometry(thigh, shank, front, 0.0).reach_at_knee(bend),
        hip_offset=(hip_x, hip_z),
        leg_y=(per_leg[0].sole_y, per_leg[1].sole_y),
        knee_limit=knee_limit,
        ankle_dorsiflexion=dorsi,
        ankle_plantarflexion=plantar,
        foot_reach=reach,
    )
    leg_q = tuple(np.array([model.joints[joint(j)].idx_q for j in leg.joints]) for leg in legs)
    leg_v = tuple(np.array([model.joints[joint(j)].idx_v for j in leg.joints]) for leg in legs)
    sole_ids = tuple(int(model.getFrameId(leg.sole)) for leg in legs)
    masses = _segment_masses(model, legs, joint)
    offsets = []
    for leg, g in zip(legs, per_leg, strict=True):
        ankle = data.oMi[joint(leg.ankle)].translation
        foot_point = pin.SE3(np.eye(3), np.array([ankle[0], g.sole_y, ankle[2] - g.ankle_height]))
        offsets.append(foot_point.inverse() * data.oMf[model.getFrameId(leg.sole)])
    return RealRobot(
        description, model, wrapper.collision_model, wrapper.visual_model, feet, str(wrapper.urdf), geometry,
        leg_q, leg_v, sole_ids, masses, tuple(offsets), flexion,  # type: ignore[arg-type]  # two legs each
    )  # fmt: skip


class _LegMeasures(NamedTuple):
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


def _leg_geometry(
    model: pin.Model, data: pin.Data, collision: pin.GeometryModel, leg: LegChain, joint: Callable[[str], int]
) -> _LegMeasures:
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
        raise RuntimeError(f"no collision geometry on the foot joint {leg.joints[-1]!r}")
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
    return _LegMeasures(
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


def _flexion_signs(model: pin.Model, leg: LegChain, joint: Callable[[str], int]) -> tuple[float, float, float]:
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


def _segment_masses(model: pin.Model, legs: tuple[LegChain, LegChain], joint: Callable[[str], int]) -> dict[str, float]:
    def body(jname: str) -> float:
        return float(model.inertias[joint(jname)].mass)

    total = float(pin.computeTotalMass(model))
    leg = legs[0]
    knee_at = leg.joints.index(leg.knee)
    thigh = sum(body(j) for j in leg.joints[:knee_at])
    shank = body(leg.knee)
    foot = sum(body(j) for j in leg.joints[knee_at + 1 :])
    return {"thigh": thigh, "shank": shank, "foot": foot, "torso": total - 2 * (thigh + shank + foot)}
