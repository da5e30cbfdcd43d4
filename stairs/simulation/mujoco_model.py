"""The robot and the stairs as a MuJoCo model, written from the planning model itself."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from stairs.exceptions import RequestError
from stairs.planning.stairs import Stairs
from stairs.robot.robot import Robot
from stairs.simulation.mujoco_geometry import (
    CONTACT_TIME,
    add_feet,
    add_stairs,
    joint_kind,
    set_inertia,
    set_placement,
    world_axes,
)
from stairs.simulation.pd_gains import gains
from stairs.simulation.plan_dynamics import root_dofs

__all__ = ["ARMATURE", "CONTACT_TIME", "TIMESTEP", "SimModel"]

TIMESTEP = 0.0005
"""[s] MuJoCo's step: stiff contacts and PD stay stable at it."""

ARMATURE = 0.01
"""[kg m^2] rotor inertia of an actuated joint whose model gives none (a motor's; MuJoCo's
stability on light links); a model's own ``armature`` is kept where it is larger."""


@dataclass(frozen=True)
class SimModel:
    """A compiled MuJoCo model of a planned robot on its stairs.

    Attributes:
        model: the ``mujoco.MjModel``.
        planar: the root moves in x, z and pitch only (slides and a hinge); else a free joint.
        joints: the actuated joints' names (the planning model's, in its order).
        qpos_of, dof_of: MuJoCo's qpos and qvel address of each actuated joint.
        weld: the planning joint that became the root's pitch (the paper robot's torso, whose
            massless pelvis no motor could turn), or ""; weld_children: the joints that hung
            on that pelvis (the hips), measured from the welded body in MuJoCo.
        root_body: the root body's id; root_placement: the planning model's placement of its
            root joint (the human's turns its y-up model upright); root_y: where a planar root
            stays in y [m].
        feet: the MuJoCo body ids of each foot's contact geometry (leg 1, leg 2).
    """

    model: Any
    planar: bool
    joints: tuple[str, ...]
    qpos_of: tuple[int, ...]
    dof_of: tuple[int, ...]
    weld: str
    weld_children: tuple[str, ...]
    root_body: int
    feet: tuple[tuple[int, ...], tuple[int, ...]]
    root_placement: pin.SE3
    root_y: float

    @classmethod
    def build(cls, robot: Robot, stairs: Stairs, planar: bool, flat: np.ndarray, box_feet: bool = False) -> SimModel:
        """``robot``'s full model (a real robot's reduced model, the paper robot's nine links) with
        its feet's collision geometry, on ``stairs``; ``planar`` for the x-z-pitch root;
        ``flat`` a configuration (nq,) with both feet flat on a tread (the plan's first), which
        tells a mesh foot's sole from its top; ``box_feet`` puts a mesh foot's bounding box in
        its place (the sole the planner draws)."""
        import mujoco

        pmodel = robot.full_model
        root = root_dofs(pmodel)
        planar = planar or pmodel.joints[1].shortname() != "JointModelFreeFlyer"  # the paper robot's slides
        spec = mujoco.MjSpec()
        spec.option.timestep = TIMESTEP
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        spec.option.gravity = pmodel.gravity.linear
        add_stairs(spec, stairs)
        # The first joint past the root with mass: where the root's own (massless) frame
        # carries none, that body (the paper robot's torso) is welded to the root.
        first = next(j for j in range(1, pmodel.njoints) if pmodel.joints[j].idx_v >= root)
        root_joint = first - 1
        weld, weld_children = "", ()
        bodies: dict[int, Any] = {}
        base = spec.worldbody.add_body(name="root")
        set_placement(base, pin.SE3.Identity())
        mass = pmodel.inertias[root_joint].mass
        if mass < 1e-6:
            # A massless root: weld its heaviest child (the paper robot's torso) to it.
            children = [j for j in range(1, pmodel.njoints) if pmodel.parents[j] == root_joint]
            heavy = max(children, key=lambda j: pmodel.inertias[j].mass)
            weld = pmodel.names[heavy]
            weld_children = tuple(pmodel.names[j] for j in children if j != heavy)
            set_inertia(base, pmodel.inertias[heavy], pmodel.jointPlacements[heavy])
            bodies[heavy] = base
        else:
            set_inertia(base, pmodel.inertias[root_joint], pin.SE3.Identity())
        bodies[root_joint] = base
        placement = pmodel.jointPlacements[root_joint] if root_joint == 1 else pin.SE3.Identity()
        root_y = 0.0
        if planar:
            # Slides along world x and z and a hinge about world y, given in the body's frame.
            free = pmodel.joints[1].shortname() == "JointModelFreeFlyer"
            if free:
                data = pmodel.createData()
                pin.forwardKinematics(pmodel, data, flat)
                root_y = float(data.oMi[1].translation[1])
            set_placement(base, pin.SE3(placement.rotation, np.array([0.0, root_y, 0.0])))
            for name, kind, axis in (("root_x", "slide", (1, 0, 0)), ("root_z", "slide", (0, 0, 1)),
                                     ("root_pitch", "hinge", (0, 1, 0))):  # fmt: skip
                base.add_joint(name=name, type=getattr(mujoco.mjtJoint, f"mjJNT_{kind.upper()}"),
                               axis=placement.rotation.T @ np.array(axis, dtype=float))  # fmt: skip
        else:
            base.add_freejoint(name="root")
        names = []
        for j in range(1, pmodel.njoints):
            if j in bodies or pmodel.joints[j].idx_v < root:
                continue
            body = bodies[pmodel.parents[j]].add_body(name=pmodel.names[j])
            set_placement(body, pmodel.jointPlacements[j])
            set_inertia(body, pmodel.inertias[j], pin.SE3.Identity())
            # No position limits: the plan keeps them, and a limit hit is not what is measured.
            # The model's own rotor inertia where it has one (TALOS: 0.1 kg m^2), else ARMATURE.
            armature = max(float(pmodel.armature[pmodel.joints[j].idx_v]), ARMATURE)
            body.add_joint(name=pmodel.names[j], armature=armature, **joint_kind(pmodel.joints[j]))
            bodies[j] = body
            effort = float(pmodel.effortLimit[pmodel.joints[j].idx_v])
            if not np.isfinite(effort) or effort <= 0.0:
                raise RequestError(
                    "robot",
                    f"joint {pmodel.names[j]} has no effort limit (effort {effort}): its motor cannot be simulated",
                )
            kp, kd = gains(effort)
            # force = ctrl - kp q - kd qdot (ctrl = tau_ff + kp q_ref + kd v_ref), clamped to the
            # effort limit: MuJoCo integrates the damping implicitly, stable on light links.
            spec.add_actuator(
                name=pmodel.names[j], target=pmodel.names[j], trntype=mujoco.mjtTrn.mjTRN_JOINT,
                gaintype=mujoco.mjtGain.mjGAIN_FIXED, gainprm=[1.0] + [0.0] * 9,
                biastype=mujoco.mjtBias.mjBIAS_AFFINE, biasprm=[0.0, -kp, -kd] + [0.0] * 7,
                forcelimited=True, forcerange=[-effort, effort],
            )  # fmt: skip
            names.append(pmodel.names[j])
        feet = add_feet(spec, robot, bodies, world_axes(pmodel, flat), box_feet)
        model = spec.compile()
        qpos = tuple(int(model.jnt_qposadr[model.joint(n).id]) for n in names)
        dofs = tuple(int(model.jnt_dofadr[model.joint(n).id]) for n in names)
        body_ids = tuple(tuple(model.body(b).id for b in leg) for leg in feet)
        return cls(model, planar, tuple(names), qpos, dofs, weld, weld_children, model.body("root").id,
                   (body_ids[0], body_ids[1]), placement, root_y)  # fmt: skip

    def state(self, robot: Robot, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """MuJoCo's (qpos, qvel) of the planning model's configuration ``q`` (nq,) and velocity
        ``v`` (nv,) (free flyer: position, (x, y, z, w), velocities in its own frame)."""
        pmodel = robot.full_model
        qpos, qvel = np.zeros(self.model.nq), np.zeros(self.model.nv)
        values = {pmodel.names[j]: (q[pmodel.joints[j].idx_q], v[pmodel.joints[j].idx_v])
                  for j in range(1, pmodel.njoints) if pmodel.joints[j].nq == 1}  # fmt: skip
        pitch, pitch_rate = values.get(self.weld, (0.0, 0.0))
        if pmodel.joints[1].shortname() == "JointModelFreeFlyer":
            # The root body's world pose: the joint's placement, then the free flyer's motion.
            local = pin.XYZQUATToSE3(q[:7])
            world = self.root_placement * local
            linear, angular = world.rotation @ v[:3], v[3:6]
            if self.planar:
                turn = world.rotation @ self.root_placement.rotation.T  # a pitch about world y
                pitch = float(np.arctan2(-turn[2, 0], turn[0, 0]))
                qpos[:3] = (world.translation[0], world.translation[2], pitch)
                qvel[:3] = (linear[0], linear[2], (world.rotation @ angular)[1])
            else:
                quaternion = pin.Quaternion(world.rotation)
                qpos[:3], qpos[3:7] = world.translation, (quaternion.w, quaternion.x, quaternion.y, quaternion.z)
                qvel[:3], qvel[3:6] = linear, angular
        else:  # slides x and z (the paper robot): the welded joint is the root's pitch
            x, z = (values[pmodel.names[j]] for j in (1, 2))
            qpos[:3], qvel[:3] = (x[0], z[0], pitch), (x[1], z[1], pitch_rate)
        for name, address, dof in zip(self.joints, self.qpos_of, self.dof_of, strict=True):
            angle, rate = values[name]
            if name in self.weld_children:  # measured from the welded body now
                angle, rate = angle - pitch, rate - pitch_rate
            qpos[address], qvel[dof] = angle, rate
        return qpos, qvel

    def acceleration(self, robot: Robot, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """MuJoCo's ``qacc`` of the planning model's acceleration ``a`` (nv,) at ``q``, ``v``: the
        joints' as they are, a free flyer's spatial acceleration as its origin's classical one in
        world axes (``R (a_lin + w x v_lin)``; MuJoCo's free joint differentiates its world
        velocity), its angular one as it is."""
        qacc = self.state(robot, q, a)[1]
        pmodel = robot.full_model
        if pmodel.joints[1].shortname() == "JointModelFreeFlyer":
            world = self.root_placement * pin.XYZQUATToSE3(q[:7])
            linear = world.rotation @ (a[:3] + np.cross(v[3:6], v[:3]))
            if self.planar:
                qacc[0], qacc[1] = linear[0], linear[2]
            else:
                qacc[:3] = linear
        return qacc

    def configuration(self, robot: Robot, qpos: np.ndarray) -> np.ndarray:
        """The planning model's configuration (nq,) of MuJoCo's ``qpos``: :meth:`state` undone."""
        pmodel = robot.full_model
        q = pin.neutral(pmodel)
        pitch = float(qpos[2]) if self.planar or self.weld else 0.0
        if pmodel.joints[1].shortname() == "JointModelFreeFlyer":
            if self.planar:
                rotation = pin.utils.rpyToMatrix(0.0, pitch, 0.0) @ self.root_placement.rotation
                world = pin.SE3(rotation, np.array([qpos[0], self.root_y, qpos[1]]))
            else:
                world = pin.XYZQUATToSE3(np.r_[qpos[:3], qpos[4:7], qpos[3]])
            q[:7] = pin.SE3ToXYZQUAT(self.root_placement.inverse() * world)
            pitch = 0.0
        else:
            q[pmodel.joints[1].idx_q], q[pmodel.joints[2].idx_q] = qpos[0], qpos[1]
            q[pmodel.joints[pmodel.getJointId(self.weld)].idx_q] = pitch
        for name, address in zip(self.joints, self.qpos_of, strict=True):
            offset = pitch if name in self.weld_children else 0.0
            q[pmodel.joints[pmodel.getJointId(name)].idx_q] = qpos[address] + offset
        return q
