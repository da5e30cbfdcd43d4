"""``stairs health``: whether this host's replicas answer (the container health check)."""

from __future__ import annotations

import argparse
import json
import sys

__all__ = ["health_command"]


def health_command(args: argparse.Namespace) -> int:
    import zenoh

    from stairs.service.replica_record import ReplicaRecord
    from stairs.service.server import default_replica_id
    from stairs.service.zenoh_config import client_topology

    # Without --connect, every replica of this host is asked the way it was started (its
    # record: the same config file and endpoints); with --connect, any replica of this host
    # (or any at all with --any) reachable there.
    if args.connect:
        host = default_replica_id().rsplit("-", 1)[0]
        targets = [(client_topology(args.connect), f"{args.prefix}/replica/*/info", "" if args.any else f"{host}-")]
    else:
        records = [r for r in ReplicaRecord.live() if r.prefix == args.prefix]
        if not records:
            print(f"stairs: error: no replica with prefix {args.prefix} runs on this host", file=sys.stderr)
            return 1
        # Each record's key names its replica: only that one can answer.
        targets = [(r.client(), f"{r.prefix}/replica/{r.replica}/info", "") for r in records]
    healthy = 0
    for topology, key, id_prefix in targets:
        try:
            with zenoh.open(topology.config()) as session:
                for reply in session.get(key, timeout=args.timeout):
                    if reply.ok is None:
                        continue
                    replica = str(json.loads(reply.ok.payload.to_bytes()).get("replica", ""))
                    if replica.startswith(id_prefix):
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
