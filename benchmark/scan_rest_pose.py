"""Where the rest pose between steps stops a real robot: an exhaustive scan of the planar pose.

Run: .venv/bin/python benchmark/scan_rest_pose.py [--robot g1] [--rise 0.17] [--tread 0.29]

The moment the landing foot touches down, the stance foot flat on the upper tread (its toe the
planner's 0.01 m back from the nosing) and the landing foot on its toe on the next tread (at the
next nosing's setback, pitched theta_l): for every hip position of a 1 mm grid and every landing
pitch 0-0.8 rad, both legs' knees (knee forward) and ankles from the planar thigh-shank chains
of the real ankles (the robot's own thigh, shank, ankle height, foot and joint limits, measured
by ``stairs robots``), and the largest violation of: each ankle within its joint's dorsi- and
plantar-flexion limits, each knee bend within [0, its limit], the hip at or above the squat
limit, and the hip no further behind the stance ankle than a bound swept from the heel's 2 cm
margin (the planner's rule) backwards. A negative least violation is a pose that meets them all
(its margin in rad). It tells how far the hip must sit behind the foot, where the joints alone
would hold the pose. The last column is the centre of mass of the full model at that pose, torso
upright (the project's whole-body IK puts the soles there, the base moved with the hip; the
other joints at their neutral), ahead of the stance ankle and ahead of its heel: whether the
robot's weight is over its foot where the hip is not. Nothing is asserted: the
rest-pose optimiser (``stairs/planning/rest_pose.py``) and its tests hold the planner's own
problem; this is the table docs/robots.md quotes.
"""

from __future__ import annotations

import argparse

import numpy as np

from stairs.planning.adaptive_height import SQUAT_LIMIT
from stairs.planning.stairs import TOE_SETBACK

_GRID_M = 0.001
_PITCHES = np.linspace(0.0, 0.8, 81)  # [rad] landing pitches scanned


def _leg(ankle: tuple[float, float], hip: tuple[np.ndarray, np.ndarray], thigh: float, shank: float):
    """Reachable, shank lean from vertical [rad] (forward positive, knee forward) and knee bend [rad]."""
    dx, dz = hip[0] - ankle[0], hip[1] - ankle[1]
    d = np.hypot(dx, dz)
    at_ankle = (shank**2 + d**2 - thigh**2) / (2 * shank * d)
    at_knee = (thigh**2 + shank**2 - d**2) / (2 * thigh * shank)
    reachable = (d <= thigh + shank) & (np.abs(at_ankle) <= 1.0)
    lean = np.arctan2(dx, dz) + np.arccos(np.clip(at_ankle, -1.0, 1.0))
    return reachable, lean, np.pi - np.arccos(np.clip(at_knee, -1.0, 1.0))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="g1")
    parser.add_argument("--rise", type=float, default=0.17)
    parser.add_argument("--tread", type=float, default=0.29)
    args = parser.parse_args()
    from stairs.robot.real_robot import RealRobot

    robot = RealRobot.load(args.robot)
    g = robot.geometry
    h, toe = g.ankle_height, g.foot_front
    squat = SQUAT_LIMIT * (g.thigh + g.shank + h)
    stance = (-TOE_SETBACK - toe, h)  # nosing at x = 0, the upper tread at z = 0
    hip = np.meshgrid(np.arange(-0.6, 0.4, _GRID_M), np.arange(-0.2, 0.8, _GRID_M))
    ok_s, lean_s, bend_s = _leg(stance, hip, g.thigh, g.shank)
    print(
        f"{args.robot} on {args.rise:.2f} x {args.tread:.2f} m: thigh {g.thigh:.3f}, shank {g.shank:.3f}, ankle "
        f"height {h:.3f}, foot {toe:.3f} / {g.foot_back:.3f} m; ankle {g.ankle_dorsiflexion:.3f} / "
        f"{g.ankle_plantarflexion:.3f} rad, knee {g.knee_limit:.3f} rad, squat limit {squat:.3f} m"
    )
    print()
    print("| hip at most behind the stance ankle [m] | least violation [rad] | landing pitch [rad] "
          "| hip: ahead of the stance ankle / height [m] | stance / landing ankle [rad] | knees [rad] "
          "| CoM ahead of the stance ankle / heel [m] |")  # fmt: skip
    print("|---|---|---|---|---|---|---|")
    for back in (g.foot_back - 0.02, g.foot_back, g.foot_back + 0.02, g.foot_back + 0.04, g.foot_back + 0.07):
        best: tuple | None = None
        for pitch in _PITCHES:
            tip = (args.tread - TOE_SETBACK, -args.rise)
            landing = (
                tip[0] - toe * np.cos(pitch) + h * np.sin(pitch),
                tip[1] + toe * np.sin(pitch) + h * np.cos(pitch),
            )
            ok_l, lean_l, bend_l = _leg(landing, hip, g.thigh, g.shank)
            ankle_l = lean_l - pitch  # dorsiflexion of a foot pitched toes-down
            # Metres scaled by 10 beside radians: a pose out of its bounds by 1 mm counts as 0.01 rad.
            violation = np.maximum.reduce([
                lean_s - g.ankle_dorsiflexion, -g.ankle_plantarflexion - lean_s, bend_s - g.knee_limit, -bend_s,
                ankle_l - g.ankle_dorsiflexion, -g.ankle_plantarflexion - ankle_l, bend_l - g.knee_limit, -bend_l,
                10 * (squat - hip[1]), 10 * ((stance[0] - back) - hip[0]), 10 * (hip[0] - (stance[0] + toe - 0.02)),
            ])  # fmt: skip
            violation = np.where(ok_s & ok_l, violation, np.inf)
            i = np.unravel_index(np.argmin(violation), violation.shape)
            if best is None or violation[i] < best[0]:
                best = (
                    violation[i],
                    pitch,
                    hip[0][i] - stance[0],
                    hip[1][i],
                    lean_s[i],
                    ankle_l[i],
                    bend_s[i],
                    bend_l[i],
                )
        v, pitch, ahead, height, a_s, a_l, k_s, k_l = best  # type: ignore[misc]
        com = _com_ahead(robot, (stance[0] + ahead, height), stance, (args.tread - TOE_SETBACK, -args.rise), pitch)
        where = "- (beyond a joint limit)" if com is None else f"{com:+.3f} / {com + g.foot_back:+.3f}"
        print(f"| {back:.3f} | {v:+.4f} | {pitch:.2f} | {ahead:.3f} / {height:.3f} | {a_s:.3f} / {a_l:.3f} "
              f"| {k_s:.3f} / {k_l:.3f} | {where} |")  # fmt: skip


def _com_ahead(robot, hip: tuple[float, float], ankle: tuple[float, float], tip: tuple[float, float], pitch: float):
    """The full model's CoM x [m] ahead of the stance ankle with the hip at ``hip``, the stance
    foot flat under ``ankle`` and the landing foot's toe on ``tip``, pitched ``pitch`` toes
    down [rad]; None where the whole-body IK cannot hold it within the joint limits."""
    import pinocchio as pin

    from stairs.exceptions import RobotCannotFollow
    from stairs.robot.sole_targets import sole_targets
    from stairs.robot.whole_body_ik import WholeBodyIK

    g = robot.geometry
    toe = g.foot_front
    landing = np.array([tip[0] - toe * np.cos(pitch), tip[1] + toe * np.sin(pitch)])  # on the sole, under the ankle
    points = {
        "A1": np.array([[ankle[0], 0.0]]), "S1": np.array([[ankle[0] + toe, 0.0]]),
        "A2": landing[None], "S2": np.array([tip]),
    }  # fmt: skip
    targets = sole_targets(points, g.leg_y, robot.sole_offsets)
    base = np.array([[hip[0] - g.hip_offset[0], 0.0, hip[1] - g.hip_offset[1]]])
    poses = ([pin.SE3(targets[0][0])], [pin.SE3(targets[1][0])])
    try:
        q = WholeBodyIK(robot).solve(base, poses, np.zeros(1)).q[0]
    except RobotCannotFollow:
        return None
    return float(pin.centerOfMass(robot.model, robot.model.createData(), q)[0] - ankle[0])


if __name__ == "__main__":
    main()
