"""The service under fuzzed input, load, a killed replica and a SIGTERM, on 127.0.0.1 only.

Run: .venv/bin/python benchmark/fuzz_service.py [--requests 2000] [--clients 8] [--load 40] [--seed 0] [--rounds 1]

Starts a zenoh router (in this process) and two `stairs serve` replicas joining it, then
1. fuzz: ``--requests`` payloads (random bytes, deep nesting, megabyte payloads, wrong types,
   NaN/Inf, integers of thousands of digits, huge floats, path-like names, requests over the
   caps, valid small requests), ``--clients`` at a time, straight to the replicas' plan keys; every query must
   end with a final result or a coded error reply;
2. kill: ``--load`` valid requests through :class:`PlanClient`, replica alpha killed with
   SIGKILL once the first has been answered, then started again; none may be lost;
3. term: ``--load`` requests again, replica beta sent SIGTERM mid-load; none may be lost.
Prints the counts (ok, coded errors per code, no reply, lost, crashes) and each replica's RSS
(with its workers) before and after. Every loop is bounded in count and time.
"""

from __future__ import annotations

import argparse
import json
import random
import signal
import statistics
import sys
import threading
import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

import zenoh

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmark.machine import cpu_name
from stairs.service.client import NoFinalReply, PlanClient, ServiceError
from tests.service.zenoh_helpers import Replica, client_session, free_port, router_session, wait_for_replicas

BLOCK = zenoh.CongestionControl.BLOCK
"""As PlanClient asks: replies take the query's congestion control, and the default drops them
from a full transmit queue (docs/service.md)."""
SMALL = {"stairs": {"steps": 1}, "rate_hz": 50, "strategies": ["virtual_slope"], "outputs": {"joints": False}}
KEYS = ["id", "robot", "stairs", "strategies", "timing", "foot", "rate_hz", "ik", "ik_seed", "outputs", "name",
        "links", "masses", "rise", "tread", "steps", "l1", "m5", "t1", "t3", "theta_a", "theta_c0"]  # fmt: skip
NASTY = [None, True, -1, 0, 1e308, -1e308, 1e-320, "", "../../etc/passwd", "/dev/zero", "C:\\con", "\x00", "é" * 50,
         [], {}, [1, 2], 2**64, "NaN", "analytic", "talos_legs", "circular"]  # fmt: skip


def payload(rng: random.Random) -> bytes:
    """One fuzzed request body."""
    kind = rng.randrange(12)
    if kind == 0:
        return rng.randbytes(rng.randrange(0, 300))
    if kind == 1:
        depth = rng.choice([10, 1000, 30_000])
        return b"[" * depth + b"]" * depth
    if kind == 2:
        return b'{"id": "' + b"x" * rng.choice([70_000, 1_000_000, 10_000_000]) + b'"}'
    if kind == 3:
        section = rng.choice(["stairs", "timing", "foot", "robot"])
        return f'{{"{section}": {{"{rng.choice(KEYS)}": {rng.choice(["NaN", "Infinity", "-Infinity"])}}}}}'.encode()
    if kind == 4:
        digits = rng.choice([400, 4301, 20_000])
        return f'{{"stairs": {{"steps": {"9" * digits}}}}}'.encode()
    if kind == 5:
        return json.dumps(
            {"robot": {"links": {f"l{rng.randrange(1, 10)}": rng.choice([1e200, 1e308, -0.0, 50.0])}}}
        ).encode()
    if kind == 6:
        return json.dumps(
            {"robot": {"name": rng.choice(NASTY)}, "id": rng.choice(["../x", "a/b", "ok-1", "*"])}
        ).encode()
    if kind in (7, 8):

        def value(depth: int) -> Any:
            if depth > 2 or rng.random() < 0.5:
                return rng.choice(NASTY)
            return {rng.choice(KEYS): value(depth + 1) for _ in range(rng.randrange(1, 4))}

        return json.dumps({rng.choice(KEYS): value(0) for _ in range(rng.randrange(1, 5))}).encode()
    if kind == 9:
        # Over the caps (planning time or samples): refused at once, whatever the solver.
        ik = rng.choice(["neural-paper", "neural", "analytic"])
        steps = rng.randrange(15 if ik == "analytic" else 10, 21)
        return json.dumps({"ik": ik, "rate_hz": 2000, "stairs": {"steps": steps}}).encode()
    return json.dumps({**SMALL, "id": f"fuzz-{rng.randrange(10**9)}"}).encode()  # valid: planned


def classify(replies: list[zenoh.Reply], internal: list[str] | None = None) -> str:
    """'ok', 'error:<code>', 'timeout' (zenoh's own error) or 'no reply'; an internal error's
    message goes to ``internal`` (a bug to read, not only to count)."""
    if not replies:
        return "no reply"
    last = replies[-1]
    if last.err is not None:
        try:
            error = json.loads(last.err.payload.to_bytes())
            if error["code"] == "internal" and internal is not None:
                internal.append(str(error.get("message")))
            return f"error:{error['code']}"
        except (ValueError, KeyError, TypeError):
            return "timeout"
    body = json.loads(last.ok.payload.to_bytes())
    return "ok" if body.get("final") is True else "no reply"


def rss_mib(pid: int) -> float:
    """Resident memory of ``pid`` and its children, in MiB (from /proc)."""
    total = 0
    todo = [pid]
    while todo:
        p = todo.pop()
        try:
            status = Path(f"/proc/{p}/status").read_text()
            total += next(int(line.split()[1]) for line in status.splitlines() if line.startswith("VmRSS"))
            for task in Path(f"/proc/{p}/task").iterdir():
                todo += [int(c) for c in (task / "children").read_text().split()]
        except (OSError, StopIteration):
            continue
    return total / 1024


def start(name: str, endpoint: str) -> Replica:
    r = Replica(["--connect", endpoint, "--replica", name, "--workers", "1", "--queue", "8"])
    r.wait_ready()
    return r


def campaign(requests: int, clients: int, load: int, seed: int, rounds: int = 1) -> dict[str, Any]:
    """Run the three phases (the fuzz ``rounds`` times); the counts, latencies and memory as a dict."""
    rng = random.Random(seed)
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    counts: Counter[str] = Counter()
    report: dict[str, Any] = {}
    with router_session(port), client_session(port) as session:
        replicas = {name: start(name, endpoint) for name in ("alpha", "beta")}
        try:
            wait_for_replicas(session, 2)
            report["rss_before_mib"] = {n: round(rss_mib(r.process.pid), 1) for n, r in replicas.items()}
            latencies: dict[str, list[float]] = {}
            internal: list[str] = []

            def fuzz(body_and_key: tuple[bytes, str]) -> str:
                body, key = body_and_key
                start = time.perf_counter()
                got = session.get(key, payload=body, consolidation=zenoh.ConsolidationMode.NONE, timeout=120,
                                  congestion_control=BLOCK)  # fmt: skip
                outcome = classify(list(got), internal)
                latencies.setdefault(outcome, []).append(time.perf_counter() - start)
                return outcome

            report["rss_after_fuzz_mib"] = []
            started = time.perf_counter()
            for _ in range(rounds):
                bodies = [(payload(rng), f"stairs/replica/{('alpha', 'beta')[i % 2]}/plan") for i in range(requests)]
                with ThreadPoolExecutor(clients) as pool:
                    counts.update(pool.map(fuzz, bodies))
                report["rss_after_fuzz_mib"].append({n: round(rss_mib(r.process.pid), 1) for n, r in replicas.items()})
            report["fuzz_s"] = round(time.perf_counter() - started, 2)
            report["fuzz"] = dict(sorted(counts.items()))
            report["internal"] = internal
            report["fuzz_p50_ms"] = {k: round(statistics.median(v) * 1e3, 2) for k, v in sorted(latencies.items())}
            report["crashes"] = sorted(n for n, r in replicas.items() if r.process.poll() is not None)

            for phase, victim, how in (("kill", "alpha", signal.SIGKILL), ("term", "beta", signal.SIGTERM)):
                answered = threading.Event()
                lost: list[str] = []

                def one(i: int, phase: str = phase, answered: threading.Event = answered, lost: list = lost) -> str:
                    data = {**SMALL, "id": f"{phase}-{i}"}
                    try:
                        with PlanClient(session, timeout=60) as client:
                            answer = client.plan(data)
                    except ServiceError as err:
                        return f"error:{err.code}"  # answered, with a coded error
                    except NoFinalReply as err:
                        lost.append(f"{data['id']}: {err}")
                        return "lost"
                    answered.set()
                    return "ok" if answer.result["request"]["id"] == data["id"] else "mixed up"

                with ThreadPoolExecutor(clients) as pool:
                    futures = [pool.submit(one, i) for i in range(load)]
                    answered.wait(60)
                    replicas[victim].process.send_signal(how)
                    outcome = Counter(f.result(timeout=300) for f in futures)
                exit_code = replicas[victim].process.wait(120)
                report[phase] = {**dict(sorted(outcome.items())), "exit": exit_code, "lost": lost}
                replicas[victim] = start(victim, endpoint)  # back for the next phase
                wait_for_replicas(session, 2)
            report["rss_after_mib"] = {n: round(rss_mib(r.process.pid), 1) for n, r in replicas.items()}
        finally:
            for r in replicas.values():
                r.stop()
    return report


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--requests", type=int, default=2000, help="fuzzed requests (default 2000)")
    parser.add_argument("--clients", type=int, default=8, help="concurrent clients (default 8)")
    parser.add_argument("--load", type=int, default=40, help="valid requests in each kill phase (default 40)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--rounds", type=int, default=1, help="fuzz rounds, RSS after each (default 1)")
    args = parser.parse_args()
    print(f"machine: {cpu_name()}")
    report = campaign(args.requests, args.clients, args.load, args.seed, args.rounds)
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
