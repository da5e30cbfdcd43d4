"""The rest pose held inside a real robot's joint limits, or the optimiser's proof that it cannot be."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from stairs.exceptions import RestPoseInfeasible
from stairs.planning.adaptive_height import KNEE_LIMIT, SQUAT_LIMIT, adaptive_pose
from stairs.planning.hip_motion import HipPose
from stairs.planning.planner_config import PlannerConfig
from stairs.planning.request import parse_request
from stairs.planning.rest_pose import ANKLE_MARGIN, BALANCED_FOOT_MARGIN, FOOT_MARGIN, rest_pose
from stairs.planning.swing import lift_off


def _config(name: str, rise: float, tread: float, balance: str = "lipm") -> PlannerConfig:
    """The one-mass plan's configuration by default: the rule's rest as the paper has it."""
    request = {"robot": {"name": name}, "stairs": {"rise": rise, "tread": tread}, "balance": balance}
    return parse_request(request).to_config()


def _problem(config: PlannerConfig) -> tuple:
    robot = config.robot
    legs = (robot.parameters.leg(1), robot.parameters.leg(2))
    stairs = config.stairs()
    return adaptive_pose(stairs, legs, config.foot, config.timing), stairs, legs, config.foot, config.timing


def _stance_poses(config: PlannerConfig, step: float = 0.002) -> tuple[np.ndarray, np.ndarray]:
    """Every hip position (f, h) [m] the stance leg reaches with its joints in their limits, by
    forward kinematics over its shank lean and thigh angle (the other way round from the
    planner's law of cosines)."""
    g = config.robot.joint_geometry
    lean = np.arange(-g.ankle_plantarflexion, g.ankle_dorsiflexion - ANKLE_MARGIN, step)
    back = np.arange(-np.pi / 2, np.pi / 2, step)
    lean, back = np.meshgrid(lean, back, indexing="ij")
    bend = lean + back
    ok = (bend >= KNEE_LIMIT) & (bend <= g.knee_limit)
    f = g.shank * np.sin(lean) - g.thigh * np.sin(back)
    h = g.ankle_height + g.shank * np.cos(lean) + g.thigh * np.cos(back)
    return f[ok], h[ok]


def _meets_the_rest(
    config: PlannerConfig, f: np.ndarray, h: np.ndarray, slack: float = 0.0, inside: float = FOOT_MARGIN
) -> np.ndarray:
    """Whether hip poses (f, h) meet the landing reach (its foot at its landing pitch), the foot
    (``inside`` [m] inside heel and toe) and the squat limit."""
    _, stairs, legs, foot, timing = _problem(config)
    g = config.robot.joint_geometry
    ok = (f >= -g.foot_back + inside - slack) & (f <= g.foot_front - inside + slack)
    ok &= h >= SQUAT_LIMIT * min(leg.reach for leg in legs) - slack
    for leg in legs:
        offset = lift_off(np.array([timing.t2]), leg, foot.landing(), timing)[0][0]
        distance = np.hypot(f - stairs.tread - offset[0], h + stairs.rise - offset[1])
        ok &= distance <= leg.reach_at_knee(KNEE_LIMIT) + slack
    return ok


def _touch_down(config: PlannerConfig, pose: HipPose, pitch: float) -> tuple[np.ndarray, float]:
    """The whole-body IK's q at the touch-down with the hip at ``pose``: the stance sole flat
    with its toe at the setback, the landing sole's toe on the next tread's setback, pitched
    toes-down ``pitch`` [rad] (the nosing at x = 0, the tread at z = 0); and the stance ankle's
    x [m]. The IK refuses a pose beyond the robot's joint limits."""
    import pinocchio as pin

    from stairs.planning.stairs import TOE_SETBACK
    from stairs.robot.sole_targets import sole_targets
    from stairs.robot.whole_body_ik import WholeBodyIK

    robot, g, stairs = config.robot, config.robot.joint_geometry, config.stairs()
    ankle, tip = -TOE_SETBACK - g.foot_front, np.array([stairs.tread - TOE_SETBACK, -stairs.rise])
    points = {
        "A1": np.array([[ankle, 0.0]]), "S1": np.array([[ankle + g.foot_front, 0.0]]),
        "A2": (tip - g.foot_front * np.array([np.cos(pitch), -np.sin(pitch)]))[None], "S2": tip[None],
    }  # fmt: skip
    targets = sole_targets(points, g.leg_y, robot.sole_offsets)
    base = np.array([[ankle + pose.forward - g.hip_offset[0], 0.0, pose.height - g.hip_offset[1]]])
    poses = ([pin.SE3(targets[0][0])], [pin.SE3(targets[1][0])])
    return WholeBodyIK(robot).solve(base, poses, np.zeros(1)).q[0], ankle


def test_a_rest_pose_the_robot_holds_is_the_papers_rule_unchanged() -> None:
    config = _config("talos_legs", 0.17, 0.29)
    rule, *rest = _problem(config)
    assert rest_pose(rule, *rest, config.robot.joint_geometry) == rule
    assert rest_pose(rule, *rest, None) == rule  # the paper's robot: no joint limits but the knee


def test_a_balanced_plans_rest_pose_has_its_hip_over_the_stance_foot() -> None:
    """TALOS's rule rests the hip ahead of its toe (the one-mass pendulum's dynamic rest); for
    the multibody balance the rest is moved to the nearest pose BALANCED_FOOT_MARGIN inside
    the foot that meets everything else, and a rule already inside is kept."""
    config = _config("talos_legs", 0.17, 0.29)
    rule, *rest = _problem(config)
    g = config.robot.joint_geometry
    assert rule.forward > g.foot_front - BALANCED_FOOT_MARGIN
    pose = rest_pose(rule, *rest, g, over_foot=BALANCED_FOOT_MARGIN)
    assert pose.forward <= g.foot_front - BALANCED_FOOT_MARGIN + 1e-6
    f, h = _stance_poses(config)
    inside = {"inside": BALANCED_FOOT_MARGIN}
    assert _meets_the_rest(config, np.array([pose.forward]), np.array([pose.height]), slack=1e-6, **inside)[0]
    assert np.hypot(f - pose.forward, h - pose.height).min() < 0.002  # the stance leg holds it
    ok = _meets_the_rest(config, f, h, **inside)
    nearest = np.hypot(f[ok] - rule.forward, h[ok] - rule.height).min()
    assert np.hypot(pose.forward - rule.forward, pose.height - rule.height) <= nearest + 0.002
    held = type(rule)(g.foot_front - BALANCED_FOOT_MARGIN - 0.01, pose.height)
    assert rest_pose(held, *rest, g, over_foot=BALANCED_FOOT_MARGIN) == held


def test_a_rest_pose_past_the_ankle_is_moved_to_the_nearest_one_the_leg_holds() -> None:
    config = _config("g1", 0.14, 0.29)
    rule, *rest = _problem(config)
    pose = rest_pose(rule, *rest, config.robot.joint_geometry)
    assert pose != rule
    # Independently: the rule is past the ankle, the pose is reached by the stance leg's own
    # forward kinematics within its limits (to 1 mm) and meets the other constraints ...
    f, h = _stance_poses(config)
    near_rule = np.hypot(f - rule.forward, h - rule.height).min()
    assert near_rule > 0.005
    assert np.hypot(f - pose.forward, h - pose.height).min() < 0.002
    assert _meets_the_rest(config, np.array([pose.forward]), np.array([pose.height]), slack=1e-6)[0]
    # ... and no pose that meets them all is nearer to the rule (to the sampling).
    ok = _meets_the_rest(config, f, h)
    nearest = np.hypot(f[ok] - rule.forward, h[ok] - rule.height).min()
    assert np.hypot(pose.forward - rule.forward, pose.height - rule.height) <= nearest + 0.002


@pytest.mark.parametrize(("name", "rise", "tread"), [("g1", 0.17, 0.29), ("romeo", 0.12, 0.29)])
def test_stairs_no_rest_pose_fits_are_refused_with_the_optimisers_proof(name: str, rise: float, tread: float) -> None:
    config = _config(name, rise, tread)
    rule, *rest = _problem(config)
    with pytest.raises(RestPoseInfeasible) as err:
        rest_pose(rule, *rest, config.robot.joint_geometry)
    e = err.value
    assert (e.code, e.field, e.rise, e.tread) == ("infeasible", "stairs.rise", rise, tread)
    assert e.status == "Infeasible_Problem_Detected"  # IPOPT's word
    broken = [k for k, v in e.values.items() if not e.bounds[k][0] - 1e-6 <= v <= e.bounds[k][1] + 1e-6]
    assert broken
    assert all(k in str(e) for k in broken)
    # Independently: no pose the stance leg reaches within its limits meets the rest (2 mm apart).
    f, h = _stance_poses(config)
    assert not np.any(_meets_the_rest(config, f, h))


@pytest.mark.slow
def test_the_planner_starts_from_the_held_rest_pose() -> None:
    from stairs.planning.planner import plan

    # At the paper's rule G1's stance ankle gave way at t = 0. At its landing pitch the rest,
    # lowered for the landing leg's real reach, is the touch-down pose itself, and none holds
    # the landing ankle as well (IPOPT's proof, naming it; the whole-body IK refused that
    # ankle at 2.65 s before the rest pose knew it). Its flat landing, its own alternative,
    # plans these stairs from its own held rest.
    config = _config("g1", 0.14, 0.29)
    landing = replace(config, foot=replace(config.foot, theta_l=0.3), theta_l_alternatives=())
    with pytest.raises(RestPoseInfeasible) as err:
        plan(landing)
    bounds = err.value.bounds["landing ankle plantar flexion [rad]"]
    assert err.value.values["landing ankle plantar flexion [rad]"] > bounds[1]
    flat = plan(replace(config, strategies=("virtual_slope",)))
    assert flat.foot is not None
    assert flat.foot.theta_l == 0.0
    rule, *rest = _problem(replace(config, foot=flat.foot, theta_l_alternatives=()))
    assert flat.plans["virtual_slope"].pose == rest_pose(rule, *rest, config.robot.joint_geometry)


def test_a_rest_behind_the_heel_keeps_the_full_bodys_com_over_the_foot_and_both_ankles_in_limits() -> None:
    """G1 on its default stairs, landing flat (theta_l 0): no hip over its foot holds its ankle,
    but the wider problem rests the hip behind the heel, where the trunk and the legs carry the
    CoM over the foot. Checked with Pinocchio: the whole-body IK puts both soles on their
    touch-down targets within the real joint limits (it refuses otherwise), and the full
    model's CoM is FOOT_MARGIN inside the heel."""
    import pinocchio as pin

    config = parse_request({"robot": {"name": "g1"}, "foot": {"theta_l": 0.0}, "balance": "lipm"}).to_config()
    rule, *rest = _problem(config)
    robot, g = config.robot, config.robot.joint_geometry
    pose = rest_pose(rule, *rest, g)
    assert pose.forward < -g.foot_back + FOOT_MARGIN  # behind the hip's own bound
    f, h = _stance_poses(config)
    assert not np.any(_meets_the_rest(config, f, h))  # the hip's problem has no pose
    q, ankle = _touch_down(config, pose, 0.0)
    assert np.all(q[7:] >= robot.model.lowerPositionLimit[7:])
    assert np.all(q[7:] <= robot.model.upperPositionLimit[7:])
    com = pin.centerOfMass(robot.model, robot.model.createData(), q)
    assert com[0] - ankle >= -g.foot_back + FOOT_MARGIN - 1e-6


def test_the_wider_problem_is_the_proof_where_it_too_has_no_pose() -> None:
    """G1 landing at its lift-off pitch: the hip behind the heel does not help (the landing
    ankle then plantar-flexes past its limit); the refusal names the wider problem's
    constraints, and sampling the stance leg's own forward kinematics finds poses that the hip's
    box, the squat limit and the landing reach allow, but none that the landing leg's ankle (by
    the law of cosines) allows as well."""
    from stairs.planning.leg_limits import thigh_shank_angles

    config = _config("g1", 0.17, 0.29)
    rule, stairs, legs, foot, timing = _problem(config)
    g = config.robot.joint_geometry
    with pytest.raises(RestPoseInfeasible) as err:
        rest_pose(rule, stairs, legs, foot, timing, g)
    assert {"CoM ahead of the stance heel [m]", "landing ankle plantar flexion [rad]"} <= set(err.value.values)
    f, h = _stance_poses(config)
    ok = (h >= SQUAT_LIMIT * min(leg.reach for leg in legs)) & (f <= g.foot_front - FOOT_MARGIN)
    for leg in legs:
        offset = lift_off(np.array([timing.t2]), leg, foot.landing(), timing)[0][0]
        ok &= np.hypot(f - stairs.tread - offset[0], h + stairs.rise - offset[1]) <= leg.reach_at_knee(KNEE_LIMIT)
    assert np.any(ok)  # the landing ankle is what rules them out
    pitch = foot.landing().theta_b
    c, s = np.cos(pitch), np.sin(pitch)
    landing = (
        stairs.tread + g.foot_front * (1 - c) + g.ankle_height * s,
        -stairs.rise + g.foot_front * s + g.ankle_height * c,
    )
    lean_l, _ = thigh_shank_angles(f - landing[0], h - landing[1], g)
    assert not np.any(ok & (pitch - lean_l <= g.ankle_plantarflexion - ANKLE_MARGIN))  # NaN (out of reach) is False


def test_the_wider_problems_com_and_landing_ankle_are_the_whole_bodys() -> None:
    """The wider problem's closed forms at its own pose, G1 landing pitched 0.1 rad on 0.17 x
    0.27 m: the CoM ahead of the stance ankle and the landing ankle's plantar flexion equal
    Pinocchio's CoM and the ankle joint of the whole-body IK that puts both soles on their
    touch-down targets (the landing one pitched about its toe on the next tread's setback)."""
    import pinocchio as pin

    from stairs.planning.rest_pose import _RestProblem

    request = {"robot": {"name": "g1"}, "stairs": {"rise": 0.17, "tread": 0.27}, "foot": {"theta_l": 0.1}}
    config = parse_request({**request, "balance": "lipm"}).to_config()
    rule, stairs, legs, foot, timing = _problem(config)
    robot, g = config.robot, config.robot.joint_geometry
    pose = rest_pose(rule, stairs, legs, foot, timing, g)
    assert pose.forward < -g.foot_back + FOOT_MARGIN  # the wider problem's pose
    values = _RestProblem(stairs, legs, foot, timing, g, np.inf, FOOT_MARGIN, True).values(
        np.array(pose.forward), np.array(pose.height)
    )
    q, ankle = _touch_down(config, pose, 0.1)
    com = pin.centerOfMass(robot.model, robot.model.createData(), q)
    assert float(values["CoM ahead of the stance heel [m]"][0]) == pytest.approx(com[0] - ankle, abs=1e-6)
    landing_ankle = robot.model.joints[robot.model.getJointId(robot.description.legs[1].ankle)].idx_q
    plantar = -robot.flexion[1][2] * q[landing_ankle]  # the flexion sign lifts the toes
    assert float(values["landing ankle plantar flexion [rad]"][0]) == pytest.approx(plantar, abs=1e-6)
