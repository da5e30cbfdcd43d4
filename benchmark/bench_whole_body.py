"""Whole-body leg IK of a real robot against the planar closed form, on the same plan.

Run: .venv/bin/python benchmark/bench_whole_body.py [--robot talos_legs] [--strategy circular]

Plans the default request for the robot (its derived planar geometry, rigid foot, toe-off
angle, 1 kHz) with one hip strategy, then times on every sample of that plan the planar closed
form for both legs and the robot's whole-body IK (two 6-joint legs to 6-D sole poses, damped
least squares on Pinocchio frame Jacobians, warm-started), in one run.
"""

from __future__ import annotations

import argparse
import time

from machine import cpu_name

from stairs.ik.analytic_ik import AnalyticIK
from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.robot.real_robot import RealRobot


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="talos_legs")
    parser.add_argument("--strategy", default="circular")
    args = parser.parse_args()
    robot = RealRobot.load(args.robot)
    config = parse_request({"robot": {"name": args.robot}, "strategies": [args.strategy]}).to_config()
    sp = plan(config).plans[args.strategy]
    points, t = sp.points, sp.t
    start = time.perf_counter()
    sol = robot.solve_whole_body(points, t)
    whole = (time.perf_counter() - start) / t.size
    analytic = AnalyticIK()
    start = time.perf_counter()
    for leg in (1, 2):
        analytic.solve(sp.targets[f"A{leg}"] - points["H"], config.robot.parameters.leg(leg), leg)
    closed = (time.perf_counter() - start) / t.size
    print(f"machine: {cpu_name()}, {args.robot}, {args.strategy}, {t.size} samples (the whole plan)")
    print("| solver | us per sample (both legs) | iterations mean / max | max sole error [m] |")
    print("|---|---|---|---|")
    print(f"| whole-body DLS | {whole * 1e6:.1f} | {sol.iterations.mean():.2f} / {sol.iterations.max()} | "
          f"{sol.position_error.max():.1e} |")  # fmt: skip
    print(f"| planar closed form | {closed * 1e6:.3f} | 0 / 0 | - |")
    print(f"ratio whole-body / closed form: {whole / closed:.0f}")


if __name__ == "__main__":
    main()
