"""Full-model centre of mass and multibody ZMP."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from planning.feet import AIRBORNE, FLAT
from planning.plan import Plan
from planning.whole_body import GRAVITY, centroidal_zmp
from robot.model import BipedModel


def _ground(n: int, z: float = 0.0) -> tuple[dict[str, np.ndarray], np.ndarray]:
    points = {"A1": np.tile([0.0, z], (n, 1)), "A2": np.tile([0.3, z - 0.17], (n, 1))}
    return points, np.stack([np.full(n, FLAT), np.full(n, AIRBORNE)])


def test_static_pose_zmp_is_the_com_projection(default_plan: Plan) -> None:
    model = BipedModel.build()
    sp = default_plan.plans["circular"]
    q = np.tile(model.configuration(sp.points["H"][1000:1001], sp.joints[1000:1001])[0], (7, 1))
    t = np.arange(7) * 0.01
    points, contact = _ground(7)
    com, zmp = centroidal_zmp(model.model, q, t, points, contact)
    np.testing.assert_allclose(zmp, com[:, 0], atol=1e-12)
    np.testing.assert_allclose(com, np.tile(com[0], (7, 1)), atol=1e-15)


def test_a_point_mass_gives_the_cart_table_zmp() -> None:
    # A single 3 kg point mass on x and z slides: x_zmp = x - (z - z0) x'' / (z'' + g).
    model = pin.Model()
    jx = model.addJoint(0, pin.JointModelPX(), pin.SE3.Identity(), "x")
    jz = model.addJoint(jx, pin.JointModelPZ(), pin.SE3.Identity(), "z")
    model.appendBodyToJoint(jz, pin.Inertia(3.0, np.zeros(3), np.zeros((3, 3))), pin.SE3.Identity())
    t = np.arange(0.0, 1.0, 1e-3)
    x, z = 0.2 * np.sin(3.0 * t), 0.8 + 0.05 * np.cos(5.0 * t)
    xdd, zdd = -1.8 * np.sin(3.0 * t), -1.25 * np.cos(5.0 * t)
    points, contact = _ground(t.size, z=0.1)
    com, zmp = centroidal_zmp(model, np.stack([x, z], axis=1), t, points, contact)
    np.testing.assert_allclose(com[:, [0, 2]], np.stack([x, z], axis=1), atol=1e-15)
    expected = x - (z - 0.1) * xdd / (zdd + GRAVITY)
    inner = slice(2, -2)  # the end samples use one-sided differences
    np.testing.assert_allclose(zmp[inner], expected[inner], atol=2e-6)


def test_spinning_up_about_the_com_moves_the_zmp_by_the_angular_momentum_rate() -> None:
    # A 2 kg body turning about y through its own CoM with angular acceleration 3 rad/s^2 and
    # I_yy = 0.05 kg m^2: the CoM stays put, so x_zmp = c_x - I_yy alpha / (M g) exactly.
    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelRY(), pin.SE3(np.eye(3), np.array([0.1, 0.0, 0.9])), "spin")
    model.appendBodyToJoint(joint, pin.Inertia(2.0, np.zeros(3), np.diag([0.05, 0.05, 0.05])), pin.SE3.Identity())
    t = np.arange(0.0, 0.5, 1e-3)
    q = (0.5 * 3.0 * t**2)[:, None]
    points, contact = _ground(t.size)
    com, zmp = centroidal_zmp(model, q, t, points, contact)
    np.testing.assert_allclose(com, np.tile([0.1, 0.0, 0.9], (t.size, 1)), atol=1e-15)
    inner = slice(2, -2)
    np.testing.assert_allclose(zmp[inner], 0.1 - 0.05 * 3.0 / (2.0 * GRAVITY), atol=1e-9)


def test_true_com_of_the_paper_robot_is_the_mass_weighted_link_midpoints(default_plan: Plan) -> None:
    p = default_plan.robot.parameters
    links = [("H", "K1", p.m1), ("K1", "A1", p.m2), ("H", "K2", p.m3), ("K2", "A2", p.m4), ("H", "U", p.m5),
             ("A1", "S1", p.m6), ("S1", "T1", p.m7), ("A2", "S2", p.m8), ("S2", "T2", p.m9)]  # fmt: skip
    for sp in default_plan.plans.values():
        pts = sp.points
        com = sum(m * 0.5 * (pts[a] + pts[b]) for a, b, m in links) / p.total_mass
        np.testing.assert_allclose(sp.com[:, [0, 2]], com, atol=1e-12)
        distance = np.linalg.norm(com - pts["H"], axis=1).max()
        assert sp.metrics.max_com_hip_distance == pytest.approx(distance, abs=1e-12)
        assert sp.metrics.max_com_hip_distance > 0.01  # the one-mass model's assumption is off by cm


def test_a_real_robot_that_cannot_follow_the_gait_is_refused_with_the_joint_and_time() -> None:
    # Romeo's ankle dorsiflexes at most 0.524 rad; the paper's rest pose on these stairs needs
    # about 1 rad with the stance foot flat (docs/robots.md), so the very first sample fails.
    from planning.exceptions import RobotCannotFollow
    from planning.planner import plan
    from planning.request import parse_request

    config = parse_request({"robot": {"name": "romeo"}, "strategies": ["circular"], "rate_hz": 100}).to_config()
    assert config.foot.theta_a == 0.0
    with pytest.raises(RobotCannotFollow) as err:
        plan(config)
    assert (err.value.leg, err.value.time) == (1, 0.0)
    assert "circular: the romeo sole stays" in str(err.value)
    assert "LAnklePitch (-0.524 rad, limits [-0.524, 0.785])" in str(err.value)
