"""A fresh process's `stairs plan` of the defaults, cold and after `stairs warm`, side by side.

Run: .venv/bin/python benchmark/bench_cold_start.py [--repeat 5]

Each run is a new process (`stairs plan --json FILE --quiet`: the default request, all three
strategies, 1 kHz, no recording or plots) timed from its start to its exit. "cold" starts from
an empty cache (`$STAIRS_CACHE_DIR`): it trains the default IK network and fits the swings;
"warm" runs after `stairs warm` filled it. Beside them: the interpreter importing the planner,
and importing torch (what a plan from a cached network no longer does).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from machine import cpu_name

STAIRS = str(Path(sys.executable).with_name("stairs"))


def _timed(command: list[str], env: dict[str, str]) -> float:
    start = time.perf_counter()
    subprocess.run(command, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--json", type=Path, help="write the figures here too")
    args = parser.parse_args()
    rows: dict[str, list[float]] = {"cold": [], "warm": [], "import the planner": [], "import torch": []}
    with tempfile.TemporaryDirectory() as folder:
        out = str(Path(folder) / "plan.json")
        for k in range(args.repeat):
            env = {**os.environ, "CI": "1", "STAIRS_CACHE_DIR": str(Path(folder) / f"cache{k}")}
            plan = [STAIRS, "plan", "--json", out, "--quiet"]
            rows["cold"].append(_timed(plan, env))
            # The cold run filled the cache; a new one is what `stairs warm` leaves.
            env["STAIRS_CACHE_DIR"] = str(Path(folder) / f"warmed{k}")
            subprocess.run([STAIRS, "warm"], check=True, env=env, stdout=subprocess.DEVNULL)
            rows["warm"].append(_timed(plan, env))
            rows["import the planner"].append(_timed([sys.executable, "-c", "import stairs.planning.planner"], env))
            rows["import torch"].append(_timed([sys.executable, "-c", "import torch"], env))
    print(f"machine: {cpu_name()}; {args.repeat} fresh processes each")
    print("| run | median [s] | best [s] |\n|---|---:|---:|")
    for name, times in rows.items():
        print(f"| {name} | {statistics.median(times):.2f} | {min(times):.2f} |")
    if args.json:
        args.json.write_text(json.dumps({"machine": cpu_name(), "seconds": rows}, indent=1))


if __name__ == "__main__":
    main()
