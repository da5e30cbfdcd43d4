"""A 3-D biped loaded in Pinocchio (example-robot-data, or a URDF in the request), with the
sagittal geometry the planar planner needs."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from stairs.exceptions import InvalidParameter, InvalidRobotModel
from stairs.robot.catalogue import REAL_ROBOTS
from stairs.robot.leg_measures import flexion_signs, leg_measures, segment_masses
from stairs.robot.parameters import BipedParameters, LegGeometry
from stairs.robot.robot import Robot
from stairs.robot.robot_description import RobotDescription
from stairs.robot.sagittal_geometry import SagittalGeometry
from stairs.robot.sagittal_mass import SagittalMass
from stairs.robot.sole_targets import sole_targets
from stairs.robot.urdf_text import UrdfText

if TYPE_CHECKING:
    from stairs.robot.whole_body_solution import WholeBodySolution

__all__ = ["RealRobot"]

# Share of the foot ahead of the ankle given to the planar toe link (it never bends: no toe joint).
_TOE_SHARE = 0.3


@dataclass(frozen=True, eq=False)  # compared and hashed by identity: it holds models and arrays
class RealRobot(Robot):
    """A real biped: its Pinocchio models, the legs' indices and the derived geometry.

    Build with :meth:`load` (a robot of example-robot-data, loaded once per process) or
    :meth:`from_urdf` (URDF text, e.g. a request's); both check the description against the
    model (:meth:`build`).
    """

    description: RobotDescription
    model: pin.Model = field(repr=False)
    collision: pin.GeometryModel = field(repr=False)
    visual: pin.GeometryModel = field(repr=False)
    foot_geometry: pin.GeometryModel = field(repr=False)
    """The collision model, or the visual one where the feet have no collision geometry."""
    urdf_path: str | None
    """The package's URDF file (example-robot-data); None for a robot built from text."""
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
    source: UrdfText | None = field(default=None, repr=False)
    """The checked URDF text of a robot built from text."""

    @classmethod
    def load(cls, name: str) -> RealRobot:
        """The robot called ``name`` (a key of REAL_ROBOTS); a clear error lists the names otherwise."""
        if name not in REAL_ROBOTS:
            raise InvalidRobotModel("name", f"unknown robot {name!r}", tuple(REAL_ROBOTS))
        return _load(name)

    @classmethod
    def from_urdf(cls, text: str, description: RobotDescription) -> RealRobot:
        """A biped from URDF ``text`` on a free-flying base; no file is read (meshes are left
        out, :class:`~stairs.robot.urdf_text.UrdfText`). Raises InvalidRobotModel naming the
        part (``urdf``, ``legs.0.knee``, ...) that cannot make a biped."""
        urdf = UrdfText.parse(text)
        try:
            model = pin.buildModelFromXML(urdf.text, pin.JointModelFreeFlyer())
            collision = pin.buildGeomFromUrdfString(model, urdf.text, pin.GeometryType.COLLISION)
            visual = pin.buildGeomFromUrdfString(model, urdf.text, pin.GeometryType.VISUAL)
        except (RuntimeError, ValueError) as err:  # Pinocchio's words for a URDF it cannot read
            raise InvalidRobotModel("urdf", f"Pinocchio cannot read it: {str(err).strip()[:300]}") from None
        return cls.build(description, model, collision, visual, None, urdf)

    @classmethod
    def build(
        cls,
        description: RobotDescription,
        model: pin.Model,
        collision: pin.GeometryModel,
        visual: pin.GeometryModel,
        urdf_path: str | None,
        source: UrdfText | None = None,
    ) -> RealRobot:
        """Measure the robot: its legs checked against the model, its sagittal geometry by FK
        at the neutral pose."""
        description.check(model)
        robot = cls(description, model, collision, visual, urdf_path=urdf_path, source=source, **_measure(
            model, collision, visual, description))  # fmt: skip
        try:
            robot.parameters  # noqa: B018  # measured now, so that a robot that makes no biped is refused here
        except InvalidParameter as err:
            raise InvalidRobotModel(
                "urdf", f"the planar biped measured from it has {err.parameter} = {err.value!r}: {err.reason}"
            ) from None
        return robot

    @property
    def name(self) -> str:
        return self.description.name

    @property
    def summary(self) -> str:
        return self.description.summary

    @property
    def full_model(self) -> pin.Model:
        return self.model

    @property
    def toe_joint(self) -> bool:
        return self.description.toe_joint

    @property
    def toe_off(self) -> float:
        return self.description.toe_off

    @property
    def heel(self) -> float:
        return self.geometry.foot_back

    @property
    def ankle_height(self) -> float:
        return self.geometry.ankle_height

    @property
    def three_dimensional(self) -> bool:
        return True

    @property
    def foot_reach(self) -> float:
        return self.geometry.foot_reach

    @property
    def joint_geometry(self) -> SagittalGeometry:
        return self.geometry

    @property
    def urdf_text(self) -> str | None:
        return self.source.text if self.source is not None else None

    @property
    def leg_joints(self) -> tuple[tuple[str, int], ...]:
        return tuple(
            (name, int(q))
            for leg, columns in zip(self.description.legs, self.leg_q, strict=True)
            for name, q in zip(leg.joints, columns, strict=True)
        )

    @property
    def urdf_name(self) -> str:
        return self.source.name if self.source is not None else self.name

    def neutral(self) -> np.ndarray:
        """The neutral configuration (base at the origin, upright), shape (nq,)."""
        return pin.neutral(self.model)

    @functools.cached_property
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

    def foot_objects(self) -> tuple[list[tuple[int, pin.GeometryObject]], float]:
        """The geometry the model puts on each foot joint. A mesh counts as its convex hull: an
        outer bound of the foot (so no collision is missed), and coal measures a hull against a
        box in ~13 us where the mesh takes ~5 ms."""
        import coal

        feet = []
        for leg, chain in enumerate(self.description.legs, start=1):
            jid = self.model.getJointId(chain.joints[-1])
            for obj in self.foot_geometry.geometryObjects:
                if obj.parentJoint != jid:
                    continue
                shape = obj.geometry
                if isinstance(shape, coal.BVHModelBase):
                    shape.buildConvexHull(False, "Qt")
                    shape = shape.convex
                feet.append((leg, pin.GeometryObject(obj.name, jid, obj.placement, shape)))
        return feet, 0.0

    def whole_body(
        self, points: dict[str, np.ndarray], t: np.ndarray, q_planar: np.ndarray, lateral: np.ndarray | None = None
    ) -> np.ndarray:
        return self.solve_whole_body(points, t, lateral).q

    def solve_whole_body(
        self, points: dict[str, np.ndarray], t: np.ndarray, lateral: np.ndarray | None = None
    ) -> WholeBodySolution:
        """Joint trajectories that put the hips on H, moved sideways by ``lateral`` (n,) [m]
        where given, and the soles on the planned feet, every sample at once
        (:class:`~stairs.robot.batched_whole_body_ik.BatchedWholeBodyIK`), with the solver's
        errors and iterations."""
        from stairs.robot.batched_whole_body_ik import BatchedWholeBodyIK

        hip = points["H"]
        base = np.zeros((hip.shape[0], 3))
        base[:, 0] = hip[:, 0] - self.geometry.hip_offset[0]
        if lateral is not None:
            base[:, 1] = lateral
        base[:, 2] = hip[:, 1] - self.geometry.hip_offset[1]
        targets = sole_targets(points, self.geometry.leg_y, self.sole_offsets)
        return BatchedWholeBodyIK(self).solve(base, targets, t)

    def notes(self, theta_b: float, theta_l: float | None = None, heel_hold: float = 0.0) -> list[str]:
        notes = super().notes(theta_b, theta_l, heel_hold)
        if self.source is not None and self.source.left_out:
            notes.append(
                f"robot.urdf: mesh geometry left out of {len(self.source.left_out)} links (a request reads no "
                f"file): {', '.join(self.source.left_out[:10])}{', ...' if len(self.source.left_out) > 10 else ''}"
            )
        return notes

    def describe(self) -> dict[str, Any]:
        from dataclasses import asdict

        out = super().describe()
        out["summary"] = self.summary
        out["geometry"] = asdict(self.geometry)
        out["leg_joints"] = [list(leg.joints) for leg in self.description.legs]
        return out


def _measure(
    model: pin.Model, collision: pin.GeometryModel, visual: pin.GeometryModel, description: RobotDescription
) -> dict[str, Any]:
    """The measured fields of a RealRobot, by FK at the neutral pose."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))

    def joint(jname: str) -> int:
        return int(model.getJointId(jname))

    legs = description.legs
    # The foot's extent comes from its collision geometry, or its visual mesh where a model has
    # no collision geometry on the foot (the human model).
    feet = collision
    if not any(o.parentJoint == joint(legs[0].joints[-1]) for o in feet.geometryObjects):
        feet = visual
    per_leg = [leg_measures(model, data, feet, leg, joint, side) for side, leg in enumerate(legs)]
    thigh, shank, ankle_h, front, back, hip, _, knee_limit, _ = (
        float(np.mean(values)) for values in zip(*per_leg, strict=True)
    )
    reach = max(m.foot_reach for m in per_leg)  # a bound: the larger foot's
    flexion = tuple(flexion_signs(model, leg, joint) for leg in legs)
    ankle_q = model.joints[joint(legs[0].ankle)].idx_q
    ankle_limits = (float(model.lowerPositionLimit[ankle_q]), float(model.upperPositionLimit[ankle_q]))
    dorsi, plantar = (abs(ankle_limits[1]), abs(ankle_limits[0])) if flexion[0][2] > 0 else (
        abs(ankle_limits[0]), abs(ankle_limits[1]))  # fmt: skip
    bend = min(0.5 * math.pi, knee_limit)
    offsets = []
    for leg, g in zip(legs, per_leg, strict=True):
        ankle = data.oMi[joint(leg.ankle)].translation
        foot_point = pin.SE3(np.eye(3), np.array([ankle[0], g.sole_y, ankle[2] - g.ankle_height]))
        offsets.append(foot_point.inverse() * data.oMf[model.getFrameId(leg.sole)])
    geometry = SagittalGeometry(
        thigh=thigh,
        shank=shank,
        ankle_height=ankle_h,
        foot_front=front,
        foot_back=back,
        hip_height_max=hip,
        hip_height_min=ankle_h + LegGeometry(thigh, shank, front, 0.0).reach_at_knee(bend),
        hip_offset=(
            float(np.mean([data.oMi[joint(leg.hip)].translation[0] for leg in legs])),
            float(np.mean([data.oMi[joint(leg.hip)].translation[2] for leg in legs])),
        ),
        leg_y=(per_leg[0].sole_y, per_leg[1].sole_y),
        knee_limit=knee_limit,
        ankle_dorsiflexion=dorsi,
        ankle_plantarflexion=plantar,
        foot_reach=reach,
        mass=SagittalMass.measure(model, model.createData(), legs, joint),
    )
    return {
        "foot_geometry": feet,
        "geometry": geometry,
        "leg_q": tuple(np.array([model.joints[joint(j)].idx_q for j in leg.joints]) for leg in legs),
        "leg_v": tuple(np.array([model.joints[joint(j)].idx_v for j in leg.joints]) for leg in legs),
        "sole_ids": tuple(int(model.getFrameId(leg.sole)) for leg in legs),
        "masses": segment_masses(model, legs, joint),
        "sole_offsets": tuple(offsets),
        "flexion": flexion,
    }


@functools.cache
def _load(name: str) -> RealRobot:
    import example_robot_data  # imported here: loading it costs ~0.5 s and only real robots need it

    wrapper = example_robot_data.load(name)
    return RealRobot.build(
        REAL_ROBOTS[name], wrapper.model, wrapper.collision_model, wrapper.visual_model, str(wrapper.urdf)
    )
