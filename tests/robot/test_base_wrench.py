"""The contact wrench from Pinocchio's parallel RNEA below a world free flyer."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest

from stairs.robot.base_wrench import BaseWrench, openmp_threads
from stairs.robot.model import BipedModel
from stairs.robot.real_robot import RealRobot


def test_a_static_pose_is_held_by_its_weight_under_the_com() -> None:
    model = BipedModel.build().model
    rng = np.random.default_rng(3)
    q = rng.uniform(-1.0, 1.0, (9, model.nq))
    wrench = BaseWrench.build(model).wrench(q, np.zeros((9, model.nv)), np.zeros((9, model.nv)))
    data = model.createData()
    weight = pin.computeTotalMass(model) * 9.81
    for qi, w in zip(q, wrench, strict=True):
        com = pin.centerOfMass(model, data, qi)
        np.testing.assert_allclose(w[:3], [0.0, 0.0, weight], atol=1e-9)
        np.testing.assert_allclose(w[3:], np.cross(com, [0.0, 0.0, weight]), atol=1e-9)


def test_a_floating_robot_gets_its_own_base_wrench_moved_to_the_world() -> None:
    # TALOS has a free flyer of its own: RNEA's torque on it is the same wrench, in the base
    # frame about the base origin.
    robot = RealRobot.load("talos_legs")
    model = robot.model
    rng = np.random.default_rng(4)
    n = 6
    q = np.array([pin.randomConfiguration(model) for _ in range(n)])
    q[:, :3] = rng.uniform(-1.0, 1.0, (n, 3))
    v, a = rng.normal(size=(n, model.nv)), rng.normal(size=(n, model.nv))
    wrench = BaseWrench.build(model).wrench(q, v, a)
    data = model.createData()
    for i in range(n):
        tau = pin.rnea(model, data, q[i], v[i], a[i])
        base = pin.Force(tau[:3], tau[3:6])
        pin.forwardKinematics(model, data, q[i])  # rnea leaves data.oMi as it was
        world = data.oMi[1].act(base)  # to world axes, about the world origin
        np.testing.assert_allclose(wrench[i, :3], world.linear, atol=1e-8)
        np.testing.assert_allclose(wrench[i, 3:], world.angular, atol=1e-8)


def test_the_parallel_rnea_keeps_to_omp_num_threads(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("OMP_NUM_THREADS", "1")
    assert openmp_threads() == 1
    monkeypatch.setenv("OMP_NUM_THREADS", "not a number")
    assert openmp_threads() == min(4, len(os.sched_getaffinity(0)))
    monkeypatch.delenv("OMP_NUM_THREADS")
    assert openmp_threads() == min(4, len(os.sched_getaffinity(0)))


@pytest.mark.slow
def test_a_plan_leaves_torch_on_the_threads_the_environment_gives() -> None:
    """Pinocchio's call sets the process's OpenMP threads, which torch shares: a plan in a
    process given one thread must leave torch at one (it had two, and two such processes on two
    cores ran torch 4x slower)."""
    probe = (
        "import torch; from stairs.planning.planner import PlannerConfig, plan; "
        "plan(PlannerConfig(steps=1, rate_hz=100.0, ik='analytic')); print(torch.get_num_threads())"
    )
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, env=env, timeout=300, check=False
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "1"
