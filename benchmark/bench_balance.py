"""The multibody balance over a grid of stairs per robot: margins, outcome and time, side by side.

Run: .venv/bin/python benchmark/bench_balance.py [--robots paper_toe_foot talos_legs ...]
     [--rises 0.12 0.16 0.20] [--treads 0.25 0.30 0.35] [--strategy brachistochrone] [--t-lower 1.5]
     [--balance multibody] [--rate 1000]

For every robot and stair set (three steps, 1 kHz, the robot's default IK) it plans the one-mass
plan (``lipm``) and the balanced one (``--balance``; unset, the robot's default: ``multibody_3d``
for a 3-D robot, ``multibody`` for the paper's) and prints a markdown table: the multibody
ZMP margin of each (the least distance inside the support polygon, in m; 0.01 is asked), the
balance's QP steps and full evaluations, the wall time of each plan (after an untimed one that
warms the process's caches: swing fits, networks), the lift-off pitch planned where the robot's
own was refused and one of its ``foot.theta_b_alternatives`` planned (the landing pitch, where one
of its ``foot.theta_l_alternatives`` did), and for a refusal its
code, field and reason (which sample, which constraint). Nothing is asserted: the tests hold the
properties; this is the table docs/robots.md quotes. ``--t-lower`` plans every request with
``timing.t_lower`` [s] (the hip's height held until then, see docs/model.md).
"""

from __future__ import annotations

import argparse
import time

from machine import cpu_name

from stairs.exceptions import StairsError
from stairs.planning.balance import BALANCED_MODES
from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.robot.catalogue import PAPER_ROBOT


def _request(
    robot: str, rise: float, tread: float, strategy: str, balance: str | None, t_lower: float | None, rate_hz: float
) -> dict:
    request: dict = {"stairs": {"rise": rise, "tread": tread}, "strategies": [strategy], "rate_hz": rate_hz}
    if balance is not None:
        request["balance"] = balance
    if t_lower is not None:
        request["timing"] = {"t_lower": t_lower}
    if robot != PAPER_ROBOT:
        request["robot"] = {"name": robot}
    return request


def _run(request: dict) -> tuple[float, str, object]:
    """Wall time [s], outcome text, the strategy's plan or None."""
    start = time.perf_counter()
    try:
        config = parse_request(request).to_config()
        result = plan(config)
    except StairsError as err:
        code = getattr(err, "code", type(err).__name__)
        field = getattr(err, "field", "")
        return time.perf_counter() - start, f"refused: {code} on {field}: {err}", None
    outcome = "planned"
    if result.foot is not None and result.foot.theta_b != config.foot.theta_b:  # an alternative planned
        outcome = f"planned at theta_b {result.foot.theta_b:g} rad"
    if result.foot is not None and result.foot.theta_l != config.foot.theta_l:  # a landing alternative planned
        outcome = f"planned at theta_l {result.foot.theta_l:g} rad"
    return time.perf_counter() - start, outcome, next(iter(result.plans.values()))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", nargs="+", default=[PAPER_ROBOT, "talos_legs", "human", "g1"])
    parser.add_argument("--rises", nargs="+", type=float, default=[0.12, 0.16, 0.20])
    parser.add_argument("--treads", nargs="+", type=float, default=[0.25, 0.30, 0.35])
    parser.add_argument("--strategy", default="brachistochrone")
    parser.add_argument("--t-lower", type=float, default=None, help="timing.t_lower [s] of every request")
    parser.add_argument("--balance", choices=BALANCED_MODES, default=None, help="unset: each robot's default")
    parser.add_argument("--rate", type=float, default=1000.0, help="rate_hz of every request [Hz]")
    args = parser.parse_args()
    lowering = "" if args.t_lower is None else f", timing.t_lower {args.t_lower:g} s"
    mode = args.balance or "each robot's default balance"
    print(f"machine: {cpu_name()}; strategy {args.strategy}, three steps, {args.rate:g} Hz{lowering}, {mode}")
    print()
    print(
        "| robot | rise x tread [m] | lipm: multibody margin [m] | balanced: margin [m] | QP steps / full evaluations "
        "| time lipm / balanced [s] | outcome |"
    )
    print("|---|---|---|---|---|---|---|")
    for robot in args.robots:
        for rise in args.rises:
            for tread in args.treads:
                asked = (robot, rise, tread, args.strategy)
                _run(_request(*asked, "lipm", args.t_lower, args.rate))  # warm: swing fits, networks
                t_lipm, out_lipm, one = _run(_request(*asked, "lipm", args.t_lower, args.rate))
                t_mb, out_mb, balanced = _run(_request(*asked, args.balance, args.t_lower, args.rate))
                lipm_margin = f"{one.metrics.zmp_margin_multibody:.4f}" if one is not None else out_lipm[:60]
                if balanced is not None and balanced.balance is not None:
                    report = balanced.balance
                    margin, steps = f"{report.margin:.4f}", f"{report.iterations} / {report.evaluations}"
                else:
                    margin, steps = "-", "-"
                outcome = out_mb if balanced is None else out_mb.replace("planned", "balanced")
                print(
                    f"| {robot} | {rise:.2f} x {tread:.2f} | {lipm_margin} | {margin} | {steps} | "
                    f"{t_lipm:.2f} / {t_mb:.2f} | {outcome[:700]} |",
                    flush=True,
                )


if __name__ == "__main__":
    main()
