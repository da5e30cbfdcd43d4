"""The 3-D checks and the MuJoCo simulation, side by side, on the default plans.

Run: .venv/bin/python benchmark/bench_simulate.py [--repeat 3]

Per robot (the paper robot's balanced plan, TALOS's default), one strategy (brachistochrone),
1 kHz: the planner's 3-D checks (`PhysicsReport.of`, at its 100 Hz), the full dynamics at 200 Hz
(`PlanDynamics.of`, what the controller's feed-forward uses) and `Simulator.run` (the model
built, the feed-forward, 0.5 ms steps to the end or the fall), each the best and the median of
``--repeat`` runs in this process, with the motion's length beside them.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

from machine import cpu_name

from stairs.planning.contact_forces import FRICTION
from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.simulation.physics_report import PhysicsReport
from stairs.simulation.plan_dynamics import PlanDynamics
from stairs.simulation.simulator import Simulator


def _time(run: Callable[[], object], repeat: int) -> tuple[float, float]:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return min(times), statistics.median(times)


def _row(label: str, request: dict[str, object], repeat: int) -> str:
    result = plan(parse_request({**request, "strategies": ["brachistochrone"]}).to_config())
    sp = result.plans["brachistochrone"]
    if sp.configuration is None:
        raise SystemExit(f"{label}: no configuration")
    q, t, robot, contact, stairs = sp.configuration, sp.t, result.robot, result.feet.contact, result.stairs
    checks = _time(lambda: PhysicsReport.of(robot, q, t, contact, stairs), repeat)
    dynamics = _time(lambda: PlanDynamics.of(robot, q, t, contact, stairs, FRICTION), repeat)
    reports = []
    simulation = _time(lambda: reports.append(Simulator().run(result, "brachistochrone")), repeat)
    played = reports[-1].t[-1] - t[0]
    end = "to the end" if reports[-1].standing else f"fell at {played:.2f} s"
    return (
        f"| {label} | {t[-1] - t[0]:.1f} | {t.size} | {checks[0]:.2f} ({checks[1]:.2f}) "
        f"| {dynamics[0]:.2f} ({dynamics[1]:.2f}) | {simulation[0]:.2f} ({simulation[1]:.2f}) "
        f"| {played / simulation[1]:.1f} ({end}) |"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    print(f"machine: {cpu_name()}")
    print(
        "| plan | motion [s] | samples | 3-D checks, 100 Hz [s] | dynamics, 200 Hz [s] | simulation [s] "
        "| simulated s per s |"
    )
    print("|---|---|---|---|---|---|---|")
    print(_row("paper robot (multibody)", {"balance": "multibody"}, args.repeat))
    print(_row("talos_legs (default)", {"robot": {"name": "talos_legs"}}, args.repeat))
    print("best (median) of", args.repeat)


if __name__ == "__main__":
    main()
