"""Real bipeds of example-robot-data: loading and the sagittal geometry derived from them."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from planning.exceptions import RequestError
from robot.catalogue import REAL_ROBOTS, ROBOT_NAMES
from robot.real_robot import RealRobot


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
    # The heel's lowest corner lies foot_back behind the planar foot's end under the ankle.
    assert g.foot_reach >= g.foot_back - 1e-12
    assert g.hip_height_min < g.hip_height_max
    assert g.leg_y[0] > 0.0 > g.leg_y[1]  # leg 1 is the left leg


@pytest.mark.parametrize("name", list(REAL_ROBOTS))
def test_planar_parameters_follow_the_geometry(name: str) -> None:
    robot = RealRobot.load(name)
    p, g = robot.parameters(), robot.geometry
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
    with pytest.raises(RequestError) as err:
        RealRobot.load("atlas")
    assert str(err.value) == "robot.name: unknown robot 'atlas'; valid choices: talos_legs, romeo, g1, human"
    assert ROBOT_NAMES == ("paper_toe_foot", "talos_legs", "romeo", "g1", "human")
