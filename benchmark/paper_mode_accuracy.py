"""Every sample of the default plan with the paper's sequential neural IK, against the closed form.

Run: .venv/bin/python benchmark/paper_mode_accuracy.py [--ik neural-paper] [--json out.json]

Slow on purpose (one training per instant, about 93,000 instants): this is the accuracy check
of issue 3 for paper mode, too slow for the test suite, which checks batched mode on every
sample and paper mode on segments. Prints per strategy the largest ankle residual, the largest
joint difference from the closed form, the iteration statistics and the derivative metrics.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from stairs.ik.ik_solver import IKSolver
from stairs.planning.planner import PlannerConfig, plan


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ik", default="neural-paper", help="solver to check (default neural-paper)")
    parser.add_argument("--json", help="also write the figures here")
    args = parser.parse_args()
    reference = plan(PlannerConfig())
    start = time.perf_counter()
    result = plan(PlannerConfig(ik=args.ik))
    seconds = time.perf_counter() - start
    rows = {}
    for name, sp in result.plans.items():
        ref = reference.plans[name]
        joint = float(np.abs(IKSolver.wrap(sp.joints[:, :4] - ref.joints[:, :4])).max())
        rows[name] = {
            "samples_per_leg": int(sp.t.size),
            "max_residual_m": float(sp.ik_residual.max()),
            "max_ik_error_m": sp.metrics.max_ik_error,
            "max_joint_error_rad": joint,
            "mean_iterations": float(sp.ik_iterations.mean()),
            "max_iterations": int(sp.ik_iterations.max()),
            "unconverged": int(np.sum(sp.ik_iterations >= 5000)),
            "max_abs_joint_acc": sp.metrics.max_abs_joint_acc,
            "max_abs_joint_acc_closed_form": ref.metrics.max_abs_joint_acc,
            "max_abs_joint_jerk": sp.metrics.max_abs_joint_jerk,
        }
        print(name, json.dumps(rows[name]))
    print(f"{args.ik}: {seconds:.0f} s for the whole plan; warnings: {result.warnings}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"solver": args.ik, "seconds": seconds, "plans": rows, "warnings": result.warnings}, f, indent=2)


if __name__ == "__main__":
    main()
