"""How to reach a running replica from its own host: what ``stairs health`` asks by default."""

from __future__ import annotations

import json
import os
import re
from dataclasses import asdict, dataclass
from pathlib import Path

from stairs.service.zenoh_config import Topology

__all__ = ["ReplicaRecord", "run_dir"]


def run_dir() -> Path:
    """Where replicas leave their records: ``$STAIRS_RUN_DIR``, else ``$XDG_RUNTIME_DIR/stairs``,
    else ``/tmp/stairs-<uid>``."""
    if os.environ.get("STAIRS_RUN_DIR"):
        return Path(os.environ["STAIRS_RUN_DIR"])
    if os.environ.get("XDG_RUNTIME_DIR"):
        return Path(os.environ["XDG_RUNTIME_DIR"]) / "stairs"
    return Path(f"/tmp/stairs-{os.getuid()}")


def _local(endpoint: str) -> str:
    """A listen endpoint as a local client dials it: the wildcard address becomes loopback."""
    protocol, _, address = endpoint.partition("/")
    host, _, port = address.rpartition(":")
    wildcard = {"0.0.0.0": "127.0.0.1", "[::]": "[::1]"}
    if host in wildcard:
        # A TLS certificate names a host, not an address: loopback is "localhost" there.
        host = "localhost" if protocol in ("tls", "quic") else wildcard[host]
    return f"{protocol}/{host}:{port}"


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process: it runs
        return True
    return True


@dataclass(frozen=True)
class ReplicaRecord:
    """A replica's id, prefix and process, and the client topology that reaches it.

    Written when the replica is ready, removed when it stops; ``stairs health`` reads the
    records of this host's live replicas and asks each the way it was started (same config
    file, so the same TLS identity; the router it joined, or its own listen endpoints).

    Attributes:
        replica: the replica's id. prefix: its key-expression prefix. pid: its process.
        connect: endpoints a local client dials. config_file: the zenoh file it read, or None.
    """

    replica: str
    prefix: str
    pid: int
    connect: tuple[str, ...]
    config_file: str | None

    @classmethod
    def of(cls, replica: str, prefix: str, topology: Topology) -> ReplicaRecord:
        connect = topology.connect or tuple(_local(e) for e in topology.listen)
        return cls(replica, prefix, os.getpid(), connect, topology.config_file)

    def client(self) -> Topology:
        return Topology("client", (), self.connect, "flags", self.config_file)

    @property
    def path(self) -> Path:
        return run_dir() / f"{re.sub(r'[^A-Za-z0-9_-]', '-', self.prefix)}.{self.replica}.json"

    def write(self) -> Path:
        path = self.path
        path.parent.mkdir(mode=0o700, parents=True, exist_ok=True)
        temporary = path.with_suffix(".tmp")
        temporary.write_text(json.dumps(asdict(self)))
        temporary.replace(path)
        return path

    def remove(self) -> None:
        self.path.unlink(missing_ok=True)

    @classmethod
    def live(cls) -> list[ReplicaRecord]:
        """The records of replicas whose process still runs, sorted by id (stale ones are skipped)."""
        found = []
        for path in sorted(run_dir().glob("*.json")):
            try:
                data = json.loads(path.read_text())
                record = cls(data["replica"], data["prefix"], int(data["pid"]), tuple(data["connect"]),
                             data["config_file"])  # fmt: skip
            except (OSError, ValueError, KeyError, TypeError):
                continue
            if _running(record.pid):
                found.append(record)
        return sorted(found, key=lambda r: r.replica)
