"""Real bipeds of example-robot-data: loading and the sagittal geometry derived from them."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from stairs.exceptions import InvalidRobotModel
from stairs.robot.catalogue import REAL_ROBOTS, ROBOT_NAMES
from stairs.robot.real_robot import RealRobot


@pytest.mark.parametrize("name", list(REAL_ROBOTS))
def test_geometry_is_the_models_own_forward_kinematics(name: str) -> None:
    robot = RealRobot.load(name)
    model, g = robot.model, robot.geometry
    data = model.createData()
    q = pin.neutral(model)
    # Independent of the derivation: bend the knee and check the thigh and shank lengths as
    # distances that stay constant, from a second FK of a different pose.
    leg = robot.description.legs[0]
    q[model.joints[model.getJointId(leg.knee)].idx_q] = 0.5 * g.knee_limit
    pin.forwardKinematics(model, data, q)
    hip, knee, ankle = (data.oMi[model.getJointId(j)].translation for j in (leg.hip, leg.knee, leg.ankle))
    assert np.linalg.norm((knee - hip)[[0, 2]]) == pytest.approx(g.thigh, abs=1e-6)
    assert np.linalg.norm((ankle - knee)[[0, 2]]) == pytest.approx(g.shank, abs=1e-6)
    # Standing straight the hip is the leg plus the ankle height above the soles.
    assert g.hip_height_max == pytest.approx(g.thigh + g.shank + g.ankle_height, abs=2e-3)
    assert 0.0 < g.ankle_height < 0.15
    assert 0.05 < g.foot_front < 0.25
    assert g.hip_height_min < g.hip_height_max
    assert g.leg_y[0] > 0.0 > g.leg_y[1]  # leg 1 is the left leg


@pytest.mark.parametrize("name", list(REAL_ROBOTS))
def test_planar_parameters_follow_the_geometry(name: str) -> None:
    robot = RealRobot.load(name)
    p, g = robot.parameters, robot.geometry
    assert (p.l1, p.l3) == (g.thigh, g.thigh)
    assert p.l2 == pytest.approx(g.shank + g.ankle_height)
    assert p.l6 + p.l7 == pytest.approx(g.foot_front)
    # The segment masses add up to the model's mass.
    assert p.total_mass == pytest.approx(pin.computeTotalMass(robot.model), rel=1e-9)


def test_the_robots_differ_in_size() -> None:
    legs = sorted(RealRobot.load(n).geometry.thigh + RealRobot.load(n).geometry.shank for n in REAL_ROBOTS)
    assert len(legs) >= 3
    assert legs[-1] - legs[0] > 0.05


def test_unknown_robot_lists_the_choices() -> None:
    with pytest.raises(InvalidRobotModel) as err:
        RealRobot.load("atlas")
    assert str(err.value) == "name: unknown robot 'atlas'; valid choices: talos_legs, romeo, g1, human"
    assert err.value.choices == tuple(REAL_ROBOTS)
    assert ROBOT_NAMES == ("paper_toe_foot", "talos_legs", "romeo", "g1", "human", "urdf")


@pytest.mark.parametrize("name", list(REAL_ROBOTS))
def test_the_crouch_flexes_every_leg_the_human_way(name: str) -> None:
    # The flexion signs come from FK; check their effect, on each leg: the knee ahead of the hip,
    # the ankle behind the knee, and the toes lifted relative to the shank (dorsiflexion).
    from stairs.robot.whole_body_ik import WholeBodyIK

    robot = RealRobot.load(name)
    model, data = robot.model, robot.model.createData()
    q = WholeBodyIK(robot).crouch()
    pin.framesForwardKinematics(model, data, q)
    for leg, chain in enumerate(robot.description.legs):
        hip, knee, ankle = (data.oMi[model.getJointId(j)].translation for j in (chain.hip, chain.knee, chain.ankle))
        assert knee[0] > hip[0] + 0.01
        assert ankle[0] < knee[0] - 0.01
        shank = (knee - ankle)[[0, 2]]
        toes = data.oMf[robot.sole_ids[leg]].rotation @ np.linalg.solve(_neutral_sole(robot, leg), [1.0, 0, 0])
        # Angle from the toes' direction to the shank: under pi/2 once the ankle dorsiflexes.
        cos = float(np.dot(toes[[0, 2]], shank) / np.linalg.norm(toes[[0, 2]]) / np.linalg.norm(shank))
        assert cos > 0.05


def _neutral_sole(robot: RealRobot, leg: int) -> np.ndarray:
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, robot.neutral())
    return np.array(data.oMf[robot.sole_ids[leg]].rotation)
