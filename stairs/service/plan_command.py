"""``stairs plan``: plan in-process, render the outputs asked for, write them, print the table."""

from __future__ import annotations

import argparse
from pathlib import Path

from stairs.service.request_flags import request_data

__all__ = ["plan_command"]


def plan_command(args: argparse.Namespace) -> int:
    # Imported here so that `stairs --help` answers without loading Pinocchio and CasADi.
    from stairs.planning.planner import plan
    from stairs.planning.request import parse_request
    from stairs.service.table import BALANCE_LABELS, comparison_table
    from stairs.service.writers import WRITERS, render

    request = parse_request(request_data(args))
    targets: dict[str, Path] = {}
    arrow = args.arrow_path if request.outputs.format == "arrow" else None
    given = (("json", args.json_path), ("arrow", arrow), ("recording", args.rrd), ("plots", args.plots))
    for name, path in given:
        if path is not None:
            targets[name] = path
        elif args.out is not None and (name != "arrow" or request.outputs.format == "arrow"):
            targets[name] = args.out / WRITERS[name].default_path
    config = request.to_config()
    result = plan(config)
    if request.outputs.simulation:
        from stairs.simulation.simulate_plan import simulate_plan

        result = simulate_plan(result)
    # Everything is rendered before anything is written: an error leaves no half output.
    outputs, timing = render([WRITERS[name]() for name in targets], request, result)
    for name, target in targets.items():
        for relative, data in outputs[name].items():
            path = target / relative if relative else target
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
    if not args.quiet:
        print(f"{config.robot.name}, balance {config.balance}: {BALANCE_LABELS[str(config.balance)]}")
        print(comparison_table({name: sp.metrics.as_dict() for name, sp in result.plans.items()}))
        for warning in result.warnings:
            print(f"warning: {warning}")
        stages = ", ".join(f"{k} {v * 1e3:.1f} ms" for k, v in timing.items())
        print(f"timing: {stages}")
        for name, target in targets.items():
            print(f"wrote {name}: {target}")
    return 0
