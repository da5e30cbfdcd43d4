"""A plan's whole-body dynamics in 3-D: contact forces at the soles' points, joint torques, speeds."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from stairs.planning.feet import AIRBORNE
from stairs.planning.full_model import GRAVITY, contact_wrench, motion
from stairs.planning.stairs import Stairs
from stairs.robot.robot import Robot
from stairs.simulation.contact_qp import ContactQP
from stairs.simulation.foot_contacts import FootContacts
from stairs.simulation.support_polygon import margin

__all__ = ["DYNAMICS_RATE_HZ", "PlanDynamics", "root_dofs"]

_MOMENT_ARM = 1.0  # [m] a missing moment counts as the weight over this arm

DYNAMICS_RATE_HZ = 200.0
"""[Hz] at most the contact forces and torques are solved at (every sample up to it; a 1 kHz
plan every fifth): a QP a sample costs 0.2-0.5 ms. Speeds are checked at every sample."""


def root_dofs(model: pin.Model) -> int:
    """Velocity variables of the unactuated root: a free flyer's 6, the paper robot's x and z slides."""
    count = 0
    for j in range(1, model.njoints):
        kind = model.joints[j].shortname()
        if kind == "JointModelFreeFlyer" or (kind.startswith("JointModelP") and kind != "JointModelPlanar"):
            count += model.joints[j].nv
        else:
            break
    return count


@dataclass(frozen=True)
class PlanDynamics:
    """One strategy's motion as the full model needs it, at :attr:`index`'s samples.

    Attributes:
        joints: the actuated joints' names, as the model orders them.
        index: (k,) the samples solved (every one up to :data:`DYNAMICS_RATE_HZ`).
        t: (k,) their times [s].
        torques: (k, j) joint torques [N m] (or [N]) with the contact forces below.
        foot_forces: (k, 2, 3) each foot's total contact force [N], world axes (0 in the air).
        parts: the joints the feet's geometry hangs on (a rigid foot's ankle; the paper robot's
            foot and toe), leg 1's first; part_wrenches: (k, p, 6) the contact force [N] on
            each and its moment [N m] about that joint's origin, world axes.
        root_residual: (k, r) what the root's r unactuated variables would still need with the
            contact forces below [N, N m]: 0 where the forces make the motion.
        missing: (k, 6) the wrench no forces inside the friction pyramids give (outside help):
            force [N], moment [N m] about the touching points' centroid.
        zmp: (k, 2) the multibody ZMP in x and y [m]: where the contact wrench has no horizontal
            moment on the plane of the lowest touching point.
        support_margin: (k,) its signed distance [m] inside the convex hull of the touching
            points in x-y (both soles in double support; negative: outside).
        touch_gap: (k, 2) height [m] of each foot's lowest point above the tread under it while
            it is planned in contact (nan in the air): 0 where the foot's geometry meets the tread.
        times: (n,) every sample's time [s]; velocities: (n, j) joint speeds [rad/s] at each.
        effort: (j,) the model's ``effortLimit``; speed: (j,) its ``velocityLimit``.
        weight: the robot's weight [N].
    """

    joints: tuple[str, ...]
    index: np.ndarray
    t: np.ndarray
    torques: np.ndarray
    foot_forces: np.ndarray
    parts: tuple[str, ...]
    part_wrenches: np.ndarray
    root_residual: np.ndarray
    missing: np.ndarray
    zmp: np.ndarray
    support_margin: np.ndarray
    touch_gap: np.ndarray
    times: np.ndarray
    velocities: np.ndarray
    effort: np.ndarray
    speed: np.ndarray
    weight: float

    @classmethod
    def of(
        cls,
        robot: Robot,
        q: np.ndarray,
        t: np.ndarray,
        contact: np.ndarray,
        stairs: Stairs,
        friction: float,
        rate_hz: float = DYNAMICS_RATE_HZ,
    ) -> PlanDynamics:
        """For configurations ``q`` (n, nq) at ``t`` (n,) [s] with the feet's planned contact
        states ``contact`` (2, n) on ``stairs``, friction coefficient ``friction`` [1]."""
        model = robot.full_model
        data = model.createData()
        feet = FootContacts.of(robot)
        qp = ContactQP(friction)
        v, a = motion(model, q, t)
        step = max(1, round(1.0 / (rate_hz * float(np.median(np.diff(t))))) if t.size > 1 else 1)
        index = np.unique(np.r_[np.arange(0, t.size, step), t.size - 1])
        wrench = contact_wrench(model, q, t)[index]  # differences taken on the whole series
        root = root_dofs(model)
        torques = np.zeros((index.size, model.nv - root))
        residual = np.zeros((index.size, root))
        forces = np.zeros((index.size, 2, 3))
        missing = np.zeros((index.size, 6))
        gap = np.full((index.size, 2), np.nan)
        zmp = np.full((index.size, 2), np.nan)
        support = np.full(index.size, -np.inf)
        part_ids = [joint for leg in feet.parts for joint, _ in leg]
        part_wrenches = np.zeros((index.size, len(part_ids), 6))
        for row, i in enumerate(index):
            tau = pin.rnea(model, data, q[i], v[i], a[i]).copy()
            pin.computeJointJacobians(model, data, q[i])
            points, joints, legs = [], [], []
            for leg in (0, 1):
                if contact[leg, i] == AIRBORNE:
                    continue
                touching, owners = feet.touching(data, leg)
                gap[row, leg] = float(touching[:, 2].min() - stairs.surface(touching[:, 0]).max())
                points.append(touching)
                joints.append(owners)
                legs.append(np.full(owners.size, leg))
            stacked = np.concatenate(points) if points else np.zeros((0, 3))
            owner = np.concatenate(joints) if joints else np.zeros(0, dtype=int)
            leg_of = np.concatenate(legs) if legs else np.zeros(0, dtype=int)
            split = qp.split(stacked, wrench[row])
            missing[row] = split.missing
            f, n = wrench[row, :3], wrench[row, 3:]
            if stacked.shape[0] and f[2] > 0.0:
                z0 = float(stacked[:, 2].min())
                zmp[row] = ((z0 * f[0] - n[1]) / f[2], (z0 * f[1] + n[0]) / f[2])
                support[row] = margin(stacked[:, :2], zmp[row])
            for joint in np.unique(owner):
                mine = owner == joint
                f = split.forces[mine]
                origin = data.oMi[int(joint)].translation
                moment = np.cross(stacked[mine] - origin, f).sum(axis=0)
                leg = int(leg_of[mine][0])
                forces[row, leg] += f.sum(axis=0)
                part_wrenches[row, part_ids.index(int(joint))] = np.concatenate([f.sum(axis=0), moment])
                jacobian = pin.getJointJacobian(model, data, int(joint), pin.LOCAL_WORLD_ALIGNED)
                tau -= jacobian.T @ np.concatenate([f.sum(axis=0), moment])
            torques[row], residual[row] = tau[root:], tau[:root]
        names = tuple(model.names[j] for j in range(1, model.njoints) if model.joints[j].idx_v >= root)
        return cls(
            joints=names, index=index, t=t[index], torques=torques, foot_forces=forces,
            parts=tuple(model.names[j] for j in part_ids), part_wrenches=part_wrenches,
            root_residual=residual, missing=missing, zmp=zmp, support_margin=support, touch_gap=gap, times=t,
            velocities=v[:, root:],
            effort=np.asarray(model.effortLimit[root:]), speed=np.asarray(model.velocityLimit[root:]),
            weight=float(pin.computeTotalMass(model)) * GRAVITY,
        )  # fmt: skip

    @property
    def torque_ratio(self) -> np.ndarray:
        """(k, j) |torque| over ``effortLimit`` [1] (0 for a joint whose model gives no positive
        finite limit: a URDF's 0 says none)."""
        return _ratio(self.torques, self.effort)

    @property
    def speed_ratio(self) -> np.ndarray:
        """(n, j) |speed| over ``velocityLimit`` [1] (0 where the model gives none)."""
        return _ratio(self.velocities, self.speed)

    @property
    def help_ratio(self) -> np.ndarray:
        """(k,) outside help [1]: the larger of the missing force over the weight and the missing
        moment over the weight times 1 m (1e-3: a thousandth of the weight, or the pressure
        centre a millimetre beyond where the feet can put it); 0 where the feet make the motion."""
        force = np.linalg.norm(self.missing[:, :3], axis=1) / self.weight
        moment = np.linalg.norm(self.missing[:, 3:], axis=1) / (self.weight * _MOMENT_ARM)
        return np.maximum(force, moment)


def _ratio(values: np.ndarray, limits: np.ndarray) -> np.ndarray:
    """|values| over ``limits`` per column; 0 in a column whose limit is not positive and finite."""
    given = np.isfinite(limits) & (limits > 0.0)
    return np.abs(values) / np.where(given, limits, 1.0) * given
