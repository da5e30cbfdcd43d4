"""The legs' limits the balance keeps: reach and real ankle angles, as the whole-body IK has them."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from stairs.exceptions import RobotCannotFollow, TargetOutOfReach
from stairs.planning.leg_limits import ANKLE_ROOM, LegLimits
from stairs.planning.plan_result import Plan
from stairs.planning.planner import plan, planning_context
from stairs.planning.request import parse_request
from stairs.planning.strategy_body import hip_path, strategy_body


@pytest.fixture(scope="module")
def talos() -> Plan:
    return plan(
        parse_request(
            {"robot": {"name": "talos_legs"}, "strategies": ["circular"], "rate_hz": 200, "balance": "multibody"}
        ).to_config()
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


@pytest.mark.slow
def test_a_hip_path_that_asks_an_ankle_past_its_joint_is_one_the_whole_body_ik_cannot_follow() -> None:
    # The balance skips the whole-body IK on such a path (the lower rests it tries): sound
    # only if the IK indeed fails there (the IK names the first leg it fails, ankle_passed
    # the worst ankle: they may differ).
    # A lift-off pitch of 0.45 rad (0.6 by default) leaves the rear ankle near its dorsiflexion
    # limit, so that shifts of centimetres pass it.
    request = {"robot": {"name": "talos_legs"}, "strategies": ["circular"], "rate_hz": 100, "foot": {"theta_b": 0.45},
               "balance": "lipm"}  # fmt: skip
    ctx = planning_context(parse_request(request).to_config())
    motion, _ = hip_path("circular", ctx)
    limits = LegLimits(ctx.feet, ctx.legs, motion.hip[:, 1], ctx.robot.ankle_height, ctx.robot.joint_geometry)
    assert limits.ankle_passed(motion.hip[:, 0]) is None  # the plan's own path: followed
    verdicts, failures = [], []
    for dx in (-0.04, 0.02, 0.04, 0.08):
        moved = replace(motion, hip=np.column_stack([motion.hip[:, 0] + dx, motion.hip[:, 1]]))
        passed = limits.ankle_passed(moved.hip[:, 0])
        try:
            strategy_body("circular", ctx, moved)
            followed = True
        except RobotCannotFollow as err:
            followed = False
            if "_5_joint" in str(err):  # stopped at its ankle (not, say, its knee straight: the reach)
                failures.append((moved.hip[:, 0], err.leg, err.index))
        except TargetOutOfReach:
            continue
        if passed is not None:
            assert not followed, (dx, passed)
        verdicts.append(passed is None)
    assert True in verdicts  # both kinds of path were tried
    assert False in verdicts
    # Where the IK gives up at an ankle, that ankle is asked to reach or pass its limit.
    assert failures
    g = ctx.robot.joint_geometry
    for x, leg, index in failures:
        angle = limits.ankle(x)[leg - 1, index]
        assert max(angle - g.ankle_dorsiflexion, -angle - g.ankle_plantarflexion) > -1e-6, (leg, index, angle)
