"""The ``stairs`` command line: plan a descent in-process and write JSON, recording, plots."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from stairs.exceptions import StairsError
from stairs.service.request_flags import add_request_flags

__all__ = ["EXIT_CODES", "exit_code", "main"]

EXIT_CODES = {
    0: "done",
    1: "stairs health: a replica did not answer",
    2: "usage or bad input: a malformed flag, request field or file (schema, not_json)",
    3: "a well-formed request that cannot be planned (infeasible, ik)",
    4: "the service failed the request: limits, overload, shutting_down, unavailable, internal, zenoh",
    5: "stairs simulate: the robot fell, or stopped short of the bottom, in a strategy",
}
"""Exit status of the ``stairs`` command and what it means."""


def exit_code(error: StairsError) -> int:
    """The exit status for ``error``: 2 bad input, 3 infeasible, 4 the service or the network."""
    if error.field == "zenoh":
        return 4
    if error.code in ("infeasible", "ik"):
        return 3
    usage = ("config", "file", "workers", "queue", "recent-s", "mode", "result")  # the command line's own fields
    if error.code in ("schema", "not_json", "error") or error.field in usage:
        return 2
    return 4


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="stairs", description="Stair-descent trajectory planning for a toe-foot biped."
    )
    from stairs import __version__

    parser.add_argument("--version", action="version", version=f"stairs {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("plan", help="plan a descent in-process and print the comparison table")
    add_request_flags(p)
    p.add_argument("--plots", type=Path, help="write the paper's figures (PNG) into this folder")
    p.add_argument(
        "--out",
        type=Path,
        help="shorthand: plan.json, plan.rrd, plots/ (and plan.arrow with --format arrow) in this folder",
    )

    s = sub.add_parser("serve", help="run a planning service replica on zenoh until SIGINT or SIGTERM")
    s.add_argument("--listen", action="append", default=[], help="zenoh endpoint to listen on (repeatable)")
    s.add_argument("--connect", action="append", default=[], help="zenoh endpoint to connect to (repeatable)")
    s.add_argument(
        "--mode",
        choices=("router", "peer", "client"),
        help="zenoh mode (default: router with --listen or no endpoint, client with --connect, peer with both)",
    )
    s.add_argument("--prefix", default="stairs", help="key-expression prefix (default stairs)")
    s.add_argument("--replica", help="replica id (default <host>-<pid>)")
    s.add_argument("--workers", type=int, default=2, help="planning processes (default 2)")
    s.add_argument("--queue", type=int, default=8, help="requests queued beyond the workers (default 8)")
    s.add_argument(
        "--recent-s", type=float, default=30.0,
        help="seconds an answer is kept for the same request asked again (default 30; 0 keeps none)",
    )  # fmt: skip

    h = sub.add_parser("health", help="exit 0 if a replica on this host answers <prefix>/info (container health check)")
    h.add_argument(
        "--connect",
        action="append",
        default=[],
        help="zenoh endpoint (default: ask each replica of this host the way it was started)",
    )
    h.add_argument("--prefix", default="stairs", help="key-expression prefix (default stairs)")
    h.add_argument("--any", action="store_true", help="with --connect: accept a replica on any host")
    h.add_argument("--timeout", type=float, default=5.0, help="seconds to wait for the answer")

    sub.add_parser("robots", help="list the robots and their derived sagittal geometry")
    w = sub.add_parser(
        "warm", help="train the default IK network and fit the default swings ahead of the first plan (images, demo)"
    )
    w.add_argument("--ik-seed", type=int, default=0, dest="ik_seed", help="seed of the network (default 0)")
    w.add_argument(
        "--robot",
        action="append",
        default=[],
        dest="robots",
        help="also train this real robot's whole-body IK seed networks (repeatable)",
    )
    sub.add_parser("schema", help="print the JSON Schema of a request (stairs plan --config, the service)")
    v = sub.add_parser("view", help="open a recording in the rerun viewer of the installed rerun-sdk")
    v.add_argument("file", type=Path, help="a .rrd file written by stairs plan --rrd or stairs request --rrd")

    m = sub.add_parser(
        "simulate", help="plan (or take a result's request), play each strategy in MuJoCo and report whether it stands"
    )
    from stairs.service.simulate_command import add_simulate_flags

    add_simulate_flags(m)

    r = sub.add_parser("request", help="send a request to the service and write its result and recording")
    add_request_flags(r)
    r.add_argument(
        "--connect",
        action="append",
        default=[],
        help="zenoh endpoint (default: the connect endpoints of $ZENOH_CONFIG, else tcp/127.0.0.1:7447)",
    )
    r.add_argument("--prefix", default="stairs", help="key-expression prefix (default stairs)")
    r.add_argument("--timeout", type=float, default=120.0, help="seconds to wait for the final reply")
    r.add_argument("--wait", type=float, default=30.0, help="seconds to wait for a replica to come up (default 30)")
    r.add_argument(
        "--out", type=Path, help="shorthand: plan.json and plan.rrd (and plan.arrow with --format arrow) in this folder"
    )
    return parser


def viewer_command(path: Path) -> list[str]:
    """The rerun viewer that ships with the installed rerun-sdk, opening ``path``.

    The viewer must be the same version as the SDK that wrote the file (0.41 here); the one
    beside this interpreter is, a ``rerun`` elsewhere on PATH may not be.
    """
    if not path.is_file():
        raise StairsError("file", f"{path} does not exist or is not a file")
    beside = Path(sys.executable).with_name("rerun")
    return [str(beside) if beside.exists() else "rerun", str(path)]


def _view(args: argparse.Namespace) -> int:
    import subprocess

    return subprocess.call(viewer_command(args.file))


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``stairs`` console script; returns the exit status."""
    args = _parser().parse_args(argv)
    try:
        if args.command == "plan":
            from stairs.service.plan_command import plan_command

            return plan_command(args)
        if args.command == "serve":
            from stairs.service.serve_command import serve_command

            return serve_command(args)
        if args.command == "request":
            from stairs.service.request_command import request_command

            return request_command(args)
        if args.command == "simulate":
            from stairs.service.simulate_command import simulate_command

            return simulate_command(args)
        if args.command == "view":
            return _view(args)
        if args.command == "health":
            from stairs.service.health_command import health_command

            return health_command(args)
        if args.command == "warm":
            from stairs.service.warm_command import warm_command

            return warm_command(args)
        if args.command == "robots":
            from stairs.service.robot_table import robot_table

            print(robot_table())
            return 0
        if args.command == "schema":
            from stairs.planning.request import PlanRequest

            print(json.dumps(PlanRequest.model_json_schema(), indent=2))
            return 0
    except StairsError as err:
        print(f"stairs: error: {err}", file=sys.stderr)
        return exit_code(err)
    except OSError as err:
        print(f"stairs: error: {err}", file=sys.stderr)
        return 2
    return 2


if __name__ == "__main__":
    sys.exit(main())
