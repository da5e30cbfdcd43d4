"""The rest pose held inside a real robot's joint limits, or the optimiser's proof that it cannot be."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.exceptions import RestPoseInfeasible
from stairs.planning.adaptive_height import KNEE_LIMIT, SQUAT_LIMIT, adaptive_pose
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


def test_the_planner_starts_from_the_held_rest_pose() -> None:
    from stairs.exceptions import RobotCannotFollow
    from stairs.planning.planner import plan

    # At the paper's rule G1's stance ankle gave way at t = 0; from the held rest it stands,
    # and the motion between rests is what still asks its ankles too much (refused later).
    with pytest.raises(RobotCannotFollow) as err:
        plan(_config("g1", 0.14, 0.29))
    assert err.value.time is not None
    assert err.value.time > 0.0
