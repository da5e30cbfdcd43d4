"""A fresh process's `stairs plan` of the defaults, cold and after `stairs warm`, side by side.

Run: .venv/bin/python benchmark/bench_cold_start.py [--repeat 5] [--baseline DIR]

Each run is a new process (`stairs plan --json FILE --quiet`: the default request, all three
strategies, 1 kHz, no recording or plots) timed from its start to its exit. "cold" starts from
an empty cache (`$STAIRS_CACHE_DIR`): it trains the default IK network and fits the swings;
"warm" runs after `stairs warm` filled it. Beside them: the interpreter importing the planner,
and importing torch (what a plan from a cached network no longer does). ``--baseline DIR`` runs
the same on another checkout of the project (e.g. ``git worktree add DIR 910b99e``) with this
environment's packages, side by side.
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


def _measure(source: Path | None, repeat: int, folder: Path) -> dict[str, list[float]]:
    """The runs for the installed project, or for the tree at ``source`` put first on the path."""
    rows: dict[str, list[float]] = {"cold": [], "warm": [], "import the planner": [], "import torch": []}
    cli = [sys.executable, "-m", "stairs.service.cli"] if source is not None else [STAIRS]
    base = {**os.environ, "CI": "1"}
    if source is not None:
        base["PYTHONPATH"] = str(source)
    out = str(folder / "plan.json")
    for k in range(repeat):
        env = {**base, "STAIRS_CACHE_DIR": str(folder / f"cache{k}")}
        plan = [*cli, "plan", "--json", out, "--quiet"]
        rows["cold"].append(_timed(plan, env))
        # The cold run filled the cache; a new one is what `stairs warm` leaves.
        env["STAIRS_CACHE_DIR"] = str(folder / f"warmed{k}")
        subprocess.run([*cli, "warm"], check=True, env=env, stdout=subprocess.DEVNULL)
        rows["warm"].append(_timed(plan, env))
        rows["import the planner"].append(_timed([sys.executable, "-c", "import stairs.planning.planner"], env))
        rows["import torch"].append(_timed([sys.executable, "-c", "import torch"], env))
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--baseline", type=Path, help="another checkout of the project, measured beside this one")
    parser.add_argument("--json", type=Path, help="write the figures here too")
    args = parser.parse_args()
    results = {}
    with tempfile.TemporaryDirectory() as folder:
        for label, source in (("this tree", None), ("baseline", args.baseline)):
            if label == "baseline" and source is None:
                continue
            work = Path(folder) / label.replace(" ", "-")
            work.mkdir()
            results[label] = _measure(source, args.repeat, work)
    print(f"machine: {cpu_name()}; {args.repeat} fresh processes each")
    labels = list(results)
    print("| run | " + " | ".join(f"{k}: median [s] | {k}: best [s]" for k in labels) + " |")
    print("|---|" + "---:|---:|" * len(labels))
    for name in results[labels[0]]:
        cells = " | ".join(f"{statistics.median(r[name]):.2f} | {min(r[name]):.2f}" for r in results.values())
        print(f"| {name} | {cells} |")
    if args.json:
        args.json.write_text(json.dumps({"machine": cpu_name(), "seconds": results}, indent=1))


if __name__ == "__main__":
    main()
