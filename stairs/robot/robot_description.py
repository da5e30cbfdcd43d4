"""What the planner must know about a robot of example-robot-data: which joints make each leg."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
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
        landing: the foot's pitch at touch-down (the default ``foot.theta_l``), in [rad]; None
            lands at ``toe_off``. Less than ``toe_off`` where the landing ankle, its leg reaching
            forward and down, meets its plantar-flexion limit (TALOS).
        toe_off_alternatives: further lift-off pitches [rad] (the default
            ``foot.theta_b_alternatives``), tried in turn where the plan at ``toe_off`` is
            refused: deep treads put the hip far ahead of the rear foot at lift-off, so its
            ankle needs a steeper one (TALOS, measured in docs/robots.md).
        landing_alternatives: further touch-down pitches [rad] (the default
            ``foot.theta_l_alternatives``), tried in turn where the plan at ``landing`` is
            refused: a high rise leaves a short leg no rest pose at a pitched landing, a low
            one no balance at a flat one (G1, docs/robots.md).
        lowers_at_lift_off: the hip holds its rest height until the rear foot lifts off (the
            default ``timing.t_lower`` is then ``timing.t2``); a short leg folds past its
            joints' limits under a hip that lowers from the step's start (G1).
    """

    name: str
    summary: str
    legs: tuple[LegChain, LegChain]
    toe_off: float
    toe_joint: bool = False
    landing: float | None = None
    toe_off_alternatives: tuple[float, ...] = ()
    landing_alternatives: tuple[float, ...] = ()
    lowers_at_lift_off: bool = False

    def check(self, model: pin.Model) -> None:
        """Raise InvalidRobotModel (``legs.<side>.<what>``, with the valid names) unless every
        name exists in ``model``, each leg is one chain of revolute 1-DoF joints with finite
        limits, hip before knee before ankle, its sole a frame on its foot (its last joint), and
        the two legs share no joint."""
        joints = tuple(model.names[j] for j in range(2, model.njoints))  # after the universe and the base
        frames = tuple(f.name for f in model.frames)
        for side, leg in enumerate(self.legs):
            for i, name in enumerate(leg.joints):
                where = f"legs.{side}.joints.{i}"
                if not model.existJointName(name):
                    raise InvalidRobotModel(where, f"the model has no joint {name!r}", joints)
                joint = model.joints[model.getJointId(name)]
                if joint.nq != 1 or not joint.shortname().startswith("JointModelR"):
                    raise InvalidRobotModel(
                        where, f"joint {name!r} is not a revolute 1-DoF joint ({joint.shortname()})"
                    )
                lo, hi = model.lowerPositionLimit[joint.idx_q], model.upperPositionLimit[joint.idx_q]
                if not (np.isfinite(lo) and np.isfinite(hi) and -10.0 <= lo < hi <= 10.0):
                    raise InvalidRobotModel(
                        where, f"joint {name!r} needs finite limits within 10 rad, got [{lo}, {hi}]"
                    )
            ids = [model.getJointId(name) for name in leg.joints]
            for i in range(1, len(ids)):
                if model.parents[ids[i]] != ids[i - 1]:
                    raise InvalidRobotModel(
                        f"legs.{side}.joints.{i}", f"joint {leg.joints[i]!r} is not a child of {leg.joints[i - 1]!r}"
                    )
            order = []
            for role in ("hip", "knee", "ankle"):
                name = getattr(leg, role)
                if name not in leg.joints:
                    raise InvalidRobotModel(
                        f"legs.{side}.{role}", f"{name!r} is not one of the leg's joints", leg.joints
                    )
                order.append(leg.joints.index(name))
            if not order[0] < order[1] < order[2]:
                raise InvalidRobotModel(f"legs.{side}", "the hip, knee and ankle must follow each other down the leg")
            matches = [f for f in model.frames if f.name == leg.sole]
            if not matches:
                raise InvalidRobotModel(f"legs.{side}.sole", f"the model has no frame {leg.sole!r}", frames)
            if len(matches) > 1:
                raise InvalidRobotModel(
                    f"legs.{side}.sole", f"{leg.sole!r} names {len(matches)} frames (a link and a joint)"
                )
            if matches[0].parentJoint != ids[-1]:
                raise InvalidRobotModel(
                    f"legs.{side}.sole",
                    f"frame {leg.sole!r} is not on the foot (the leg's last joint {leg.joints[-1]!r})",
                )
        shared = set(self.legs[0].joints) & set(self.legs[1].joints)
        if shared:
            raise InvalidRobotModel("legs.1.joints", f"the legs share joints: {', '.join(sorted(shared))}")
