"""Leg IK of a real robot on Pinocchio frame Jacobians."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from stairs.exceptions import RobotCannotFollow
from stairs.robot.real_robot import RealRobot
from stairs.robot.whole_body_ik import WholeBodyIK


def _trajectory(robot: RealRobot, n: int) -> tuple[np.ndarray, np.ndarray, tuple[list[pin.SE3], list[pin.SE3]]]:
    """Sole poses from FK of known joint motions inside the limits, base moving forward."""
    model = robot.model
    data = model.createData()
    s = np.linspace(0.0, 1.0, n)
    qs = []
    for k in range(n):
        q = robot.neutral()
        q[0], q[2] = 0.05 * s[k], -0.05 - 0.03 * s[k]
        for leg, sign in ((robot.description.legs[0], 1.0), (robot.description.legs[1], -1.0)):
            for jname, angle in ((leg.hip, -0.4 - 0.1 * sign * s[k]), (leg.knee, 0.8 + 0.2 * s[k]), (leg.ankle, -0.4)):
                q[model.joints[model.getJointId(jname)].idx_q] = angle
        qs.append(q)
    soles: tuple[list[pin.SE3], list[pin.SE3]] = ([], [])
    for q in qs:
        pin.framesForwardKinematics(model, data, q)
        for leg in (0, 1):
            soles[leg].append(pin.SE3(data.oMf[robot.sole_ids[leg]]))
    return np.array(qs), np.array([q[:3] for q in qs]), soles


def assert_reaches(robot: RealRobot, q: np.ndarray, soles: tuple[list[pin.SE3], list[pin.SE3]], atol: float) -> None:
    """Pinocchio's FK of every configuration puts both sole frames on their targets, within
    ``atol`` [m] (and in rotation), and every joint is within its limits."""
    model, data = robot.model, robot.model.createData()
    for k, qk in enumerate(q):
        pin.framesForwardKinematics(model, data, qk)
        for leg in (0, 1):
            reached = data.oMf[robot.sole_ids[leg]]
            np.testing.assert_allclose(reached.translation, soles[leg][k].translation, atol=atol)
            np.testing.assert_allclose(reached.rotation, soles[leg][k].rotation, atol=atol)
    assert np.all(q >= model.lowerPositionLimit - 1e-12)
    assert np.all(q <= model.upperPositionLimit + 1e-12)


@pytest.mark.parametrize("name", ["talos_legs", "g1"])
def test_reaches_sole_poses_exactly_within_the_joint_limits(name: str) -> None:
    robot = RealRobot.load(name)
    _, base, soles = _trajectory(robot, 40)
    sol = WholeBodyIK(robot).solve(base, soles, np.arange(40) * 0.01)
    assert_reaches(robot, sol.q, soles, 1e-9)
    assert float(sol.position_error.max()) < 1e-9
    assert int(sol.iterations[1:].max()) <= 5  # warm starts


def test_an_unreachable_sole_is_an_error_naming_leg_time_and_limits() -> None:
    robot = RealRobot.load("talos_legs")
    _, base, soles = _trajectory(robot, 3)
    far = pin.SE3(soles[1][2].rotation, soles[1][2].translation - np.array([0.0, 0.0, 0.3]))
    with pytest.raises(RobotCannotFollow) as err:
        WholeBodyIK(robot).solve(base, (soles[0], [soles[1][0], soles[1][1], far]), np.array([0.0, 0.5, 1.0]))
    assert (err.value.leg, err.value.index, err.value.time) == (2, 2, 1.0)
    message = str(err.value)
    assert err.value.code == "infeasible"
    assert message.startswith(
        "robot.name: solver 'whole-body' failed for leg 2 at t = 1.0000 s: the talos_legs sole stays"
    )
    assert "at or beyond their limits: leg_right_4_joint (0.000 rad, limits [0.000, 2.618])" in message


def test_a_non_finite_target_is_an_error_not_nan_joints() -> None:
    robot = RealRobot.load("talos_legs")
    _, base, soles = _trajectory(robot, 3)
    bad = pin.SE3(soles[1][1].rotation, np.array([np.nan, 0.0, 0.0]))
    with pytest.raises(RobotCannotFollow) as err:
        WholeBodyIK(robot).solve(base, (soles[0], [soles[1][0], bad, soles[1][2]]), np.array([0.0, 0.5, 1.0]))
    assert (err.value.leg, err.value.index) == (2, 1)
