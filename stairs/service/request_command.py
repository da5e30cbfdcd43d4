"""``stairs request``: one request to the service, its result and recording written."""

from __future__ import annotations

import argparse
import json

from stairs.exceptions import StairsError
from stairs.service.request_flags import request_data, section

__all__ = ["request_command"]


def request_command(args: argparse.Namespace) -> int:
    import zenoh

    from stairs.service.client import PlanClient
    from stairs.service.table import comparison_table
    from stairs.service.zenoh_config import client_topology

    json_path, rrd_path, arrow_path = args.json_path, args.rrd, args.arrow_path
    data = request_data(args)
    arrow_wanted = section(data, "outputs").get("format") == "arrow"
    if args.out is not None:
        json_path = json_path or args.out / "plan.json"
        rrd_path = rrd_path or args.out / "plan.rrd"
        if arrow_wanted:
            arrow_path = arrow_path or args.out / "plan.arrow"
    if rrd_path is not None:
        data["outputs"] = {**section(data, "outputs"), "recording": True}
    try:
        session = zenoh.open(client_topology(args.connect).config())
    except zenoh.ZError as err:
        raise StairsError("zenoh", f"cannot reach the service: {err}") from None
    try:
        with (
            session,
            PlanClient(session, prefix=args.prefix, timeout=args.timeout, discovery_timeout=args.wait) as client,
        ):
            answer = client.plan(data)
    except zenoh.ZError as err:
        raise StairsError("zenoh", f"the request failed in zenoh: {err}") from None
    if json_path is not None:
        json_path.parent.mkdir(parents=True, exist_ok=True)
        json_path.write_text(json.dumps(answer.result))
    if rrd_path is not None and answer.recording is not None:
        rrd_path.parent.mkdir(parents=True, exist_ok=True)
        rrd_path.write_bytes(answer.recording)
    if arrow_path is not None and answer.arrow is not None:
        arrow_path.parent.mkdir(parents=True, exist_ok=True)
        arrow_path.write_bytes(answer.arrow)
    if not args.quiet:
        print(comparison_table({name: p["metrics"] for name, p in answer.result["plans"].items()}))
        for warning in answer.result.get("warnings", []):
            print(f"warning: {warning}")
        print(f"answered by replica {answer.replica} (attempt {answer.attempts})")
        written = (
            ("json", json_path),
            ("recording", rrd_path if answer.recording is not None else None),
            ("arrow", arrow_path if answer.arrow is not None else None),
        )
        for label, target in written:
            if target is not None:
                print(f"wrote {label}: {target}")
    return 0
