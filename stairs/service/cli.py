"""The ``stairs`` command line: plan a descent in-process and write JSON, recording, plots."""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from stairs.exceptions import StairsError

__all__ = ["EXIT_CODES", "exit_code", "main"]

EXIT_CODES = {
    0: "done",
    1: "stairs health: a replica did not answer",
    2: "usage or bad input: a malformed flag, request field or file (schema, not_json)",
    3: "a well-formed request that cannot be planned (infeasible, ik)",
    4: "the service failed the request: limits, overload, shutting_down, unavailable, internal, zenoh",
}
"""Exit status of the ``stairs`` command and what it means."""


def exit_code(error: StairsError) -> int:
    """The exit status for ``error``: 2 bad input, 3 infeasible, 4 the service or the network."""
    if error.field == "zenoh":
        return 4
    if error.code in ("infeasible", "ik"):
        return 3
    if error.code in ("schema", "not_json", "error") or error.field in ("config", "file", "workers", "queue", "mode"):
        return 2
    return 4


def _add_request_flags(p: argparse.ArgumentParser) -> None:
    from stairs.ik import SOLVERS
    from stairs.planning.hip import STRATEGIES
    from stairs.robot.catalogue import ROBOT_NAMES

    p.add_argument("--config", type=Path, help="request as a JSON file; flags below override it")
    p.add_argument(
        "--robot", help=f"robot: {', '.join(ROBOT_NAMES)} (default {ROBOT_NAMES[0]}; stairs robots describes them)"
    )
    p.add_argument("--rise", type=float, help="stair rise [m] (default 0.17)")
    p.add_argument("--tread", type=float, help="stair tread [m] (default 0.29)")
    p.add_argument("--steps", type=int, help="number of rises (default 3)")
    p.add_argument(
        "--strategy",
        action="append",
        dest="strategies",
        help=f"hip strategy: {', '.join(STRATEGIES)} (repeatable; default all)",
    )
    p.add_argument("--rate", type=float, dest="rate_hz", help="sampling rate [Hz] (default 1000)")
    p.add_argument("--ik", help=f"inverse-kinematics solver: {', '.join(SOLVERS)} (default analytic)")
    p.add_argument("--ik-seed", type=int, dest="ik_seed", help="seed of the neural IK solvers (default 0)")
    p.add_argument(
        "--theta-c0",
        dest="theta_c0",
        help="cycloid start parameter [rad] in [pi, 2 pi), or 'derive' to compute it from the stairs "
        "(default pi + 0.01, Table III)",
    )
    p.add_argument("--json", type=Path, dest="json_path", help="write the result JSON here")
    p.add_argument("--rrd", type=Path, help="write a rerun recording (.rrd) here")
    p.add_argument("--quiet", action="store_true", help="print nothing but errors")


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="stairs", description="Stair-descent trajectory planning for a toe-foot biped."
    )
    from importlib import metadata

    try:
        version = metadata.version("stairs-descent")
    except metadata.PackageNotFoundError:
        version = "0+unknown"
    parser.add_argument("--version", action="version", version=f"stairs {version}")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("plan", help="plan a descent in-process and print the comparison table")
    _add_request_flags(p)
    p.add_argument("--plots", type=Path, help="write the paper's figures (PNG) into this folder")
    p.add_argument("--out", type=Path, help="shorthand: plan.json, plan.rrd and plots/ in this folder")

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
    sub.add_parser("schema", help="print the JSON Schema of a request (stairs plan --config, the service)")
    v = sub.add_parser("view", help="open a recording in the rerun viewer of the installed rerun-sdk")
    v.add_argument("file", type=Path, help="a .rrd file written by stairs plan --rrd or stairs request --rrd")

    r = sub.add_parser("request", help="send a request to the service and write its result and recording")
    _add_request_flags(r)
    r.add_argument(
        "--connect",
        action="append",
        default=[],
        help="zenoh endpoint (default: the connect endpoints of $ZENOH_CONFIG, else tcp/127.0.0.1:7447)",
    )
    r.add_argument("--prefix", default="stairs", help="key-expression prefix (default stairs)")
    r.add_argument("--timeout", type=float, default=120.0, help="seconds to wait for the final reply")
    r.add_argument("--wait", type=float, default=30.0, help="seconds to wait for a replica to come up (default 30)")
    r.add_argument("--out", type=Path, help="shorthand: plan.json and plan.rrd in this folder")
    return parser


def _section(data: dict[str, Any], key: str) -> dict[str, Any]:
    """``data[key]`` to merge flags into; a non-object there is a schema error, not a crash."""
    value = data.get(key)
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise StairsError(key, f"must be a JSON object, got {type(value).__name__}")
    return dict(value)


def _request_data(args: argparse.Namespace) -> dict[str, Any]:
    data: dict[str, Any] = {}
    if args.config is not None:
        try:
            text = args.config.read_text()
        except OSError as err:
            raise StairsError("config", f"cannot read {args.config}: {err.strerror}") from None
        from stairs.planning.request import load_json

        try:
            data = load_json(text)
        except StairsError as err:
            raise StairsError("config", f"{args.config}: {err.reason}") from None
        if not isinstance(data, dict):
            raise StairsError("config", f"{args.config} must hold a JSON object")
    if args.robot is not None:
        data["robot"] = {**_section(data, "robot"), "name": args.robot}
    flags = {k: getattr(args, k) for k in ("rise", "tread", "steps") if getattr(args, k) is not None}
    if flags:
        data["stairs"] = {**_section(data, "stairs"), **flags}
    if args.theta_c0 is not None:
        foot = _section(data, "foot")
        if args.theta_c0 == "derive":
            foot["theta_c0"] = None
        else:
            try:
                foot["theta_c0"] = float(args.theta_c0)
            except ValueError:
                raise StairsError(
                    "foot.theta_c0", f"must be a number in rad or 'derive', got {args.theta_c0!r}"
                ) from None
        data["foot"] = foot
    for key in ("strategies", "rate_hz", "ik", "ik_seed"):
        value = getattr(args, key)
        if value is not None:
            data[key] = value
    return data


def _plan(args: argparse.Namespace) -> int:
    # Imported here so that `stairs --help` answers without loading Pinocchio and CasADi.
    from stairs.planning.planner import plan
    from stairs.planning.request import parse_request
    from stairs.planning.result import result_document
    from stairs.service.table import comparison_table

    json_path, rrd_path, plots_dir = args.json_path, args.rrd, args.plots
    if args.out is not None:
        json_path = json_path or args.out / "plan.json"
        rrd_path = rrd_path or args.out / "plan.rrd"
        plots_dir = plots_dir or args.out / "plots"
    request = parse_request(_request_data(args))
    result = plan(request.to_config())
    timing = dict(result.timing)
    # Everything is computed before anything is written: an error leaves no half output.
    recording = None
    if rrd_path is not None:
        from stairs.service.recording import build_recording

        start = time.perf_counter()
        recording = build_recording(result, request.id)
        timing["recording"] = time.perf_counter() - start
    if json_path is not None:
        start = time.perf_counter()
        document = json.dumps(result_document(request, result, timing))
        timing["json"] = time.perf_counter() - start
    staging = None
    if plots_dir is not None:
        import tempfile

        from stairs.service.plots import write_plots

        # Rendered aside first, moved in with the other files once all of them exist.
        staging = tempfile.TemporaryDirectory(prefix="stairs-plots-")
        write_plots(result, Path(staging.name))
    if staging is not None and plots_dir is not None:
        import shutil

        plots_dir.mkdir(parents=True, exist_ok=True)
        for png in sorted(Path(staging.name).iterdir()):
            shutil.move(str(png), plots_dir / png.name)
        staging.cleanup()
    if rrd_path is not None and recording is not None:
        rrd_path.parent.mkdir(parents=True, exist_ok=True)
        rrd_path.write_bytes(recording)
    if json_path is not None:
        json_path.parent.mkdir(parents=True, exist_ok=True)
        json_path.write_text(document)
    if not args.quiet:
        print(comparison_table({name: sp.metrics.as_dict() for name, sp in result.plans.items()}))
        for warning in result.warnings:
            print(f"warning: {warning}")
        stages = ", ".join(f"{k} {v * 1e3:.1f} ms" for k, v in timing.items())
        print(f"timing: {stages}")
        for label, target in (("json", json_path), ("recording", rrd_path), ("plots", plots_dir)):
            if target is not None:
                print(f"wrote {label}: {target}")
    return 0


def _serve(args: argparse.Namespace) -> int:
    import signal
    import threading

    import zenoh

    from stairs.service.limits import ServiceLimits
    from stairs.service.replica_record import ReplicaRecord
    from stairs.service.server import PlanningServer, default_replica_id
    from stairs.service.zenoh_config import serve_topology

    if args.workers < 1 or args.queue < 0:
        raise StairsError(
            "workers" if args.workers < 1 else "queue", "must be at least 1 worker and a queue of 0 or more"
        )
    try:
        topology = serve_topology(args.mode, args.listen, args.connect)
        config = topology.config()
    except ValueError as err:
        raise StairsError("mode", str(err)) from None
    except zenoh.ZError as err:
        raise StairsError("zenoh", f"bad zenoh configuration: {err}") from None
    server = PlanningServer(
        config,
        prefix=args.prefix,
        replica=args.replica or default_replica_id(),
        limits=ServiceLimits(workers=args.workers, queue=args.queue),
    )
    record = ReplicaRecord.of(server.replica, args.prefix, topology)
    stop = threading.Event()
    previous = {sig: signal.signal(sig, lambda *_: stop.set()) for sig in (signal.SIGINT, signal.SIGTERM)}

    def ready() -> None:
        try:
            record.write()  # what `stairs health` on this host asks
        except OSError as err:
            print(f"stairs serve: warning: cannot write {record.path} for stairs health: {err}", flush=True)
        print(f"stairs serve: replica {server.replica} ready ({topology.describe()}, prefix {args.prefix})", flush=True)

    try:
        server.run(stop, on_ready=ready)
    except zenoh.ZError as err:
        raise StairsError("zenoh", f"cannot serve on zenoh: {err}") from None
    finally:
        record.remove()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    print(f"stairs serve: replica {server.replica} stopped", flush=True)
    return 0


def _request(args: argparse.Namespace) -> int:
    import zenoh

    from stairs.service.client import PlanClient
    from stairs.service.table import comparison_table
    from stairs.service.zenoh_config import client_topology

    json_path, rrd_path = args.json_path, args.rrd
    if args.out is not None:
        json_path = json_path or args.out / "plan.json"
        rrd_path = rrd_path or args.out / "plan.rrd"
    data = _request_data(args)
    if rrd_path is not None:
        data["outputs"] = {**_section(data, "outputs"), "recording": True}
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
    if not args.quiet:
        print(comparison_table({name: p["metrics"] for name, p in answer.result["plans"].items()}))
        for warning in answer.result.get("warnings", []):
            print(f"warning: {warning}")
        print(f"answered by replica {answer.replica} (attempt {answer.attempts})")
        written = (("json", json_path), ("recording", rrd_path if answer.recording is not None else None))
        for label, target in written:
            if target is not None:
                print(f"wrote {label}: {target}")
    return 0


def _health(args: argparse.Namespace) -> int:
    import zenoh

    from stairs.service.replica_record import ReplicaRecord
    from stairs.service.server import default_replica_id
    from stairs.service.zenoh_config import client_topology

    # Without --connect, every replica of this host is asked the way it was started (its
    # record: the same config file and endpoints); with --connect, any replica of this host
    # (or any at all with --any) reachable there.
    if args.connect:
        host = default_replica_id().rsplit("-", 1)[0]
        targets = [(client_topology(args.connect), f"{args.prefix}/replica/*/info", None if args.any else f"{host}-")]
    else:
        records = [r for r in ReplicaRecord.live() if r.prefix == args.prefix]
        if not records:
            print(f"stairs: error: no replica with prefix {args.prefix} runs on this host", file=sys.stderr)
            return 1
        targets = [(r.client(), f"{r.prefix}/replica/{r.replica}/info", r.replica) for r in records]
    healthy = 0
    for topology, key, wanted in targets:
        try:
            with zenoh.open(topology.config()) as session:
                for reply in session.get(key, timeout=args.timeout):
                    if reply.ok is None:
                        continue
                    replica = str(json.loads(reply.ok.payload.to_bytes()).get("replica", ""))
                    if wanted is None or replica == wanted or (wanted.endswith("-") and replica.startswith(wanted)):
                        print(f"healthy: replica {replica}")
                        healthy += 1
                        break
        except zenoh.ZError as err:
            print(f"stairs: error: cannot reach {', '.join(topology.connect)}: {err}", file=sys.stderr)
            continue
    if healthy == len(targets):
        return 0
    print(f"stairs: error: {len(targets) - healthy} of {len(targets)} replicas did not answer {key}", file=sys.stderr)
    return 1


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
            return _plan(args)
        if args.command == "serve":
            return _serve(args)
        if args.command == "request":
            return _request(args)
        if args.command == "view":
            return _view(args)
        if args.command == "health":
            return _health(args)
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
