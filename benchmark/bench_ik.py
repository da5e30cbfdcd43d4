"""Leg IK solvers side by side on the same targets, in one process.

Run: .venv/bin/python benchmark/bench_ik.py [--instants 3500] [--json out.json]

Targets: both legs of the default plan (1 kHz, brachistochrone hip), the first ``--instants``
samples of each leg (0 takes all). Solvers: the paper's networks one instant after another
(neural-paper), the same networks all at once (neural), the amortised network with
Gauss-Newton (neural-amortised), the closed form (analytic), and Pinocchio's damped least
squares on the frame Jacobian, warm-started along the trajectory (the usual numerical IK).
For each: wall time per sample, largest ankle error (eq. 26-27 of the answer against the
target, computed here), largest joint error against the closed form, and the ratio of time
per sample against sequential paper mode. Amortised throughput is also measured on 1e6
samples. Runs on CUDA too when torch sees a GPU (the neural solvers pick it).
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable

import numpy as np
import pinocchio as pin
import torch
from machine import cpu_name

from stairs.ik.amortised_ik import AmortisedIK
from stairs.ik.analytic_ik import AnalyticIK
from stairs.ik.batched_ik import BatchedIK
from stairs.ik.ik_solver import IKSolution, IKSolver
from stairs.ik.neural_ik import default_device
from stairs.ik.paper_ik import PaperIK
from stairs.ik.workspace_weights import workspace_weights
from stairs.planning.planner import PlannerConfig, plan
from stairs.robot.model import BipedModel
from stairs.robot.parameters import LegGeometry


class PinocchioDLS(IKSolver):
    """Damped least squares on Pinocchio's frame Jacobian of the ankle, warm-started."""

    name = "pinocchio-dls"

    def __init__(self, model: BipedModel, damping: float = 1e-6, tolerance: float = 1e-12, max_steps: int = 100):
        self.model = model.model
        self.data = self.model.createData()
        self.damping, self.tolerance, self.max_steps = damping, tolerance, max_steps

    def solve(self, targets: np.ndarray, leg: LegGeometry, leg_index: int) -> IKSolution:
        m, d = self.model, self.data
        frame = m.getFrameId(f"A{leg_index}")
        cols = [m.joints[m.getJointId(f"hip{leg_index}")].idx_v, m.joints[m.getJointId(f"K{leg_index}")].idx_v]
        q = pin.neutral(m)
        q[cols[0]], q[cols[1]] = 1.2, 0.5  # a bent leg, on the human branch
        n = len(targets)
        hip, knee, residual = np.empty(n), np.empty(n), np.empty(n)
        steps = np.zeros(n, dtype=np.int64)
        eye = self.damping * np.eye(2)
        for i, target in enumerate(targets):
            for k in range(self.max_steps + 1):
                pin.forwardKinematics(m, d, q)
                pin.updateFramePlacement(m, d, frame)
                p = d.oMf[frame].translation
                e = np.array([target[0] - p[0], target[1] - p[2]])
                if np.hypot(e[0], e[1]) < self.tolerance or k == self.max_steps:
                    break
                jac = pin.computeFrameJacobian(m, d, q, frame, pin.LOCAL_WORLD_ALIGNED)[[0, 2]][:, cols]
                dq = jac.T @ np.linalg.solve(jac @ jac.T + eye, e)
                q[cols[0]] += dq[0]
                q[cols[1]] += dq[1]
            hip[i], knee[i], residual[i], steps[i] = q[cols[0]], q[cols[1]], np.hypot(*e), k
        return IKSolution(hip, knee, residual, steps, residual < self.tolerance)


def _timed(solve: Callable[[], IKSolution]) -> tuple[IKSolution, float]:
    start = time.perf_counter()
    sol = solve()
    return sol, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--instants", type=int, default=3500, help="samples per leg (0: the whole plan)")
    parser.add_argument("--skip-paper", action="store_true", help="leave out sequential paper mode (slow)")
    parser.add_argument("--json", help="also write the figures here")
    args = parser.parse_args()

    config = PlannerConfig(strategies=("brachistochrone",))
    sp = plan(config).plans["brachistochrone"]
    rows = slice(None) if args.instants == 0 else slice(0, args.instants)
    legs = {k: config.robot.parameters.leg(k) for k in (1, 2)}
    targets = {k: (sp.targets[f"A{k}"] - sp.points["H"])[rows] for k in (1, 2)}
    n = sum(len(t) for t in targets.values())
    reference = {k: AnalyticIK().solve(targets[k], legs[k], k) for k in (1, 2)}

    start = time.perf_counter()
    for k in (1, 2):
        workspace_weights(legs[k], 0)  # load or train, outside the timing
    prepare = time.perf_counter() - start

    solvers: dict[str, IKSolver] = {
        "neural-paper": PaperIK(),
        "neural": BatchedIK(),
        "neural-amortised": AmortisedIK(),
        "analytic": AnalyticIK(),
        "pinocchio-dls": PinocchioDLS(BipedModel.build(config.robot.parameters)),
    }
    if args.skip_paper:
        del solvers["neural-paper"]
    rows_out = []
    for name, solver in solvers.items():
        solver.solve(targets[1][:50], legs[1], 1)  # warm-up (imports, allocations)
        seconds, ankle, joint, iters = 0.0, 0.0, 0.0, 0
        for k in (1, 2):
            sol, dt = _timed(lambda s=solver, k=k: s.solve(targets[k], legs[k], k))
            seconds += dt
            reached = IKSolver.forward(sol.hip, sol.knee, legs[k])
            ankle = max(ankle, float(np.linalg.norm(reached - targets[k], axis=1).max()))
            ref = reference[k]
            dh = np.abs(IKSolver.wrap(sol.hip - ref.hip)).max()
            dk = np.abs(IKSolver.wrap(sol.knee - ref.knee)).max()
            joint = max(joint, float(dh), float(dk))
            iters = max(iters, int(sol.iterations.max()))
        rows_out.append(
            {"solver": name, "seconds": seconds, "us_per_sample": 1e6 * seconds / n, "max_ankle_error_m": ankle,
             "max_joint_error_rad": joint, "max_iterations": iters}
        )  # fmt: skip

    amortised = AmortisedIK()
    big = np.resize(targets[1], (1_000_000, 2))
    amortised.solve(big[:1000], legs[1], 1)
    _, dt_big = _timed(lambda: amortised.solve(big, legs[1], 1))

    base = {r["solver"]: r["us_per_sample"] for r in rows_out}
    paper = base.get("neural-paper")
    print(f"machine: {cpu_name()}, {torch.get_num_threads()} torch threads, device {default_device()}")
    if torch.cuda.is_available():
        print(f"gpu: {torch.cuda.get_device_name()}")
    print(f"targets: {n} ({n // 2} per leg) from the default plan at 1 kHz")
    print(f"amortised network: loaded or trained in {prepare:.1f} s (once per leg geometry, then cached)\n")
    print(
        "| solver | us/sample | max ankle error [m] | max joint error vs closed form [rad] | max iterations |", end=""
    )
    print(" paper / this |")
    print("|---|---|---|---|---|---|")
    for r in rows_out:
        ratio = f"{paper / r['us_per_sample']:.1f}" if paper else "-"
        print(f"| {r['solver']} | {r['us_per_sample']:.3g} | {r['max_ankle_error_m']:.2g} | "
              f"{r['max_joint_error_rad']:.2g} | {r['max_iterations']} | {ratio} |")  # fmt: skip
    print(f"\namortised inference + refinement on 1e6 samples: {1e6 / dt_big:.3g} samples/s ({dt_big:.2f} s)")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"machine": cpu_name(), "device": str(default_device()), "samples": n, "rows": rows_out,
                       "amortised_samples_per_s": 1e6 / dt_big, "prepare_s": prepare}, f, indent=2)  # fmt: skip


if __name__ == "__main__":
    main()
