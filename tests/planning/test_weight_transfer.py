"""How far the CoM can go over the rear foot before its heel rises: the bound and the refusal it explains."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.exceptions import Unbalanced
from stairs.planning.adaptive_height import adaptive_pose
from stairs.planning.balance import BALANCE_MARGIN
from stairs.planning.hip_motion import HipPose
from stairs.planning.leg_limits import thigh_shank_angles
from stairs.planning.planner_config import PlannerConfig
from stairs.planning.request import parse_request
from stairs.planning.rest_pose import BALANCED_FOOT_MARGIN, highest_rest, rest_pose
from stairs.planning.weight_transfer import weight_transfer

# G1 as it plans its default stairs one-mass (docs/robots.md): landing flat, the hip lowering
# after lift-off.
G1 = {"robot": {"name": "g1"}, "foot": {"theta_l": 0.0, "theta_b": 0.8}, "timing": {"t_lower": 1.5}}


def _config(request: dict) -> PlannerConfig:
    return parse_request({**request, "balance": "multibody"}).to_config()


def _rest_args(config: PlannerConfig) -> tuple:
    legs = (config.robot.parameters.leg(1), config.robot.parameters.leg(2))
    return config.stairs(), legs, config.foot, config.timing, config.robot.joint_geometry


def test_g1s_com_stays_behind_its_rear_toe_with_both_feet_flat_on_its_default_stairs() -> None:
    import pinocchio as pin

    from stairs.planning.stairs import TOE_SETBACK
    from stairs.robot.sole_targets import sole_targets
    from stairs.robot.whole_body_ik import WholeBodyIK

    config = _config(G1)
    robot, g, stairs = config.robot, config.robot.joint_geometry, config.stairs()
    bound = weight_transfer(stairs.rise, stairs.tread, g, 0.0, BALANCE_MARGIN)
    assert bound.status == "Solve_Succeeded"
    assert bound.toe == g.foot_front
    assert bound.gap(BALANCE_MARGIN) > 0.1  # 11 cm short of the margin past the toe
    assert 0.0 <= bound.com - bound.grid_com < 0.003  # IPOPT polishes the grid's best, to its spacing
    # Independently: the pose is one the robot takes. At it the rear ankle and the front knee
    # are at their limits, where the whole-body IK stops, so a tenth of the way back to the
    # rest: the IK puts both soles flat on their treads with the hip there (it refuses poses
    # beyond the joint limits), and Pinocchio's CoM is the closed form's, just behind the bound.
    rest = rest_pose(adaptive_pose(*_rest_args(config)[:4]), *_rest_args(config), over_foot=BALANCED_FOOT_MARGIN)
    f, h = 0.9 * np.array(bound.hip) + 0.1 * np.array([rest.forward, rest.height])
    ankle, tip = -TOE_SETBACK - g.foot_front, np.array([stairs.tread - TOE_SETBACK, -stairs.rise])
    points = {
        "A1": np.array([[ankle, 0.0]]), "S1": np.array([[ankle + g.foot_front, 0.0]]),
        "A2": (tip - np.array([g.foot_front, 0.0]))[None], "S2": tip[None],
    }  # fmt: skip
    targets = sole_targets(points, g.leg_y, robot.sole_offsets)
    base = np.array([[ankle + f - g.hip_offset[0], 0.0, h - g.hip_offset[1]]])
    q = WholeBodyIK(robot).solve(base, ([pin.SE3(targets[0][0])], [pin.SE3(targets[1][0])]), np.zeros(1)).q[0]
    com = pin.centerOfMass(robot.model, robot.model.createData(), q)[0] - ankle
    front = (stairs.tread, -stairs.rise + g.ankle_height)
    lean, _ = thigh_shank_angles(np.array(f), np.array(h - g.ankle_height), g)
    lean_f, _ = thigh_shank_angles(np.array(f - front[0]), np.array(h - front[1]), g)
    knees = (
        (g.shank * np.sin(lean), g.ankle_height + g.shank * np.cos(lean)),
        (front[0] + g.shank * np.sin(lean_f), front[1] + g.shank * np.cos(lean_f)),
    )
    closed = g.mass.com_x((f, h), ((knees[0], (0.0, g.ankle_height), 0.0), (knees[1], front, 0.0)))
    assert com == pytest.approx(float(closed), abs=1e-6)
    assert bound.com - 0.01 < com < bound.com


def test_no_pose_the_rear_legs_own_forward_kinematics_reaches_puts_the_com_further() -> None:
    """The rear leg sampled the other way round (joint angles to hip, 5 mrad apart, within the
    joints' limits), the front leg by the law of cosines, flat: no sample with its CoM behind
    the front toe (ahead of it nothing holds the robot still: the hip vaulted over the front
    foot) beats the bound."""
    config = _config(G1)
    g, stairs = config.robot.joint_geometry, config.stairs()
    bound = weight_transfer(stairs.rise, stairs.tread, g, 0.0, BALANCE_MARGIN)
    lean, back = np.meshgrid(
        np.arange(-g.ankle_plantarflexion, g.ankle_dorsiflexion, 0.005), np.arange(-np.pi / 2, np.pi, 0.005)
    )
    ok = (lean + back >= 0.0) & (lean + back <= g.knee_limit)
    lean, back = lean[ok], back[ok]
    f = g.shank * np.sin(lean) - g.thigh * np.sin(back)
    h = g.ankle_height + g.shank * np.cos(lean) + g.thigh * np.cos(back)
    front = (stairs.tread, -stairs.rise + g.ankle_height)
    lean_f, knee_f = thigh_shank_angles(f - front[0], h - front[1], g)
    ok = (lean_f >= -g.ankle_plantarflexion) & (lean_f <= g.ankle_dorsiflexion) & (knee_f <= g.knee_limit)
    knee_r = (g.shank * np.sin(lean), g.ankle_height + g.shank * np.cos(lean))
    knee_l = (front[0] + g.shank * np.sin(lean_f), front[1] + g.shank * np.cos(lean_f))
    com = g.mass.com_x((f, h), ((knee_r, (0.0, g.ankle_height), 0.0), (knee_l, front, 0.0)))
    ok &= com <= stairs.tread + g.foot_front - BALANCE_MARGIN
    assert ok.sum() > 1000
    assert com[ok].max() <= bound.com + 1e-6
    assert com[ok].max() > bound.com - 0.005  # and the sampling comes near it


def test_g1s_poses_with_both_feet_down_leave_a_gap_no_hip_height_or_landing_pitch_closes() -> None:
    """Whatever the hip's height (no ceiling) and the front foot's pitch (0 to 0.3 rad), no pose
    with the rear foot flat and the front one on its tread puts G1's CoM between 30 and 300 mm
    ahead of the rear ankle: the poses behind (the rest's) and the vaulted ones ahead (the rear
    leg straight, the hip over the front foot) are apart, so no motion hands the weight over."""
    from stairs.planning.touch_down import front_ankle, pose_com

    config = _config(G1)
    g, stairs = config.robot.joint_geometry, config.stairs()
    ff, hh = np.meshgrid(np.arange(-0.6, 0.9, 0.002), np.arange(g.ankle_height, 0.70, 0.002), indexing="ij")
    lean, knee = thigh_shank_angles(ff, hh - g.ankle_height, g)
    rear = (lean >= -g.ankle_plantarflexion) & (lean <= g.ankle_dorsiflexion) & (knee <= g.knee_limit)
    behind, ahead = 0, 0
    for pitch in np.arange(0.0, 0.301, 0.02):
        front = front_ankle(stairs.rise, stairs.tread, g, float(pitch), np)
        lean_f, knee_f = thigh_shank_angles(ff - front[0], hh - front[1], g)
        ok = rear & (lean_f - pitch >= -g.ankle_plantarflexion) & (lean_f - pitch <= g.ankle_dorsiflexion)
        ok &= knee_f <= g.knee_limit
        com = pose_com(g, g.mass, (ff, hh), (np.nan_to_num(lean), np.nan_to_num(lean_f)), front, float(pitch), np)
        assert not (ok & (com > 0.03) & (com < 0.30)).any()
        behind += int((ok & (com <= 0.03)).sum())
        ahead += int((ok & (com >= 0.30)).sum())
    assert behind > 1000  # both sides are there
    assert ahead > 10


def test_talos_hands_its_weight_over_on_its_default_stairs() -> None:
    """TALOS balances there (docs/robots.md): the bound must let it, with its own landing pitch."""
    config = _config({"robot": {"name": "talos_legs"}})
    g, stairs = config.robot.joint_geometry, config.stairs()
    landing = config.foot.landing().theta_b
    ceiling = highest_rest(*_rest_args(config), over_foot=BALANCED_FOOT_MARGIN)
    bound = weight_transfer(stairs.rise, stairs.tread, g, landing, BALANCE_MARGIN, ceiling)
    assert bound.gap(BALANCE_MARGIN) < 0.0
    assert bound.com <= stairs.tread + g.foot_front - BALANCE_MARGIN + 1e-6  # never past the front toe
    assert bound.hip[1] <= ceiling + 1e-6
    assert 0.0 <= bound.front_pitch <= landing + 1e-6


def test_the_highest_rest_is_above_every_rest_pose_chosen() -> None:
    """A rule far above any the legs hold is moved to the feasible rest nearest to it: no higher
    than highest_rest, and within the grid's 2 mm of it."""
    config = _config(G1)
    args = _rest_args(config)
    top = highest_rest(*args, over_foot=BALANCED_FOOT_MARGIN)
    rule = adaptive_pose(*args[:4])
    for forward in (rule.forward, 0.0):
        pose = rest_pose(HipPose(forward, 5.0), *args, over_foot=BALANCED_FOOT_MARGIN)
        assert pose.height <= top + 1e-6  # IPOPT's tolerance on both
    assert pose.height > top - 0.002


def test_the_crossing_speed_is_the_least_that_carries_the_pendulum_past_the_toe() -> None:
    """The linear pendulum integrated from the bound's CoM with the ZMP held at the margin past
    the rear toe: 1 % faster than the crossing speed it passes that point, 1 % slower it falls
    back short of it."""
    config = _config(G1)
    g, stairs = config.robot.joint_geometry, config.stairs()
    bound = weight_transfer(stairs.rise, stairs.tread, g, 0.0, BALANCE_MARGIN)
    height, zmp = 0.45, bound.toe + BALANCE_MARGIN
    v = bound.crossing_speed(BALANCE_MARGIN, height)
    omega2, dt = 9.81 / height, 1e-4

    def farthest(speed: float) -> float:
        x, xd = bound.com, speed
        for _ in range(40_000):  # 4 s, semi-implicit Euler
            xd += omega2 * (x - zmp) * dt
            x += xd * dt
            if x > zmp or xd < 0.0:
                break
        return x

    assert farthest(1.01 * v) > zmp
    assert farthest(0.99 * v) < zmp


def _pendulum(x: float, u: float, zmp, until: float, omega: float, dt: float = 1e-4) -> tuple[float, float]:
    """The linear pendulum (u = v / omega [m]) integrated with the ZMP ``zmp(x)`` [m] until its
    CoM passes ``until`` [m] or stops; its capture point there and where its CoM got to."""
    for _ in range(200_000):  # 20 s, semi-implicit Euler
        u += omega * (x - zmp(x)) * dt
        x += omega * u * dt
        if x >= until or u < 0.0:
            break
    return x + u, x


def test_from_rest_over_the_rear_foot_the_capture_point_stays_within_the_moving_bound() -> None:
    """From rest anywhere over the rear foot, with the ZMP anywhere between the heel's margin and
    the CoM (held at the margin: the fastest; or wandering behind the CoM, which then always
    reaches the bound's X), the capture point there never passes 2 X - a, and from just ahead
    of a with the ZMP held at a it comes within 1 mm."""
    config = _config(G1)
    g, stairs = config.robot.joint_geometry, config.stairs()
    bound = weight_transfer(stairs.rise, stairs.tread, g, 0.0, BALANCE_MARGIN)
    a, omega = BALANCE_MARGIN - bound.heel, np.sqrt(9.81 / 0.45)
    farthest = bound.toe + BALANCE_MARGIN - bound.moving_gap(BALANCE_MARGIN)
    assert farthest == pytest.approx(2.0 * bound.com - a)
    assert bound.moving_gap(BALANCE_MARGIN) > 0.04  # G1, its hip at any height: 45.5 mm short
    rng = np.random.default_rng(7)
    best = -np.inf
    for start in np.linspace(a + 1e-4, bound.com - 1e-3, 7):
        held, _ = _pendulum(start, 0.0, lambda x: a, bound.com, omega)
        share = rng.uniform(0.0, 1.0, 64)
        wandering, reached = _pendulum(
            start, 0.0, lambda x, w=share, s=start: a + w[int(1e4 * abs(x)) % 64] * (min(x, s) - a), bound.com, omega
        )
        assert reached >= bound.com  # a ZMP behind the CoM never stops it
        assert max(held, wandering) <= farthest + 1e-4
        best = max(best, held)
    assert best > farthest - 0.001


def test_a_com_that_never_stops_needs_the_unstopped_speed_all_along() -> None:
    """With the ZMP held at a, the pendulum that passes a at exactly the unstopped speed (its
    least on the way: it only speeds up) reaches the bound's X with its capture point on the
    margin past the toe; 1 % more there and it crosses, 1 % less and it falls short."""
    config = _config(G1)
    g, stairs = config.robot.joint_geometry, config.stairs()
    bound = weight_transfer(stairs.rise, stairs.tread, g, 0.0, BALANCE_MARGIN)
    height = 0.6
    a, omega = BALANCE_MARGIN - bound.heel, np.sqrt(9.81 / height)
    speed = bound.unstopped_speed(BALANCE_MARGIN, height)
    assert speed > 0.3  # G1: 0.38 m/s on the tallest pendulum its hip allows
    target = bound.toe + BALANCE_MARGIN
    exact, _ = _pendulum(a, speed / omega, lambda x: a, bound.com, omega, dt=1e-5)
    faster, _ = _pendulum(a, 1.01 * speed / omega, lambda x: a, bound.com, omega)
    slower, _ = _pendulum(a, 0.99 * speed / omega, lambda x: a, bound.com, omega)
    assert exact == pytest.approx(target, abs=2e-4)
    assert slower < target < faster


def test_a_robot_without_its_mass_measured_has_no_bound() -> None:
    from dataclasses import replace

    g = _config(G1).robot.joint_geometry
    with pytest.raises(ValueError, match="mass"):
        weight_transfer(0.17, 0.29, replace(g, mass=None), 0.0, BALANCE_MARGIN)


@pytest.mark.slow
def test_g1s_balance_refusal_says_the_weight_cannot_be_handed_over() -> None:
    from stairs.planning.planner import plan

    config = parse_request({**G1, "strategies": ["virtual_slope"], "balance": "multibody"}).to_config()
    with pytest.raises(Unbalanced) as err:
        plan(config)
    g, stairs = config.robot.joint_geometry, config.stairs()
    rest = rest_pose(adaptive_pose(*_rest_args(config)[:4]), *_rest_args(config), over_foot=BALANCED_FOOT_MARGIN)
    ceiling = max(rest.height, highest_rest(*_rest_args(config), over_foot=BALANCED_FOOT_MARGIN))
    bound = weight_transfer(stairs.rise, stairs.tread, g, 0.0, BALANCE_MARGIN, ceiling)
    message = str(err.value)
    assert err.value.field == "balance"
    assert f"reaches at most {1e3 * bound.com:.1f} mm ahead of the rear ankle" in message
    assert f"{1e3 * bound.gap(BALANCE_MARGIN):.1f} mm short of 10 mm past the rear toe" in message
    assert f"highest rest ({ceiling:.3f} m)" in message
    assert f"({1e3 * bound.moving_gap(BALANCE_MARGIN):.1f} mm short), and a CoM that has not stopped" in message
    # the speed on the tallest pendulum the hip allows, kept since the other foot lifted off
    since = config.timing.t3 - config.timing.t2 + config.foot.heel_hold
    speed = bound.unstopped_speed(BALANCE_MARGIN, ceiling + g.mass.trunk.up)
    assert f"lifted off ({since:g} s before) would have had to keep {speed:.2f} m/s or more" in message
    assert f"({speed * since:.2f} m travelled in that time)" in message


def test_the_note_speaks_only_where_the_bound_falls_short() -> None:
    """The context of a plan: G1 landing flat on its default stairs gets the note, TALOS on its
    default stairs (it hands its weight over: above) none, nor the paper robot (its toe-foot)."""
    from stairs.planning.planner import planning_context
    from stairs.planning.weight_transfer import transfer_note

    g1 = planning_context(parse_request({**G1, "balance": "multibody", "rate_hz": 100}).to_config())
    note = transfer_note(g1, BALANCE_MARGIN)
    assert note is not None
    assert "mm short of 10 mm past the rear toe" in note
    assert "nor moving" in note
    for request in ({"robot": {"name": "talos_legs"}, "rate_hz": 100}, {"balance": "multibody", "rate_hz": 100}):
        assert transfer_note(planning_context(parse_request(request).to_config()), BALANCE_MARGIN) is None
