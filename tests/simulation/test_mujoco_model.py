"""The MuJoCo model written from the planning model: same kinematics, same dynamics, same poses."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from stairs.planning.stairs import Stairs
from stairs.robot.paper_robot import PaperRobot
from stairs.robot.robot import Robot
from stairs.simulation.mujoco_model import ARMATURE, SimModel

mujoco = pytest.importorskip("mujoco")

STAIRS = Stairs(rise=0.17, tread=0.29, steps=2, foot=0.15, heel=0.12)


def _robot(name: str) -> Robot:
    if name == "paper":
        return PaperRobot()
    from stairs.robot.real_robot import RealRobot

    return RealRobot.load(name)


def _random_state(robot: Robot, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A configuration near the neutral one (an upright root), a velocity and an acceleration."""
    model = robot.full_model
    q = pin.neutral(model)
    free = model.joints[1].shortname() == "JointModelFreeFlyer"
    start = 7 if free else 0
    q[start:] += rng.uniform(-0.4, 0.4, model.nq - start)
    v = rng.uniform(-1.0, 1.0, model.nv)
    a = rng.uniform(-2.0, 2.0, model.nv)
    if free:
        v[3:6] = a[3:6] = 0.0  # the planner's root never turns: velocities map as vectors
    return q, v, a


@pytest.mark.parametrize(
    ("name", "planar"), [("paper", True), ("talos_legs", False), ("talos_legs", True), ("human", False)]
)
def test_bodies_sit_where_pinocchio_puts_them_and_the_state_maps_back(name: str, planar: bool) -> None:
    robot = _robot(name)
    model = robot.full_model
    rng = np.random.default_rng(4)
    flat = pin.neutral(model)
    sim = SimModel.build(robot, STAIRS, planar, flat)
    data, pdata = mujoco.MjData(sim.model), model.createData()
    for _ in range(5):
        q, v, _ = _random_state(robot, rng)
        if planar and model.joints[1].shortname() == "JointModelFreeFlyer":
            q[1] = sim.root_y  # a planar root stays where it was built
        data.qpos[:], data.qvel[:] = sim.state(robot, q, v)
        mujoco.mj_kinematics(sim.model, data)
        pin.forwardKinematics(model, pdata, q)
        for name_j in sim.joints:
            j = model.getJointId(name_j)
            body = sim.model.body(name_j).id
            np.testing.assert_allclose(data.xpos[body], pdata.oMi[j].translation, atol=1e-9)
        np.testing.assert_allclose(sim.configuration(robot, data.qpos), q, atol=1e-9)


@pytest.mark.parametrize("name", ["talos_legs", "human"])
def test_mujocos_inverse_dynamics_is_pinocchios_rnea_plus_the_armature(name: str) -> None:
    """Two solvers, one model: with contacts off, ``qfrc_inverse`` equals RNEA's torques on the
    actuated joints, plus the rotor inertia MuJoCo adds times their accelerations."""
    robot = _robot(name)
    model = robot.full_model
    sim = SimModel.build(robot, STAIRS, False, pin.neutral(model))
    sim.model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    data, pdata = mujoco.MjData(sim.model), model.createData()
    rng = np.random.default_rng(9)
    for _ in range(3):
        q, v, a = _random_state(robot, rng)
        data.qpos[:], data.qvel[:] = sim.state(robot, q, v)
        data.qacc[:] = sim.state(robot, q, a)[1]
        mujoco.mj_inverse(sim.model, data)
        tau = pin.rnea(model, pdata, q, v, a)
        dofs = [model.joints[model.getJointId(n)].idx_v for n in sim.joints]
        # Pinocchio's RNEA counts the model's own armature; MuJoCo has at least ARMATURE.
        extra = np.maximum(model.armature[dofs], ARMATURE) - model.armature[dofs]
        expected = tau[dofs] + extra * a[dofs]
        np.testing.assert_allclose(
            data.qfrc_inverse[list(sim.dof_of)], expected, atol=1e-6 * max(1.0, np.abs(expected).max())
        )


def test_the_paper_robots_torso_is_the_root_and_its_hips_are_measured_from_it() -> None:
    robot = PaperRobot()
    sim = SimModel.build(robot, STAIRS, True, pin.neutral(robot.full_model))
    assert sim.weld == "torso"
    assert set(sim.weld_children) == {"hip1", "hip2"}
    assert "torso" not in sim.joints  # no motor turns a torso against a pelvis that cannot turn
    q = pin.neutral(robot.full_model)
    model = robot.full_model
    q[model.joints[model.getJointId("torso")].idx_q] = 0.2
    q[model.joints[model.getJointId("hip1")].idx_q] = 0.5
    qpos, _ = sim.state(robot, q, np.zeros(model.nv))
    assert qpos[2] == pytest.approx(0.2)  # the root's pitch
    assert qpos[sim.qpos_of[sim.joints.index("hip1")]] == pytest.approx(0.3)


def test_a_rigid_pose_with_its_centre_of_mass_over_the_soles_stands() -> None:
    """TALOS held stiffly in a standing pose, its CoM 1 cm behind the flat of its soles' front:
    the soles' contacts hold it (a sole resting on its lowest vertices alone would tip)."""
    robot = _robot("talos_legs")
    model = robot.full_model
    q = robot.neutral().copy()
    sim = SimModel.build(robot, STAIRS, False, q)
    data = mujoco.MjData(sim.model)
    pdata = model.createData()
    pin.forwardKinematics(model, pdata, q)
    lowest = min(pdata.oMi[j].translation[2] for j in (model.getJointId("leg_left_6_joint"),))
    q[2] -= lowest - robot.joint_geometry.ankle_height  # soles on the landing (z = 0)
    data.qpos[:] = sim.state(robot, q, np.zeros(model.nv))[0]
    sim.model.actuator_biasprm[:, 1] = -1e4
    target = data.qpos[list(sim.qpos_of)].copy()
    start = data.qpos[:3].copy()
    for _ in range(2000):
        data.ctrl[:] = 1e4 * target
        mujoco.mj_step(sim.model, data)
    assert np.linalg.norm(data.qpos[:3] - start) < 0.005


def test_a_turning_roots_acceleration_is_its_origins_in_world_axes() -> None:
    """MuJoCo's free joint differentiates its world velocity; Pinocchio's spatial acceleration
    differs from it by w x v: with both turning and moving, the inverse dynamics still agree."""
    robot = _robot("talos_legs")
    model = robot.full_model
    sim = SimModel.build(robot, STAIRS, False, pin.neutral(model))
    sim.model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    data, pdata = mujoco.MjData(sim.model), model.createData()
    rng = np.random.default_rng(12)
    q, v, a = _random_state(robot, rng)
    v[3:6], a[3:6] = (0.7, -0.4, 0.3), (1.0, 0.5, -2.0)
    data.qpos[:], data.qvel[:] = sim.state(robot, q, v)
    data.qacc[:] = sim.acceleration(robot, q, v, a)
    mujoco.mj_inverse(sim.model, data)
    tau = pin.rnea(model, pdata, q, v, a)
    dofs = [model.joints[model.getJointId(n)].idx_v for n in sim.joints]
    extra = np.maximum(model.armature[dofs], ARMATURE) - model.armature[dofs]
    np.testing.assert_allclose(
        data.qfrc_inverse[list(sim.dof_of)], tau[dofs] + extra * a[dofs], atol=1e-6 * np.abs(tau).max()
    )
