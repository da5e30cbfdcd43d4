"""Leg IK of a real robot for all samples at once, against Pinocchio and the sequential solver."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from stairs.exceptions import RobotCannotFollow
from stairs.robot.batched_whole_body_ik import BatchedWholeBodyIK
from stairs.robot.leg_chain import LegChain
from stairs.robot.real_robot import RealRobot
from stairs.robot.sole_targets import sole_targets
from stairs.robot.whole_body_ik import WholeBodyIK
from tests.robot.test_whole_body_ik import _trajectory, assert_reaches

ROBOTS = ["talos_legs", "g1", "human", "romeo"]


@pytest.mark.parametrize("name", ROBOTS)
def test_the_chain_reproduces_pinocchio_frames_and_joint_axes(name: str) -> None:
    # The human model has unaligned revolute axes and a y-up root; the others RX/RY/RZ joints.
    robot = RealRobot.load(name)
    model, data = robot.model, robot.model.createData()
    n = 25
    pin.seed(7)
    q = np.array([pin.randomConfiguration(model) for _ in range(n)])  # every joint within its limits
    q[:, :3] = np.random.default_rng(7).uniform(-0.5, 0.5, (n, 3))
    q[:, 3:7] = (0.0, 0.0, 0.0, 1.0)  # upright, as the planner moves it
    root = np.tile(model.jointPlacements[1].homogeneous, (n, 1, 1))
    root[:, :3, 3] += q[:, :3] @ model.jointPlacements[1].rotation.T  # the free flyer's frame may be turned
    for leg in (0, 1):
        chain = LegChain.build(model, robot.sole_ids[leg], robot.leg_q[leg])
        rotation, position, axes, origins = chain.forward(root, q[:, chain.q_index])
        for i in range(n):
            pin.framesForwardKinematics(model, data, q[i])
            sole = data.oMf[robot.sole_ids[leg]]
            np.testing.assert_allclose(position[i], sole.translation, atol=1e-12)
            np.testing.assert_allclose(rotation[i], sole.rotation, atol=1e-12)
            pin.computeJointJacobians(model, data, q[i])
            jac = pin.getFrameJacobian(model, data, robot.sole_ids[leg], pin.LOCAL_WORLD_ALIGNED)[:, chain.v_index]
            np.testing.assert_allclose(jac[3:].T, axes[i], atol=1e-12)
            np.testing.assert_allclose(jac[:3].T, np.cross(axes[i], position[i] - origins[i]), atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["talos_legs", "g1"])
def test_reaches_sole_poses_like_the_sequential_solver(name: str) -> None:
    robot = RealRobot.load(name)
    n = 200
    _, base, soles = _trajectory(robot, n)
    t = np.arange(n) * 0.005
    targets = tuple(np.array([m.homogeneous for m in soles[leg]]) for leg in (0, 1))
    sol = BatchedWholeBodyIK(robot, stride=16).solve(base, targets, t)
    assert_reaches(robot, sol.q, soles, 1e-12)
    assert float(sol.position_error.max()) < 1.8e-12  # each component under 1e-12
    sequential = WholeBodyIK(robot).solve(base, soles, t)
    np.testing.assert_allclose(sol.q, sequential.q, atol=1e-8)
    assert int(sol.iterations.max()) <= 20


@pytest.mark.slow
def test_the_seed_networks_count_as_cached_where_their_files_are(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from stairs.ik.network_cache import NetworkCache

    robot = RealRobot.load("talos_legs")
    solver = BatchedWholeBodyIK(robot)
    _, base, soles = _trajectory(robot, 20)
    solver.solve(base, tuple(np.array([m.homogeneous for m in soles[leg]]) for leg in (0, 1)), np.arange(20) * 0.005)
    assert solver.seeds_cached()  # the solve trained or read both legs' networks
    trained = NetworkCache.current().store.directory
    monkeypatch.setenv("STAIRS_CACHE_DIR", str(tmp_path))
    assert not solver.seeds_cached()  # an empty cache: a plan would train them
    (tmp_path / "ik").mkdir()
    for file in trained.glob("leg-seed-*.npz"):
        shutil.copy(file, tmp_path / "ik" / file.name)
    assert solver.seeds_cached()  # found on disk, by their keys


@pytest.mark.slow
def test_an_unreachable_sole_is_named_like_the_sequential_solver_names_it() -> None:
    robot = RealRobot.load("talos_legs")
    _, base, soles = _trajectory(robot, 3)
    far = pin.SE3(soles[1][2].rotation, soles[1][2].translation - np.array([0.0, 0.0, 0.3]))
    targets = (np.array([m.homogeneous for m in soles[0]]), np.array([m.homogeneous for m in [*soles[1][:2], far]]))
    with pytest.raises(RobotCannotFollow) as err:
        BatchedWholeBodyIK(robot).solve(base, targets, np.array([0.0, 0.5, 1.0]))
    assert (err.value.leg, err.value.index, err.value.time) == (2, 2, 1.0)
    assert "at or beyond their limits: leg_right_4_joint (0.000 rad, limits [0.000, 2.618])" in str(err.value)


@pytest.mark.slow
def test_the_human_plan_is_solved_from_neighbours_where_the_crouch_fails(monkeypatch: pytest.MonkeyPatch) -> None:
    from stairs.planning.planner import plan
    from stairs.planning.request import parse_request

    request = {"robot": {"name": "human"}, "strategies": ["circular"], "rate_hz": 200, "balance": "multibody"}
    config = parse_request(request).to_config()
    robot = config.robot
    assert isinstance(robot, RealRobot)
    sp = plan(config).plans["circular"]
    base = np.zeros((sp.t.size, 3))
    base[:, 0] = sp.points["H"][:, 0] - robot.geometry.hip_offset[0]
    base[:, 2] = sp.points["H"][:, 1] - robot.geometry.hip_offset[1]
    targets = sole_targets(sp.points, robot.geometry.leg_y, robot.sole_offsets)
    model = robot.model
    solver = BatchedWholeBodyIK(robot)
    # From the crouch alone some samples settle with the foot turned against its limits ...
    chain = LegChain.build(model, robot.sole_ids[1], robot.leg_q[1])
    bounds = (model.lowerPositionLimit[chain.q_index], model.upperPositionLimit[chain.q_index])
    crouch = np.tile(WholeBodyIK(robot).crouch()[chain.q_index], (sp.t.size, 1))
    _, error, _ = solver._newton(chain, _roots(model, base), targets[1], crouch, bounds)
    assert np.any(np.abs(error).max(axis=1) > 1.0)
    # ... and the batched solver still answers every sample itself, as the sequential one does.
    reference = WholeBodyIK(robot).solve(base, tuple([pin.SE3(m) for m in targets[k]] for k in (0, 1)), sp.t)
    monkeypatch.setattr(WholeBodyIK, "solve", lambda *args: pytest.fail("fell back to the sequential solver"))
    sol = solver.solve(base, targets, sp.t)
    # Each error component is polished under 1e-12: the norms under sqrt(3) times that.
    assert float(sol.position_error.max()) < 1.8e-12
    assert float(sol.rotation_error.max()) < 1.8e-12
    legs = np.r_[robot.leg_q[0], robot.leg_q[1]]
    np.testing.assert_allclose(sol.q[:, legs], reference.q[:, legs], atol=1e-8)


def _roots(model: pin.Model, base: np.ndarray) -> np.ndarray:
    root = np.tile(model.jointPlacements[1].homogeneous, (base.shape[0], 1, 1))
    root[:, :3, 3] += base
    return root
