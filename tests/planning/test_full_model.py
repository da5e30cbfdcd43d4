"""Full-model centre of mass and multibody ZMP."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from stairs.planning.feet import AIRBORNE, FLAT
from stairs.planning.full_model import GRAVITY, multibody_zmp
from stairs.planning.plan_result import Plan
from stairs.robot.model import BipedModel
from stairs.robot.real_robot import RealRobot
from tests.planning.centroidal_zmp import centroidal_zmp


def _ground(n: int, z: float = 0.0) -> tuple[dict[str, np.ndarray], np.ndarray]:
    points = {"A1": np.tile([0.0, z], (n, 1)), "A2": np.tile([0.3, z - 0.17], (n, 1))}
    return points, np.stack([np.full(n, FLAT), np.full(n, AIRBORNE)])


def test_static_pose_zmp_is_the_com_projection(default_plan: Plan) -> None:
    model = BipedModel.build()
    sp = default_plan.plans["circular"]
    q = np.tile(model.configuration(sp.points["H"][1000:1001], sp.joints[1000:1001])[0], (7, 1))
    t = np.arange(7) * 0.01
    points, contact = _ground(7)
    com, zmp = multibody_zmp(model.model, q, t, points, contact)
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
    com, zmp = multibody_zmp(model, np.stack([x, z], axis=1), t, points, contact)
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
    com, zmp = multibody_zmp(model, q, t, points, contact)
    np.testing.assert_allclose(com, np.tile([0.1, 0.0, 0.9], (t.size, 1)), atol=1e-15)
    inner = slice(2, -2)
    np.testing.assert_allclose(zmp[inner], 0.1 - 0.05 * 3.0 / (2.0 * GRAVITY), atol=1e-9)


def test_true_com_of_the_paper_robot_is_pinocchios(default_plan: Plan) -> None:
    model = BipedModel.build()
    data = model.model.createData()
    for sp in default_plan.plans.values():
        q = model.configuration(sp.points["H"], sp.joints)
        for i in range(0, sp.t.size, 97):
            np.testing.assert_allclose(sp.com[i], pin.centerOfMass(model.model, data, q[i]), atol=1e-12)
        pts = sp.points
        distance = np.linalg.norm(sp.com[:, [0, 2]] - pts["H"], axis=1).max()
        assert sp.metrics.max_com_hip_distance == pytest.approx(distance, abs=1e-12)
        assert sp.metrics.max_com_hip_distance > 0.01  # the one-mass model's assumption is off by cm


PLANNABLE = ("talos_legs", "human", "urdf")
"""The listed robots that follow the gait on the default stairs (docs/robots.md says why the
others cannot), and the box biped of docs/examples as a request's URDF robot."""


@pytest.fixture(scope="module", params=PLANNABLE)
def real_plan(request: pytest.FixtureRequest) -> Plan:
    """The default request (every strategy, 1 kHz) for one real robot; the human's balanced
    in the plane (its 3-D default is refused, tests/planning/test_lateral_balance.py)."""
    from stairs.planning.planner import plan
    from stairs.planning.request import parse_request

    robot = request.getfixturevalue("box_biped_robot") if request.param == "urdf" else {"name": request.param}
    sagittal = {"balance": "multibody"} if request.param == "human" else {}
    return plan(parse_request({"robot": robot, **sagittal}).to_config())


def _vertices(shape: object) -> np.ndarray:
    """A convex hull's points, or a box's eight corners, in the shape's frame [m]."""
    import coal

    if isinstance(shape, coal.Box):
        half = np.asarray(shape.halfSide)
        return np.array(np.meshgrid(*[(-h, h) for h in half])).T.reshape(-1, 3)
    return np.array(shape.points())  # type: ignore[attr-defined]


def _real(plan: Plan) -> RealRobot:
    assert isinstance(plan.robot, RealRobot)
    return plan.robot


@pytest.mark.slow
def test_each_plannable_robot_plans_the_default_stairs(real_plan: Plan) -> None:
    from stairs.planning.feet import TOE_PIVOT

    robot = _real(real_plan)
    assert list(real_plan.plans) == ["brachistochrone", "circular", "virtual_slope"]
    for sp in real_plan.plans.values():
        assert sp.configuration is not None
        assert sp.configuration.shape == (sp.t.size, robot.model.nq)
    # A rigid foot: it pivots on its toe tip through double support, never about S.
    feet = real_plan.feet
    assert np.array_equal(feet.sole, feet.toe)
    assert np.any(feet.contact == TOE_PIVOT)
    assert (
        f"{robot.name} has no toe joint: its rigid foot stays flat 0.2 s into double support, then rolls"
        in (real_plan.warnings[0])
    )


@pytest.mark.slow
def test_forward_kinematics_of_the_real_joints_reaches_the_planned_feet(real_plan: Plan) -> None:

    robot = _real(real_plan)
    model, data = robot.model, robot.model.createData()
    feet = real_plan.feet
    for sp in real_plan.plans.values():
        assert sp.configuration is not None
        for i in range(0, sp.t.size, 7):
            pin.framesForwardKinematics(model, data, sp.configuration[i])
            for leg in (0, 1):
                # The point of the sole under the ankle, from the sole frame and its fixed offset.
                foot = data.oMf[robot.sole_ids[leg]] * robot.sole_offsets[leg].inverse()
                planned = feet.ankle[leg, i]
                np.testing.assert_allclose(foot.translation[[0, 2]], planned, atol=1e-4)
                # Pitch: a rigid foot's heel up by theta_sole is its forward axis turned down by it.
                forward = foot.rotation[:, 0]
                assert math.atan2(forward[2], forward[0]) == pytest.approx(-feet.sole[leg, i], abs=1e-4)
            hip = data.oMi[model.getJointId(robot.description.legs[0].hip)].translation
            np.testing.assert_allclose(hip[[0, 2]], sp.points["H"][i], atol=1e-4)


def test_no_real_joint_leaves_its_limits(real_plan: Plan) -> None:

    model = _real(real_plan).model
    for sp in real_plan.plans.values():
        assert sp.configuration is not None
        q = sp.configuration[:, 7:]
        assert np.all(q >= model.lowerPositionLimit[7:] - 1e-12)
        assert np.all(q <= model.upperPositionLimit[7:] + 1e-12)


def test_real_feet_never_enter_the_stairs(real_plan: Plan) -> None:
    from stairs.planning.coal_collision import StairsCollision

    robot = _real(real_plan)
    hulls = StairsCollision.for_robot(robot, real_plan.stairs)
    model, data = robot.model, robot.model.createData()
    gdata = hulls.geometry.createData()
    for sp in real_plan.plans.values():
        assert sp.configuration is not None
        for d in sp.foot_distance:
            # A foot leaving its tread touches it: depth 0 up to rounding.
            assert d.minimum > 0.0
            # coal's EPA rounds to ~1.3e-12 m for a box sole lying on the tread (the box biped; the
            # vertices below are 1e-16 m from it).
            assert float(d.depth.max()) < 1e-11
        # Independently of coal: every hull vertex of a swinging foot is above the stair surface.
        swinging = np.flatnonzero((real_plan.feet.contact == AIRBORNE).any(axis=0))
        for i in swinging[::25]:
            pin.updateGeometryPlacements(model, data, hulls.geometry, gdata, sp.configuration[i])
            for _, gid in hulls.links:
                pts = _vertices(hulls.geometry.geometryObjects[gid].geometry)
                world = pts @ gdata.oMg[gid].rotation.T + gdata.oMg[gid].translation
                assert np.all(world[:, 2] >= real_plan.stairs.surface(world[:, 0]) - 1e-12)


def test_static_real_pose_zmp_is_the_com_projection() -> None:
    from stairs.robot.whole_body_ik import WholeBodyIK

    robot = RealRobot.load("talos_legs")
    q = np.tile(WholeBodyIK(robot).crouch(), (5, 1))
    points, contact = _ground(5)
    com, zmp = multibody_zmp(robot.model, q, np.arange(5) * 0.01, points, contact)
    data = robot.model.createData()
    expected = pin.centerOfMass(robot.model, data, q[0])
    np.testing.assert_allclose(com, np.tile(expected, (5, 1)), atol=1e-12)
    np.testing.assert_allclose(zmp, expected[0], atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["g1", "romeo"])
def test_robots_whose_ankles_cannot_rest_on_these_stairs_are_refused_with_the_reason(name: str) -> None:
    from stairs.exceptions import RestPoseInfeasible
    from stairs.planning.planner import plan
    from stairs.planning.request import parse_request

    with pytest.raises(RestPoseInfeasible) as err:
        plan(parse_request({"robot": {"name": name}, "strategies": ["circular"], "rate_hz": 100}).to_config())
    assert err.value.field == "stairs.rise"
    assert "no hip rest pose keeps the stance ankle within its limits" in str(err.value)
    assert "stance ankle dorsiflexion [rad]" in err.value.values


def test_a_stair_too_high_for_talos_is_refused_with_the_reason() -> None:
    from stairs.exceptions import InfeasiblePlan
    from stairs.planning.planner import plan
    from stairs.planning.request import parse_request

    request = {"robot": {"name": "talos_legs"}, "stairs": {"rise": 0.45, "tread": 0.5}, "foot": {"theta_c0": None}}
    with pytest.raises(InfeasiblePlan) as err:
        plan(parse_request(request).to_config())
    assert err.value.field == "stairs.rise"
    assert str(err.value).startswith("stairs.rise: 0.4500 m is too high for this robot: the landing toe reaches")


def test_a_real_robot_without_a_toe_joint_needs_a_rigid_foot() -> None:
    from stairs.exceptions import RequestError
    from stairs.planning.gait_parameters import FootParameters
    from stairs.planning.planner import PlannerConfig
    from stairs.planning.request import parse_request

    with pytest.raises(RequestError) as err:
        PlannerConfig(robot=RealRobot.load("talos_legs"), foot=FootParameters(theta_a=0.0))
    assert str(err.value) == (
        "foot: talos_legs has no toe joint: its foot must be rigid (FootParameters.rigid); parse_request({'robot': "
        "{'name': 'talos_legs'}}).to_config() fills in the robot's own foot, timing and alternatives"
    )
    # and the way it names builds one, with the robot's own lift-off pitch and alternatives
    config = parse_request({"robot": {"name": "talos_legs"}}).to_config()
    assert config.foot.rigid
    assert config.foot.theta_b == pytest.approx(0.6)
    assert config.theta_b_alternatives == (0.9, 0.75)


def test_the_real_broad_phase_bound_holds_and_keeps_every_near_sample(real_plan: Plan) -> None:
    # The broad phase skips a sample only where the planar clearance exceeds 0.05 m + foot_reach;
    # that is safe because a real foot is never nearer the stairs than the planar foot minus
    # foot_reach. Check the bound on every sample coal measured, and that none near was skipped.
    from stairs.planning.strategy_planner import COAL_BROAD_PHASE

    reach = _real(real_plan).geometry.foot_reach
    airborne = real_plan.feet.contact == AIRBORNE
    for sp in real_plan.plans.values():
        for leg, d in enumerate(sp.foot_distance):
            checked = np.isfinite(d.distance)
            assert np.all(d.distance[checked] >= sp.clearance[leg, checked] - reach - 1e-9)
            near = airborne[leg] & (sp.clearance[leg] < COAL_BROAD_PHASE + reach)
            np.testing.assert_array_equal(checked, near)


@pytest.mark.slow
def test_a_landing_pitch_too_large_for_talos_is_refused_at_its_plantar_flexion_limit() -> None:
    from stairs.exceptions import Unbalanced
    from stairs.planning.planner import plan
    from stairs.planning.request import parse_request

    # The landing leg reaches forward and down, its foot pointing down at theta_l: 0.5 lands.
    # At 0.55 the rest pose, lowered for the legs' real reach, holds the landing ankle at
    # touch-down (the whole-body IK refused it at t = 3.09 s before the rest pose knew that
    # ankle), so the one-mass plan stands, every joint in its limits; its balance needs the hip
    # where that ankle passes its limit in step 1's swing, and is refused naming it.
    foot = {"theta_l": 0.55, "theta_b_alternatives": []}
    request = {"robot": {"name": "talos_legs"}, "strategies": ["circular"], "rate_hz": 100, "foot": foot,
               "balance": "multibody"}  # fmt: skip
    with pytest.raises(Unbalanced) as err:
        plan(parse_request(request).to_config())
    assert err.value.limit == "leg 1 ankle plantar flexion"
    assert 2.5 < err.value.time < 3.5  # in the swing of step 1 (t2 = 1.5 s to t3 = 3.5 s)
    one_mass = plan(parse_request({**request, "balance": "lipm"}).to_config())
    q = one_mass.plans["circular"].configuration
    model = one_mass.robot.model
    assert np.all(q[:, 7:] >= model.lowerPositionLimit[7:] - 1e-9)
    assert np.all(q[:, 7:] <= model.upperPositionLimit[7:] + 1e-9)


@pytest.mark.parametrize("case", ["paper", "upright", "turned", "turning"])
def test_velocities_are_pinocchio_differences(case: str) -> None:
    from stairs.planning.full_model import _velocities
    from stairs.robot.paper_robot import PaperRobot

    model = PaperRobot().full_model if case == "paper" else RealRobot.load("talos_legs").model
    rng = np.random.default_rng(11)
    n = 30
    pin.seed(11)
    q = np.array([pin.randomConfiguration(model) for _ in range(n)])
    t = np.cumsum(rng.uniform(0.001, 0.002, n))
    if case != "paper":
        q[:, :3] = rng.uniform(-1.0, 1.0, (n, 3))
        turn = pin.Quaternion(pin.rpy.rpyToMatrix(0.3, -0.2, 0.5)).coeffs()  # x, y, z, w
        q[:, 3:7] = {"upright": [0.0, 0.0, 0.0, 1.0], "turned": turn}.get(case, turn)
        if case == "turning":  # the base's orientation changes: Pinocchio's own difference
            for i in range(n):
                q[i, 3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.01 * i, 0.0, 0.0)).coeffs()
    v = _velocities(model, q, t)
    for i in range(n):
        a, b = max(i - 1, 0), min(i + 1, n - 1)
        np.testing.assert_allclose(v[i], pin.difference(model, q[a], q[b]) / (t[b] - t[a]), rtol=1e-12, atol=1e-12)


def test_the_rnea_zmp_agrees_with_the_rate_of_centroidal_momentum(default_plan: Plan) -> None:
    # Two discretisations of the same derivative: they agree to O(dt^2) inside the plan.
    model = BipedModel.build()
    sp = default_plan.plans["brachistochrone"]
    window = slice(2000, 3500)
    q = model.configuration(sp.points["H"], sp.joints)[window]
    t = sp.t[window]
    points = {k: v[window] for k, v in sp.points.items()}
    contact = default_plan.feet.contact[:, window]
    _, zmp = multibody_zmp(model.model, q, t, points, contact)
    lowest = [np.min([points[f"{p}{k}"][:, 1] for p in "AST"], axis=0) for k in (1, 2)]
    z0 = np.min([np.where(contact[k] == AIRBORNE, np.inf, lowest[k]) for k in (0, 1)], axis=0)
    reference = centroidal_zmp(model.model, t, q, z0)
    inner = slice(2, -2)
    np.testing.assert_allclose(zmp[inner], reference[inner], atol=2e-6)
    np.testing.assert_allclose(zmp[inner], sp.zmp_x_multibody[window][inner], atol=1e-12)
