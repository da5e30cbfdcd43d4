"""The legs' limits the balance keeps: reach and real ankle angles, as the whole-body IK has them."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.planning.leg_limits import ANKLE_ROOM, LegLimits
from stairs.planning.plan_result import Plan
from stairs.planning.planner import plan
from stairs.planning.request import parse_request


@pytest.fixture(scope="module")
def talos() -> Plan:
    return plan(
        parse_request({"robot": {"name": "talos_legs"}, "strategies": ["circular"], "rate_hz": 200}).to_config()
    )


def _limits(p: Plan) -> LegLimits:
    sp = p.plans["circular"]
    robot = p.robot
    legs = (robot.parameters.leg(1), robot.parameters.leg(2))
    return LegLimits(p.feet, legs, sp.points["H"][:, 1], robot.ankle_height, robot.joint_geometry)


def test_the_ankle_angle_is_the_whole_body_ik_ankle_joint(talos: Plan) -> None:
    sp, robot = talos.plans["circular"], talos.robot
    angle = _limits(talos).ankle(sp.points["H"][:, 0])
    model = robot.full_model
    assert sp.configuration is not None
    for leg, chain in enumerate(robot.description.legs):
        q = sp.configuration[:, model.joints[model.getJointId(chain.ankle)].idx_q]
        # Pinocchio's joint, signed so that dorsiflexion (toes towards the shank) is positive.
        np.testing.assert_allclose(angle[leg], robot.flexion[leg][2] * q, atol=1e-9)


def test_the_rows_predict_the_limits_to_second_order(talos: Plan) -> None:
    limits = _limits(talos)
    x = talos.plans["circular"].points["H"][:, 0]
    slope, room = limits(x)
    assert limits.names == (
        "leg 1 reach", "leg 2 reach", "leg 1 ankle dorsiflexion", "leg 2 ankle dorsiflexion",
        "leg 1 ankle plantar flexion", "leg 2 ankle plantar flexion",
    )  # fmt: skip
    g = talos.robot.joint_geometry
    # The rooms are the distances to the joint's own limits, less ANKLE_ROOM, from the IK's angle.
    model, robot, sp = talos.robot.full_model, talos.robot, talos.plans["circular"]
    for leg, chain in enumerate(robot.description.legs):
        q = robot.flexion[leg][2] * sp.configuration[:, model.joints[model.getJointId(chain.ankle)].idx_q]
        np.testing.assert_allclose(room[2 + leg], g.ankle_dorsiflexion - ANKLE_ROOM - q, atol=1e-9)
        np.testing.assert_allclose(room[4 + leg], q + g.ankle_plantarflexion - ANKLE_ROOM, atol=1e-9)
    # A shift dx uses up slope * dx of the room, to O(dx^2): the error falls 4x as dx halves.
    errors = []
    for dx in (0.02, 0.01, 0.005):
        _, moved = limits(x + dx)
        errors.append(np.max(np.abs((room - moved) - slope * dx)))
    assert errors[0] > 0.0
    assert errors[1] < errors[0] / 3.0
    assert errors[2] < errors[1] / 3.0


def test_the_paper_robot_has_no_ankle_limits() -> None:
    p = plan(parse_request({"strategies": ["circular"], "rate_hz": 100}).to_config())
    limits = _limits(p)
    assert limits.names == ("leg 1 reach", "leg 2 reach")
    slope, room = limits(p.plans["circular"].points["H"][:, 0])
    assert slope.shape == room.shape == (2, p.plans["circular"].t.size)
    with pytest.raises(ValueError, match="no ankle limits"):
        limits.ankle(p.plans["circular"].points["H"][:, 0])
