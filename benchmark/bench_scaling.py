"""Cost per sample of the whole request as the plan grows: steps x sampling rate, side by side.

Run: .venv/bin/python benchmark/bench_scaling.py [--repeat 2]

The default request (paper robot, three strategies, every check, ``outputs.format`` arrow, no
recording) for 1, 3 and 10 steps at 250, 1000 and 2000 Hz (the schema's highest rate), planned
and rendered in-process after one warm-up run per stair count (which fits the swings once); the
best of ``--repeat`` runs. Prints the wall time, the samples over all strategies, the cost per
sample and its ratio to the smallest.
"""

from __future__ import annotations

import argparse
import time

from machine import cpu_name

from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.service.writers import ArrowWriter, JsonWriter, render

STEPS = (1, 3, 10)
RATES = (250, 1000, 2000)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    rows = []
    for steps in STEPS:
        for rate in RATES:
            request = parse_request({"stairs": {"steps": steps}, "rate_hz": rate, "outputs": {"format": "arrow"}})
            config = request.to_config()
            if rate == RATES[0]:
                plan(config)  # the swings of this stair count, fitted once per process
            best, samples = float("inf"), 0
            for _ in range(args.repeat):
                start = time.perf_counter()
                result = plan(config)
                render([JsonWriter(final=True), ArrowWriter()], request, result)
                best = min(best, time.perf_counter() - start)
                samples = sum(sp.t.size for sp in result.plans.values())
            rows.append((steps, rate, samples, best))
    print(f"machine: {cpu_name()}; default request, arrow, best of {args.repeat}")
    print("| steps | rate [Hz] | samples (3 strategies) | wall [ms] | per sample [us] | ratio to the least |")
    print("|---:|---:|---:|---:|---:|---:|")
    least = min(wall / n for *_, n, wall in rows)
    for steps, rate, n, wall in rows:
        print(f"| {steps} | {rate} | {n} | {wall * 1e3:.0f} | {wall / n * 1e6:.2f} | {wall / n / least:.2f} |")


if __name__ == "__main__":
    main()
