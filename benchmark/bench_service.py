"""Service round trips against the same work in-process, side by side in one run.

Run: .venv/bin/python benchmark/bench_service.py [--repeat 10]

Starts replicas of `stairs serve` on 127.0.0.1 (each with 2 worker processes), then measures
- `stairs/info` round trip, p50 and p99;
- the default plan without recording: full JSON result, Arrow series with the JSON rest
  (`outputs.format` arrow), metrics-only result: the service round trip (until the final
  reply's bytes are in the client) against the same plan and the same writers in-process;
  p50, p99, the overhead and the ratio;
- throughput (requests/s, 4 concurrent clients) of a small plan with one and two replicas.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from contextlib import ExitStack
from pathlib import Path

import zenoh

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.service.client import PlanClient
from stairs.service.writers import ArrowWriter, JsonWriter, Writer, render
from tests.service.zenoh_helpers import client_session, free_port, replica, router_session, wait_for_replicas


def _pct(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


def _row(label: str, values: list[float]) -> str:
    return f"| {label} | {_pct(values, 0.5) * 1e3:.2f} | {_pct(values, 0.99) * 1e3:.2f} |"


def _in_process(data: dict) -> int:
    """The bytes a worker would send for ``data``: planned and rendered by the same writers."""
    request = parse_request(data)
    writers: list[Writer] = [JsonWriter(final=True)]
    if request.outputs.format == "arrow":
        writers.append(ArrowWriter())
    outputs, _ = render(writers, request, plan(request.to_config()))
    return sum(len(files[""]) for files in outputs.values())


def _service(session: zenoh.Session, data: dict) -> int:
    """Bytes received for ``data`` up to and with the final reply (the Arrow series before it)."""
    received = 0
    for reply in session.get(
        "stairs/plan", payload=json.dumps(data).encode(), consolidation=zenoh.ConsolidationMode.NONE, timeout=120
    ):
        body = reply.ok.payload.to_bytes()
        if body.startswith(b'{"request"'):
            return received + len(body)
        if str(reply.ok.encoding) == ArrowWriter.encoding:
            received += len(body)
    raise RuntimeError("no final reply")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=10)
    args = parser.parse_args()
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    small = {"stairs": {"steps": 1}, "rate_hz": 100, "strategies": ["brachistochrone"]}
    print("| measure | p50 [ms] | p99 [ms] |\n|---|---:|---:|")
    metrics_only = {"outputs": {"joints": False, "points": False, "targets": False, "zmp": False}}
    with router_session(port), client_session(port) as s, replica("--connect", endpoint, "--replica", "one"):
        wait_for_replicas(s, 1)
        info = []
        for _ in range(200):
            start = time.perf_counter()
            next(iter(s.get("stairs/info", timeout=10)))
            info.append(time.perf_counter() - start)
        print(_row("stairs/info round trip", info))
        for label, data in (
            ("default plan, full result", {}),
            ("default plan, arrow series", {"outputs": {"format": "arrow"}}),
            ("default plan, metrics only", metrics_only),
        ):
            local, remote, size = [], [], 0
            for k in range(args.repeat):
                start = time.perf_counter()
                size = _in_process(data)
                local.append(time.perf_counter() - start)
                start = time.perf_counter()
                _service(s, {**data, "id": f"bench-{k}"})  # its own id: not the last answer replayed
                remote.append(time.perf_counter() - start)
            print(_row(f"{label} ({size / 1e6:.1f} MB): in-process", local))
            print(_row(f"{label}: through the service", remote))
            overhead = _pct(remote, 0.5) - _pct(local, 0.5)
            ratio = _pct(remote, 0.5) / _pct(local, 0.5)
            print(f"| {label}: service overhead (p50 difference) | {overhead * 1e3:.2f} | ratio {ratio:.3f} |")
        throughput = {}
        with PlanClient(s) as client, ExitStack() as more:
            for count in (1, 2):
                if count == 2:
                    more.enter_context(replica("--connect", endpoint, "--replica", "two"))
                    wait_for_replicas(s, 2)
                start = time.perf_counter()
                with ThreadPoolExecutor(4) as pool:
                    list(pool.map(lambda k, n=count: client.plan({**small, "id": f"load-{n}-{k}"}), range(40)))
                throughput[count] = 40 / (time.perf_counter() - start)
    print(
        f"\nthroughput, small plan, 4 concurrent clients: 1 replica {throughput[1]:.1f} req/s, "
        f"2 replicas {throughput[2]:.1f} req/s (ratio {throughput[2] / throughput[1]:.2f})"
    )


if __name__ == "__main__":
    main()
