"""Whole-body leg IK of a real robot: batched against sequential, and the planar closed form.

Run: .venv/bin/python benchmark/bench_whole_body.py [--robot talos_legs] [--strategy circular]

Plans the default request for the robot (its derived planar geometry, rigid foot, toe-off
angle, 1 kHz) with one hip strategy, then times on every sample of that plan, in one run: the
sole targets (planar feet to 6-D poses), the sequential whole-body IK (two 6-joint legs, damped
least squares on Pinocchio frame Jacobians, warm-started sample by sample: the reference), the
batched one (every sample at once, coarse samples from the crouch, the rest from their
interpolation; three strides; dq: the largest difference from the reference's joints), and the
planar closed form for both legs. Each row: the best of three runs. PlaCo and pink are not in
this environment's dependencies (PlaCo pins its own pin): see docs/performance.md.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin
from machine import cpu_name

from stairs.ik.analytic_ik import AnalyticIK
from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.robot.batched_whole_body_ik import BatchedWholeBodyIK
from stairs.robot.real_robot import RealRobot
from stairs.robot.sole_targets import sole_targets
from stairs.robot.whole_body_ik import WholeBodyIK


def _best(run: Callable[[], Any], repeat: int = 3) -> tuple[float, Any]:
    best, out = float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        out = run()
        best = min(best, time.perf_counter() - start)
    return best, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="talos_legs")
    parser.add_argument("--strategy", default="circular")
    args = parser.parse_args()
    robot = RealRobot.load(args.robot)
    config = parse_request({"robot": {"name": args.robot}, "strategies": [args.strategy]}).to_config()
    sp = plan(config).plans[args.strategy]
    points, t = sp.points, sp.t
    n = t.size
    base = np.zeros((n, 3))
    base[:, 0] = points["H"][:, 0] - robot.geometry.hip_offset[0]
    base[:, 2] = points["H"][:, 1] - robot.geometry.hip_offset[1]
    t_targets, targets = _best(lambda: sole_targets(points, robot.geometry.leg_y, robot.sole_offsets))
    poses = ([pin.SE3(m) for m in targets[0]], [pin.SE3(m) for m in targets[1]])
    t_seq, seq = _best(lambda: WholeBodyIK(robot).solve(base, poses, t), repeat=1)
    rows = [("sequential DLS (reference)", t_seq, seq)]
    for stride in (8, 16, 32):
        elapsed, sol = _best(lambda stride=stride: BatchedWholeBodyIK(robot, stride=stride).solve(base, targets, t))
        rows.append((f"batched DLS, stride {stride}", elapsed, sol))
    analytic = AnalyticIK()

    def closed_form() -> None:
        for leg in (1, 2):
            analytic.solve(sp.targets[f"A{leg}"] - points["H"], config.robot.parameters.leg(leg), leg)

    t_closed, _ = _best(closed_form)
    legs = np.r_[robot.leg_q[0], robot.leg_q[1]]
    print(f"machine: {cpu_name()}, {args.robot}, {args.strategy}, {n} samples (the whole plan)")
    print(f"sole targets (6-D poses from the planar feet): {t_targets * 1e6 / n:.2f} us per sample")
    print("| solver | us per sample (both legs) | iterations mean / max | max sole error [m] | max dq [rad] |")
    print("|---|---|---|---|---|")
    for label, elapsed, sol in rows:
        print(f"| {label} | {elapsed * 1e6 / n:.1f} | {sol.iterations.mean():.2f} / {sol.iterations.max()} | "
              f"{sol.position_error.max():.1e} | {np.abs(sol.q[:, legs] - seq.q[:, legs]).max():.1e} |")  # fmt: skip
    print(f"| planar closed form | {t_closed * 1e6 / n:.3f} | 0 / 0 | - | - |")
    print(f"ratio sequential / batched (stride 16, the default): {t_seq / rows[2][1]:.1f}")


if __name__ == "__main__":
    main()
