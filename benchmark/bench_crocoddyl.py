"""TALOS on the default stairs beside the Crocoddyl peer: time and margins in one run.

Run: .venv/bin/python benchmark/bench_crocoddyl.py [--peer-python /tmp/croc/bin/python] [--rate 1000]

Ours: the plan balanced in 3-D (``multibody_3d``, TALOS's default, one strategy), the sagittal
one (``multibody``) and the one-mass one (``lipm``) of ``talos_legs`` on 3 steps of 0.17 x 0.29
m, each timed after an untimed one that warms the process; for each its outcome, the multibody
ZMP margin in the sagittal plane and in 3-D (the 3-D checks': the least distance of the ZMP
inside the touching points' hull), the least swing clearance (coal, the
whole foot) and how far a standing sole sinks (0 by construction: the soles are set on the
treads). The peer: benchmark/peer_crocoddyl.py in its own venv (crocoddyl 3.2.0 with pin
3.9.0; its docstring says how to make it), run with ``--peer-python``, the best of three
solves, measured the same way from its solution. A peer left out is said so. Nothing is
asserted: this is the table docs/robots.md quotes.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

from machine import cpu_name

from stairs.exceptions import StairsError
from stairs.planning.planner import plan
from stairs.planning.request import parse_request


def _ours(balance: str, strategy: str, rate: float) -> dict:
    request = {"robot": {"name": "talos_legs"}, "strategies": [strategy], "balance": balance, "rate_hz": rate}
    config = parse_request(request).to_config()
    for timed in (False, True):
        start = time.perf_counter()
        try:
            planned = plan(config).plans[strategy]
            metrics, physics = planned.metrics, planned.physics
            outcome = "planned"
        except StairsError as err:
            metrics, outcome = None, f"{err.code} on {err.field}: {err.reason}"
        seconds = time.perf_counter() - start
        if timed:
            break
    row = {"who": f"stairs `{balance}` ({strategy}, {rate:g} Hz)", "seconds": seconds, "outcome": outcome}
    if metrics is not None:
        row |= {
            "zmp_margin_m": metrics.zmp_margin_multibody,
            "swing_clearance_m": metrics.min_foot_clearance,
            "deepest_sink_m": 0.0,
        }
        if physics is not None:
            row["zmp_margin_3d_m"] = physics.as_dict()["support_3d"]["min_margin"]
    return row


def _peer(python: str | None) -> dict:
    if python is None:
        return {"who": "Crocoddyl FDDP", "outcome": "not run (no --peer-python)"}
    script = Path(__file__).with_name("peer_crocoddyl.py")
    try:
        done = subprocess.run([python, str(script)], capture_output=True, text=True, timeout=900, check=False)
    except (OSError, subprocess.TimeoutExpired) as err:
        return {"who": "Crocoddyl FDDP", "outcome": f"failed: {err}"}
    if done.returncode != 0:
        last = done.stderr.strip().splitlines()[-1] if done.stderr.strip() else f"exit status {done.returncode}"
        return {"who": "Crocoddyl FDDP", "outcome": f"failed: {last}"}
    found = json.loads(done.stdout.strip().splitlines()[-1])
    versions = found["versions"]
    who = f"Crocoddyl {versions['crocoddyl']} FDDP (pin {versions['pinocchio']}, {found['knots']} knots)"
    outcome = f"{'converged' if found['converged'] else 'not converged'} in {found['iterations']} iterations"
    return {"who": who, "outcome": outcome, **{k: found[k] for k in ("seconds", "zmp_margin_m", "swing_clearance_m",
                                                                       "deepest_sink_m")}}  # fmt: skip


def _cell(row: dict, key: str, scale: float, form: str) -> str:
    return form.format(row[key] * scale) if key in row else "-"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--peer-python", help="the python of the peer's venv (peer_crocoddyl.py's docstring)")
    parser.add_argument("--rate", type=float, default=1000.0, help="our sampling rate [Hz]")
    parser.add_argument("--strategy", default="circular")
    args = parser.parse_args()
    modes = ("multibody_3d", "multibody", "lipm")
    rows = [_ours(mode, args.strategy, args.rate) for mode in modes] + [_peer(args.peer_python)]
    print(f"TALOS legs, 3 steps of 0.17 x 0.29 m; {cpu_name()}; python {sys.version.split()[0]}\n")
    print("| planner | time [s] | multibody ZMP margin [mm] | 3-D ZMP margin [mm] | least swing clearance [mm] "
          "| deepest sink [mm] | outcome |")  # fmt: skip
    print("|---|---|---|---|---|---|---|")
    for row in rows:
        cells = [
            row["who"], _cell(row, "seconds", 1.0, "{:.2f}"), _cell(row, "zmp_margin_m", 1e3, "{:.1f}"),
            _cell(row, "zmp_margin_3d_m", 1e3, "{:.1f}"), _cell(row, "swing_clearance_m", 1e3, "{:.1f}"),
            _cell(row, "deepest_sink_m", 1e3, "{:.1f}"), row["outcome"],
        ]  # fmt: skip
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
