"""The learned first guess of a real robot's leg IK: close to the answer, cached, same joints."""

from __future__ import annotations

import numpy as np
import pytest

import stairs.ik.network_cache as network_cache
from stairs.ik.leg_seed_network import LegSeedNetwork
from stairs.ik.leg_seed_weights import leg_seed_weights, pose_features, seed_guess, seed_key
from stairs.robot.batched_whole_body_ik import BatchedWholeBodyIK
from stairs.robot.leg_chain import LegChain
from stairs.robot.real_robot import RealRobot
from stairs.robot.whole_body_ik import WholeBodyIK
from tests.robot.test_whole_body_ik import _trajectory, assert_reaches


def _leg(robot: RealRobot, leg: int) -> tuple[LegChain, np.ndarray, np.ndarray, np.ndarray]:
    model = robot.model
    chain = LegChain.build(model, robot.sole_ids[leg], robot.leg_q[leg])
    crouch = WholeBodyIK(robot).crouch()
    low, high = BatchedWholeBodyIK(robot).seed_range(chain, leg, crouch)
    return chain, low, high, crouch[chain.q_index]


@pytest.mark.slow
def test_the_guess_is_near_the_joints_of_held_out_poses_and_far_nearer_than_the_crouch() -> None:
    robot = RealRobot.load("talos_legs")
    chain, low, high, rest = _leg(robot, 0)
    net = leg_seed_weights(chain, low, high)
    q = np.random.default_rng(11).uniform(low, high, (2000, low.size))  # not the training draw
    rotation, position, _, _ = chain.forward(np.tile(np.eye(4), (q.shape[0], 1, 1)), q)
    poses = np.zeros((q.shape[0], 4, 4))
    poses[:, :3, :3], poses[:, :3, 3], poses[:, 3, 3] = rotation, position, 1.0
    error = np.abs(seed_guess(net, poses) - q).max(axis=1)
    crouch = np.abs(rest - q).max(axis=1)
    assert float(np.median(error)) < 0.05
    assert float(np.median(error)) < 0.1 * float(np.median(crouch))


@pytest.mark.slow
def test_the_trained_network_is_read_back_from_the_disk_cache(monkeypatch: pytest.MonkeyPatch) -> None:
    robot = RealRobot.load("talos_legs")
    chain, low, high, _ = _leg(robot, 1)
    first = leg_seed_weights(chain, low, high)
    cache = network_cache.NetworkCache.current()
    assert cache.path(seed_key(chain, low, high, 0)).is_file()
    cache._memory.clear()  # a new process: only the file is left
    fitted: list[int] = []
    monkeypatch.setattr(LegSeedNetwork, "fit", lambda self, *a, **k: fitted.append(1) or 0.0)
    again = leg_seed_weights(chain, low, high)
    assert fitted == []  # loaded, not trained
    poses = np.tile(np.eye(4), (3, 1, 1))
    poses[:, 2, 3] = -0.8
    np.testing.assert_array_equal(seed_guess(first, poses), seed_guess(again, poses))
    assert seed_key(chain, low, high, 1) != seed_key(chain, low, high, 0)


@pytest.mark.slow
def test_learned_and_crouch_seeds_give_the_same_joints_the_learned_in_fewer_steps() -> None:
    robot = RealRobot.load("talos_legs")
    n = 400
    _, base, soles = _trajectory(robot, n)
    t = np.arange(n) * 0.005
    targets = tuple(np.array([m.homogeneous for m in soles[leg]]) for leg in (0, 1))
    learned = BatchedWholeBodyIK(robot, seed="learned").solve(base, targets, t)
    crouch = BatchedWholeBodyIK(robot, seed="crouch").solve(base, targets, t)
    assert_reaches(robot, learned.q, soles, 1e-12)
    np.testing.assert_allclose(learned.q, crouch.q, atol=1e-9)
    assert learned.iterations.sum() < crouch.iterations.sum()


def test_the_cached_arrays_answer_as_the_torch_network_does() -> None:
    """Untrained but random weights and a normalisation that is not the identity: a wrong layer,
    order, mean or scale in the arrays would answer otherwise."""
    import torch

    torch.manual_seed(3)
    net = LegSeedNetwork(6)
    with torch.no_grad():
        net.mean.copy_(torch.randn(9) * 0.3)
        net.scale.copy_(torch.rand(9) + 0.5)
    poses = np.tile(np.eye(4), (50, 1, 1))
    rng = np.random.default_rng(5)
    poses[:, :3, 3] = rng.uniform(-0.9, 0.3, (50, 3))
    with torch.no_grad():
        expected = net(torch.as_tensor(pose_features(poses), dtype=torch.float32)).numpy()
    np.testing.assert_allclose(seed_guess(net.weights(), poses), expected, atol=2e-6)
    assert float(np.ptp(expected)) > 0.1  # the layers do answer differently per pose
