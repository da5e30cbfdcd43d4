"""Does a learned seed speed up the real robots' batched whole-body IK? Measured side by side.

Run: .venv/bin/python benchmark/bench_learned_seed.py [--robot talos_legs] [--steps 3000]

Plans the robot's default request (one strategy, 1 kHz) and solves its legs on every sample
three ways, in one run, each the best of three:

- shipped: every 16th sample from the crouch, the rest from their cubic Hermite interpolation
  in time (``BatchedWholeBodyIK``, the default);
- learned: an amortised network per leg (sole pose in the root frame -> the six leg joints,
  a 9-64-64-6 tanh MLP trained here on forward kinematics of joints drawn over the range the
  plan uses, 0.3 rad wider each way) seeds every sample, then the same batched Newton;
- learned + Hermite: the network seeds only the coarse samples, the Hermite rest as shipped.

Prints time per sample, Newton steps and the seed's distance from the answer. Training time
is reported apart (it would be paid once per robot and cached, as the paper robot's is).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch
from machine import cpu_name

from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.robot.batched_whole_body_ik import BatchedWholeBodyIK, _hermite
from stairs.robot.leg_chain import LegChain
from stairs.robot.real_robot import RealRobot
from stairs.robot.sole_targets import sole_targets
from stairs.robot.whole_body_ik import WholeBodyIK


def _features(pose: np.ndarray) -> np.ndarray:
    """(n, 9): sole position [m] and the first two columns of its rotation, in the root frame."""
    return np.concatenate([pose[:, :3, 3], pose[:, :3, 0], pose[:, :3, 1]], axis=1)


def _train(chain: LegChain, lo: np.ndarray, hi: np.ndarray, steps: int, seed: int) -> torch.nn.Module:
    rng = np.random.default_rng(seed)
    torch.manual_seed(seed)
    q = rng.uniform(lo, hi, (200_000, lo.size))
    rotation, position, _, _ = chain.forward(np.tile(np.eye(4), (q.shape[0], 1, 1)), q)
    pose = np.zeros((q.shape[0], 4, 4))
    pose[:, :3, :3], pose[:, :3, 3] = rotation, position
    x = torch.as_tensor(_features(pose), dtype=torch.float32)
    y = torch.as_tensor(q, dtype=torch.float32)
    mean, scale = x.mean(0), x.std(0) + 1e-6
    net = torch.nn.Sequential(
        torch.nn.Linear(9, 64), torch.nn.Tanh(), torch.nn.Linear(64, 64), torch.nn.Tanh(), torch.nn.Linear(64, lo.size)
    )
    optimiser = torch.optim.Adam(net.parameters(), lr=3e-3)
    schedule = torch.optim.lr_scheduler.CosineAnnealingLR(optimiser, steps, eta_min=1e-5)
    for _ in range(steps):
        batch = torch.randint(0, x.shape[0], (4096,))
        loss = ((net((x[batch] - mean) / scale) - y[batch]) ** 2).mean()
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
        schedule.step()
    return torch.nn.Sequential(_Normalise(mean, scale), net).eval()


class _Normalise(torch.nn.Module):
    def __init__(self, mean: torch.Tensor, scale: torch.Tensor) -> None:
        super().__init__()
        self.mean, self.scale = mean, scale

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return (x - self.mean) / self.scale


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="talos_legs")
    parser.add_argument("--strategy", default="circular")
    parser.add_argument("--steps", type=int, default=3000, help="training steps per leg network")
    args = parser.parse_args()
    torch.set_num_threads(2)
    robot = RealRobot.load(args.robot)
    model = robot.model
    config = parse_request({"robot": {"name": args.robot}, "strategies": [args.strategy]}).to_config()
    sp = plan(config).plans[args.strategy]
    points, t = sp.points, sp.t
    n = t.size
    base = np.zeros((n, 3))
    base[:, 0] = points["H"][:, 0] - robot.geometry.hip_offset[0]
    base[:, 2] = points["H"][:, 1] - robot.geometry.hip_offset[1]
    targets = sole_targets(points, robot.geometry.leg_y, robot.sole_offsets)
    solver = BatchedWholeBodyIK(robot)
    reference = solver.solve(base, targets, t)
    placement = model.jointPlacements[1]
    root = np.tile(placement.homogeneous, (n, 1, 1))
    root[:, :3, 3] += base
    chains = [LegChain.build(model, robot.sole_ids[leg], robot.leg_q[leg]) for leg in (0, 1)]
    nets, train_s = [], 0.0
    for chain in chains:
        used = reference.q[:, chain.q_index]
        lo = np.maximum(used.min(0) - 0.3, model.lowerPositionLimit[chain.q_index])
        hi = np.minimum(used.max(0) + 0.3, model.upperPositionLimit[chain.q_index])
        start = time.perf_counter()
        nets.append(_train(chain, lo, hi, args.steps, seed=len(nets)))
        train_s += time.perf_counter() - start
    local = [np.linalg.inv(root) @ targets[leg] for leg in (0, 1)]
    coarse = np.unique(np.r_[np.arange(0, n, solver.stride), n - 1])

    def learned(rows: np.ndarray | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        q = np.empty((n, model.nq))
        steps = np.zeros(n, dtype=np.int64)
        seed_error = []
        for leg, (chain, net) in enumerate(zip(chains, nets, strict=True)):
            bounds = (model.lowerPositionLimit[chain.q_index], model.upperPositionLimit[chain.q_index])
            pick = np.arange(n) if rows is None else rows
            with torch.no_grad():
                guess = net(torch.as_tensor(_features(local[leg][pick]), dtype=torch.float32)).double().numpy()
            guess = np.clip(guess, *bounds)
            first = np.zeros(n, dtype=np.int64)
            if rows is not None:
                solved, _, first_steps = solver._newton(chain, root[rows], targets[leg][rows], guess, bounds)
                first[rows] = first_steps
                guess = _hermite(rows, solved, n)
            seed_error.append(np.abs(guess - reference.q[:, chain.q_index]).max(axis=1))
            q[:, chain.q_index], _, s = solver._newton(chain, root, targets[leg], guess, bounds)
            steps = np.maximum(steps, s + first)
        return q, steps, np.max(seed_error, axis=0)

    def shipped_seed_error() -> np.ndarray:
        crouch = WholeBodyIK(robot).crouch()
        out = []
        for leg, chain in enumerate(chains):
            bounds = (model.lowerPositionLimit[chain.q_index], model.upperPositionLimit[chain.q_index])
            start = np.tile(crouch[chain.q_index], (coarse.size, 1))
            solved, _ = solver._coarse(chain, root[coarse], targets[leg][coarse], start, bounds)
            out.append(np.abs(_hermite(coarse, solved, n) - reference.q[:, chain.q_index]).max(axis=1))
        return np.max(out, axis=0)

    rows = []
    for name, run in (
        ("shipped (crouch every 16th + Hermite)", lambda: solver.solve(base, targets, t)),
        ("learned seed, every sample", lambda: learned(None)),
        ("learned seed every 16th + Hermite", lambda: learned(coarse)),
    ):
        best, out = float("inf"), None
        for _ in range(3):
            start = time.perf_counter()
            out = run()
            best = min(best, time.perf_counter() - start)
        if isinstance(out, tuple):
            q, steps, seed_error = out
        else:
            q, steps, seed_error = out.q, out.iterations, shipped_seed_error()
        dq = float(np.abs(q[:, 7:] - reference.q[:, 7:]).max())
        spread = (float(np.median(seed_error)), float(seed_error.max()))
        rows.append((name, best / n * 1e6, float(steps.mean()), *spread, dq))
    print(f"machine: {cpu_name()}; {args.robot}, {args.strategy}, {n} samples; two leg networks trained in "
          f"{train_s:.1f} s ({args.steps} steps each)\n")  # fmt: skip
    print("| seed | us/sample | Newton steps (mean) | seed error median [rad] | max [rad] | dq vs shipped [rad] |")
    print("|---|---:|---:|---:|---:|---:|")
    for name, us, steps_mean, med, worst, dq in rows:
        print(f"| {name} | {us:.1f} | {steps_mean:.2f} | {med:.1e} | {worst:.1e} | {dq:.1e} |")


if __name__ == "__main__":
    main()
