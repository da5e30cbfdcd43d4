"""``stairs simulate``: plan (or re-plan a result's request), play each strategy in MuJoCo, report."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from stairs.exceptions import StairsError
from stairs.service.request_flags import add_request_flags, request_data

__all__ = ["EXIT_FELL", "add_simulate_flags", "simulate_command"]

EXIT_FELL = 5
"""``stairs simulate``'s exit status when the robot fell (or did not reach the bottom) in a strategy."""

_COLUMNS = (
    ("standing", "standing", "{}"), ("fall_time", "fall [s]", "{:.2f}"), ("base_error", "base err [m]", "{:.4f}"),
    ("base_error_end", "end err [m]", "{:.4f}"), ("tilt_error", "tilt [rad]", "{:.3f}"),
    ("foot_slip", "slip [m]", "{:.4f}"), ("saturation", "saturated", "{:.3f}"),
    ("force_error", "force err [x weight]", "{:.3f}"),
)  # fmt: skip


def add_simulate_flags(p: argparse.ArgumentParser) -> None:
    add_request_flags(p, outputs=False)
    p.add_argument(
        "--result", type=Path,
        help="a result JSON (stairs plan --json): its request is planned again (the planner is deterministic; a "
        "configuration the file holds must match) and simulated; --config's sections and the flags apply over it",
    )  # fmt: skip
    p.add_argument(
        "--planar", action="store_true", help="a real robot's root in x, z and pitch only (the paper robot's always is)"
    )
    p.add_argument("--box-feet", action="store_true", help="feet as their bounding boxes, the soles the planner draws")
    p.add_argument("--no-feed-forward", action="store_true", help="joint PD alone, without the plan's inverse dynamics")
    p.add_argument("--report", type=Path, help="write the report (JSON) here")
    p.add_argument("--plot", type=Path, help="write the planned and simulated root paths (PNG) here")


def simulate_command(args: argparse.Namespace) -> int:
    from stairs.planning.planner import plan
    from stairs.planning.request import load_json, parse_request
    from stairs.simulation.simulate_plan import simulate_plan
    from stairs.simulation.simulator import Simulator

    base, recorded = None, None
    if args.result is not None:
        try:
            document = load_json(args.result.read_text())
        except OSError as err:
            raise StairsError("result", f"cannot read {args.result}: {err.strerror or err}") from None
        except StairsError as err:
            raise StairsError("result", f"{args.result}: {err.reason}") from None
        if not isinstance(document, dict) or not isinstance(document.get("request"), dict):
            raise StairsError("result", f"{args.result} holds no request (write one with stairs plan --json)")
        base, recorded = document["request"], document.get("plans", {})
    request = parse_request(request_data(args, base))
    result = plan(request.to_config())
    for name in result.plans:  # the request's strategies (--strategy chooses)
        _check_recorded(recorded, name, result.plans[name].configuration)
    simulator = Simulator(planar=args.planar, feed_forward=not args.no_feed_forward, box_feet=args.box_feet)
    reports = {name: sp.simulation for name, sp in simulate_plan(result, simulator).plans.items()}
    if args.report is not None:
        verdicts = {n: r.as_dict() for n, r in reports.items()}
        document = {"robot": result.robot_name, "simulator": simulator.describe(), "strategies": verdicts}
        args.report.parent.mkdir(parents=True, exist_ok=True)
        args.report.write_text(json.dumps(document, indent=2) + "\n")
    if args.plot is not None:
        from stairs.service.simulation_plot import root_paths

        args.plot.parent.mkdir(parents=True, exist_ok=True)
        args.plot.write_bytes(root_paths(reports, result.robot_name))
    if not args.quiet:
        print(_table({n: r.as_dict() for n, r in reports.items()}))
        print(f"model: {next(iter(reports.values())).as_dict()['model']}, {simulator.describe()['feet']}")
    return 0 if all(r.standing for r in reports.values()) else EXIT_FELL


def _check_recorded(recorded: dict[str, Any] | None, name: str, configuration: Any) -> None:
    """Refuse a result whose recorded configuration is not what its request plans today."""
    import numpy as np

    if not recorded or name not in recorded or "configuration" not in recorded[name] or configuration is None:
        return
    saved = np.asarray(recorded[name]["configuration"], dtype=float)
    if saved.shape != configuration.shape or not np.allclose(saved, configuration, rtol=0.0, atol=1e-9):
        raise StairsError(
            "result", f"{name}: the file's configuration differs from what its request plans now (another version?)"
        )


def _table(rows: dict[str, dict[str, Any]]) -> str:
    from stairs.service.table import text_table

    header = ["strategy"] + [title for _, title, _ in _COLUMNS]
    cells = [
        [name] + ["-" if row[k] is None else fmt.format(row[k]) for k, _, fmt in _COLUMNS] for name, row in rows.items()
    ]
    return text_table(header, cells)
