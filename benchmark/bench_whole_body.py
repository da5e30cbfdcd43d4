"""Whole-body leg IK of a real robot against the planar closed form, on the same plan.

Run: .venv/bin/python benchmark/bench_whole_body.py [--robot talos_legs]

Plans the default stairs (circular hip, 1 kHz) with the robot's derived planar geometry,
then times, per sample, the planar closed form for both legs and the robot's whole-body IK
(two 6-joint legs to 6-D sole poses, damped least squares on Pinocchio frame Jacobians,
warm-started). The whole-body IK runs on the samples before the first one the robot cannot
follow (docs/robots.md); the script says how many that is.
"""

from __future__ import annotations

import argparse
import time

from machine import cpu_name

from ik.analytic_ik import AnalyticIK
from planning.exceptions import RobotCannotFollow
from planning.planner import PlannerConfig, plan
from planning.timing import FootParameters
from planning.whole_body import solve_real_robot
from robot.real_robot import RealRobot


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="talos_legs")
    args = parser.parse_args()
    robot = RealRobot.load(args.robot)
    config = PlannerConfig(robot=robot.parameters(), strategies=("circular",), foot=FootParameters(0.0, 1.0472))
    sp = plan(config).plans["circular"]
    points, t = sp.points, sp.t
    try:
        solve_real_robot(robot, points, t)
        n = t.size
    except RobotCannotFollow as err:
        n = err.index
    start = time.perf_counter()
    sol = solve_real_robot(robot, {k: v[:n] for k, v in points.items()}, t[:n])
    whole = (time.perf_counter() - start) / n
    analytic = AnalyticIK()
    start = time.perf_counter()
    for leg in (1, 2):
        analytic.solve(sp.targets[f"A{leg}"][:n] - points["H"][:n], config.robot.leg(leg), leg)
    closed = (time.perf_counter() - start) / n
    print(f"machine: {cpu_name()}, {args.robot}, {n} of {t.size} samples followed")
    print("| solver | us per sample (both legs) | iterations mean / max | max sole error [m] |")
    print("|---|---|---|---|")
    print(f"| whole-body DLS | {whole * 1e6:.1f} | {sol.iterations.mean():.2f} / {sol.iterations.max()} | "
          f"{sol.position_error.max():.1e} |")  # fmt: skip
    print(f"| planar closed form | {closed * 1e6:.3f} | 0 / 0 | - |")
    print(f"ratio whole-body / closed form: {whole / closed:.0f}")


if __name__ == "__main__":
    main()
