"""Helpers for tests against real zenoh on 127.0.0.1: free ports, replicas, readiness."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import zenoh

from stairs.service.zenoh_config import session_config

STAIRS = str(Path(sys.executable).with_name("stairs"))


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def cpu_seconds(pid: int) -> float:
    """[s] CPU time used so far by process ``pid`` and its live descendants (spawned workers), from
    /proc; 0 for a process that is gone."""
    total, todo = 0.0, [pid]
    tick = os.sysconf("SC_CLK_TCK")
    while todo:
        p = todo.pop()
        try:
            fields = Path(f"/proc/{p}/stat").read_text().rsplit(")", 1)[1].split()
            total += (int(fields[11]) + int(fields[12])) / tick  # utime, stime
            for task in Path(f"/proc/{p}/task").iterdir():
                todo += [int(c) for c in (task / "children").read_text().split()]
        except (OSError, IndexError, ValueError):
            continue  # ended meanwhile
    return total


def patient(seconds: float) -> float:
    """``seconds`` stretched by how busy the machine is: a wait that holds on an idle machine,
    times the run queue per core (1-minute load average) when that is over 1."""
    return seconds * max(1.0, os.getloadavg()[0] / (os.cpu_count() or 1))


class Replica:
    """A `stairs serve` process; :meth:`wait_ready` blocks on its ready line."""

    def __init__(self, args: list[str], env: dict[str, str] | None = None) -> None:
        self.process = subprocess.Popen(
            [STAIRS, "serve", *args],
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            env={**os.environ, "CI": "1", **(env or {})},
        )
        self.lines: list[str] = []
        self._ready = threading.Event()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        assert self.process.stdout is not None
        for line in self.process.stdout:
            self.lines.append(line)
            if " ready (" in line:
                self._ready.set()

    def wait_ready(self, stall: float = 60.0, cap: float = 900.0) -> None:
        """Block until the ready line, for as long as the replica is alive and working.

        A fixed timeout failed on a machine at load 8 (90 s not enough to import torch and
        start): this waits on the line itself, fails at once if the process ends, and gives up
        only when the replica and its workers have used no CPU for ``stall`` seconds (stuck,
        not slow) or after ``cap`` seconds in all.
        """
        start = last_progress = time.monotonic()
        used = cpu_seconds(self.process.pid)
        while not self._ready.wait(0.5):
            now = time.monotonic()
            if self.process.poll() is not None:
                self._reader.join(5.0)
                raise TimeoutError(f"replica exited ({self.process.returncode}) before ready: {''.join(self.lines)}")
            spent = cpu_seconds(self.process.pid)
            if spent > used:
                used, last_progress = spent, now
            if now - last_progress > stall or now - start > cap:
                self.stop()
                raise TimeoutError(
                    f"replica not ready after {now - start:.0f} s ({used:.1f} s of CPU, none in the last "
                    f"{now - last_progress:.0f} s): {''.join(self.lines)}"
                )

    def wait(self, timeout: float) -> int:
        """The exit status, once the process has ended and every line it wrote is in ``lines``."""
        code = self.process.wait(timeout)
        self._reader.join(timeout)  # it ends at the pipe's end, after the last line
        return code

    def stop(self) -> int:
        if self.process.poll() is None:
            self.process.terminate()
        try:
            return self.process.wait(timeout=60)
        except subprocess.TimeoutExpired:
            self.process.kill()
            return self.process.wait(timeout=10)


@contextmanager
def replica(*args: str, env: dict[str, str] | None = None) -> Iterator[Replica]:
    r = Replica(list(args), env)
    try:
        r.wait_ready()
        yield r
    finally:
        r.stop()


@contextmanager
def client_session(port: int) -> Iterator[zenoh.Session]:
    with zenoh.open(session_config(mode="client", connect=[f"tcp/127.0.0.1:{port}"])) as session:
        yield session


@contextmanager
def router_session(port: int) -> Iterator[zenoh.Session]:
    with zenoh.open(session_config(mode="router", listen=[f"tcp/127.0.0.1:{port}"])) as session:
        yield session


def wait_for_replicas(session: zenoh.Session, count: int, prefix: str = "stairs", timeout: float = 30.0) -> list[str]:
    """Block until ``count`` liveliness tokens are up (a subscriber with history, no polling),
    for ``timeout`` seconds stretched by the machine's load (:func:`patient`)."""
    timeout = patient(timeout)
    seen: set[str] = set()
    done = threading.Event()

    def on_token(sample: zenoh.Sample) -> None:
        if sample.kind == zenoh.SampleKind.PUT:
            seen.add(str(sample.key_expr).rsplit("/", 1)[-1])
            if len(seen) >= count:
                done.set()

    sub = session.liveliness().declare_subscriber(f"{prefix}/alive/*", on_token, history=True)
    try:
        if not done.wait(timeout):
            raise TimeoutError(f"only replicas {sorted(seen)} after {timeout} s, wanted {count}")
    finally:
        sub.undeclare()
    return sorted(seen)


SLOW = {"stairs": {"steps": 1}, "rate_hz": 50, "strategies": ["circular"], "ik": "neural-paper", "balance": "lipm"}
"""A request that plans for seconds every time: the paper's per-instant networks, trained one
after another for its 426 samples and never cached (3.9 s measured, 2026-12-16; the one-mass
plan, so that no balance runs them again and again): one a test can
act on while it is planned, where the default plan (1-2 s) may be answered first. (The batched
``neural`` networks at 500 Hz were used before: once cached on disk they plan in 0.7 s, and a
test that needed seconds failed.)"""


def ask(session: zenoh.Session, key: str, payload: object, timeout: float = 60.0) -> list[zenoh.Reply]:
    """Every reply to one query; ``BLOCK`` as :class:`~stairs.service.client.PlanClient` asks:
    replies take the query's congestion control, and zenoh's default drops them on a stall."""
    body = payload if isinstance(payload, bytes) else json.dumps(payload).encode()
    replies = session.get(
        key, payload=body, consolidation=zenoh.ConsolidationMode.NONE, timeout=timeout,
        congestion_control=zenoh.CongestionControl.BLOCK,
    )  # fmt: skip
    return list(replies)


def elapsed(start: float) -> float:
    return time.perf_counter() - start


def listening_sockets(pid: int) -> set[tuple[str, str, int]]:
    """(table, local address in /proc's hex, port) of every TCP socket process ``pid`` listens on
    and every UDP socket it has bound, read from /proc (no tool needed)."""
    inodes = set()
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue  # closed meanwhile
        if target.startswith("socket:["):
            inodes.add(target[len("socket:[") : -1])
    found = set()
    for table in ("tcp", "tcp6", "udp", "udp6"):
        for line in Path(f"/proc/{pid}/net/{table}").read_text().splitlines()[1:]:
            cols = line.split()
            address, port = cols[1].rsplit(":", 1)
            if cols[9] in inodes and (cols[3] == "0A" or table.startswith("udp")):  # 0A: LISTEN
                found.add((table, address, int(port, 16)))
    return found


def accepted_slow_request(
    session: zenoh.Session, request_id: str = "slow", key: str = "stairs/plan"
) -> tuple[threading.Thread, list[zenoh.Reply]]:
    """Start a :data:`SLOW` plan in a thread; return once the replica has accepted it.

    Requests with the same id are the same bytes, which a replica plans once for all askers.
    """
    accepted = threading.Event()
    got: list[zenoh.Reply] = []

    def request() -> None:
        payload = json.dumps({"id": request_id, **SLOW}).encode()
        replies = session.get(
            key, payload=payload, consolidation=zenoh.ConsolidationMode.NONE, timeout=120,
            congestion_control=zenoh.CongestionControl.BLOCK,
        )  # fmt: skip
        for reply in replies:
            got.append(reply)
            accepted.set()

    worker = threading.Thread(target=request)
    worker.start()
    assert accepted.wait(patient(30))
    return worker, got


def info_of(session: zenoh.Session, replica: str) -> dict:
    return json.loads(next(iter(session.get(f"stairs/replica/{replica}/info", timeout=10))).ok.payload.to_bytes())


def settled_info(session: zenoh.Session, replica: str, timeout: float = 10.0) -> dict:
    """``replica``'s info once nothing is in flight there, or at ``timeout`` (for requests
    whose answers the caller has not waited for itself)."""
    deadline = time.monotonic() + timeout
    info = info_of(session, replica)
    while info["in_flight"] and time.monotonic() < deadline:
        time.sleep(0.02)
        info = info_of(session, replica)
    return info


def worker_pids(pid: int) -> list[int]:
    """The spawned pool workers of replica process ``pid``."""
    children = [int(p) for p in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
    return [c for c in children if "spawn_main" in Path(f"/proc/{c}/cmdline").read_text()]
