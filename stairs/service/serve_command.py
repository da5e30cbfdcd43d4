"""``stairs serve``: one replica of the planning service on zenoh, until SIGINT or SIGTERM."""

from __future__ import annotations

import argparse

from stairs.exceptions import StairsError

__all__ = ["serve_command"]


def serve_command(args: argparse.Namespace) -> int:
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
    if not args.recent_s >= 0.0 or args.recent_s == float("inf"):
        raise StairsError(
            "recent-s", f"must be a finite number of seconds >= 0 (0 keeps no answer), got {args.recent_s}"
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
        limits=ServiceLimits(workers=args.workers, queue=args.queue, recent_s=args.recent_s),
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
