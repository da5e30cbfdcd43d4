"""The service when things go wrong: SIGTERM, a draining or broken replica, a client's timeout,
a dead worker, and what must be loaded before a replica says it is ready (real zenoh, 127.0.0.1)."""

from __future__ import annotations

import json
import os
import signal
import threading

import pytest
import zenoh

from stairs.robot.catalogue import REAL_ROBOTS
from stairs.service.client import PlanClient
from stairs.service.limits import ServiceLimits
from stairs.service.server import PlanningServer
from stairs.service.zenoh_config import Topology
from tests.service.zenoh_helpers import (
    SLOW,
    accepted_slow_request,
    ask,
    client_session,
    free_port,
    info_of,
    patient,
    replica,
    settled_info,
    worker_pids,
)

pytestmark = pytest.mark.slow  # every test here plans whole descents or starts processes

SMALL = {"stairs": {"steps": 1}, "rate_hz": 100}


def session_config_for(port: int) -> zenoh.Config:
    return Topology("router", (f"tcp/127.0.0.1:{port}",), (), "flags").config()


def test_sigterm_finishes_the_request_answers_new_ones_shutting_down_then_exits_zero() -> None:
    port = free_port()
    with (
        replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "term", "--workers", "1") as r,
        client_session(port) as s,
    ):
        gone = threading.Event()

        def on_token(sample: zenoh.Sample) -> None:
            if sample.kind == zenoh.SampleKind.DELETE:
                gone.set()

        tokens = s.liveliness().declare_subscriber("stairs/alive/term", on_token, history=True)
        worker, got = accepted_slow_request(s)
        r.process.send_signal(signal.SIGTERM)
        assert gone.wait(patient(30))  # the replica withdrew its token: it is draining
        info = info_of(s, "term")
        assert (info["closing"], info["in_flight"]) == (True, 1)  # the slow plan is still running
        # A request now is answered at once with a coded error, not silence.
        late = ask(s, "stairs/replica/term/plan", SMALL)
        assert len(late) == 1
        assert json.loads(late[0].err.payload.to_bytes()) == {
            "code": "shutting_down", "message": "replica term is shutting down; try another replica", "field": None
        }  # fmt: skip
        worker.join(60)
        assert r.wait(60) == 0
        tokens.undeclare()
        assert got[-1].ok is not None
        assert json.loads(got[-1].ok.payload.to_bytes())["final"] is True
        assert any("stopped" in line for line in r.lines)


@pytest.mark.parametrize("code", ["shutting_down", "overload", "internal"])
def test_the_client_moves_on_from_a_replica_that_is_shutting_down_busy_or_broken(code: str) -> None:
    port = free_port()

    def closing(query: zenoh.Query) -> None:
        with query:
            query.reply_err(json.dumps({"code": code, "message": "bye", "field": None}).encode())

    with (
        replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "zzz", "--workers", "1"),
        client_session(port) as s,
    ):
        # A replica "aaa" that answers `code`: the client's round robin asks it first.
        fake = s.declare_queryable("stairs/replica/aaa/plan", closing, complete=True)
        token = s.liveliness().declare_token("stairs/alive/aaa")
        with PlanClient(s, timeout=60) as client:
            assert client.wait_for_replicas(2, timeout=patient(30)) == ["aaa", "zzz"]
            answer = client.plan(SMALL)
        assert (answer.replica, answer.attempts) == ("zzz", 2)
        token.undeclare()
        fake.undeclare()


def test_a_retry_after_the_clients_timeout_joins_the_running_plan() -> None:
    # The slow request takes seconds every time (SLOW); a client that gives up after 1 s asks
    # the same replica again and again, which plans once.
    port = free_port()
    request = {**SLOW, "id": "slow-nn"}
    with (
        replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "once", "--workers", "1"),
        client_session(port) as s,
        PlanClient(s, timeout=1.0) as client,
    ):
        answer = client.plan(request, attempts=60)
        info = settled_info(s, "once")
    assert answer.replica == "once"
    assert answer.attempts >= 2
    assert answer.result["plans"]["circular"]["ik"]["solver"] == "neural-paper"
    assert info["planned"] == 1
    assert info["served"] == answer.attempts  # every query got the answer, the timed-out ones too
    assert info["in_flight"] == 0


def test_the_same_request_after_its_answer_gets_that_answer_not_a_second_plan() -> None:
    # A client whose query timed out just as its answer went out asks again: it is answered
    # from what the replica kept; another request (another id) is planned.
    port = free_port()
    request = {"stairs": {"steps": 1}, "rate_hz": 100, "strategies": ["circular"], "id": "again"}
    with (
        replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "kept", "--workers", "1"),
        client_session(port) as s,
        PlanClient(s, timeout=60) as client,
    ):
        first = client.plan(request)
        second = client.plan(request)
        other = client.plan({**request, "id": "another"})
        info = settled_info(s, "kept")
    assert second.result == first.result
    assert other.result["plans"]["circular"]["metrics"] == first.result["plans"]["circular"]["metrics"]
    assert (info["planned"], info["served"], info["replayed"], info["in_flight"]) == (2, 3, 1, 0)


def test_a_crashed_worker_fails_no_request() -> None:
    # Two workers plan two requests, a third waits. One worker is killed: its request is
    # planned again on a fresh worker; the one on the other worker and the queued one never notice.
    port = free_port()
    with (
        replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "crash", "--workers", "2") as r,
        client_session(port) as s,
    ):
        workers = worker_pids(r.process.pid)
        assert len(workers) == 2
        requests = [accepted_slow_request(s, f"slow-{n}") for n in range(3)]
        os.kill(workers[0], signal.SIGKILL)
        for worker, _ in requests:
            worker.join(120)
        for _, got in requests:
            assert got[-1].ok is not None, got[-1].err.payload.to_bytes()
            assert json.loads(got[-1].ok.payload.to_bytes())["final"] is True
        info = info_of(s, "crash")
        assert (info["planned"], info["served"], info["worker_restarts"], info["in_flight"]) == (3, 3, 1, 0)
        assert workers[1] in worker_pids(r.process.pid)
        assert workers[0] not in worker_pids(r.process.pid)


def test_real_robots_are_loaded_before_the_replica_is_ready(monkeypatch: pytest.MonkeyPatch) -> None:
    # A real robot's request is validated in the zenoh callback: its model must be loaded by
    # then, or every other query of the replica waits for example-robot-data.
    import example_robot_data

    from stairs.robot.real_robot import _load

    _load.cache_clear()
    port = free_port()
    server = PlanningServer(session_config_for(port), replica="warm", limits=ServiceLimits(workers=1, queue=0))
    stop, ready = threading.Event(), threading.Event()
    thread = threading.Thread(target=server.run, args=(stop, ready.set))
    thread.start()
    try:
        assert ready.wait(patient(120))
        assert _load.cache_info().currsize == len(REAL_ROBOTS)

        def no_loading(*args: object, **kwargs: object) -> None:
            raise AssertionError("a model was loaded while serving")

        monkeypatch.setattr(example_robot_data, "load", no_loading)
        with client_session(port) as s:
            replies = ask(s, "stairs/plan", {"robot": {"name": "human"}, "stairs": {"steps": 1}, "rate_hz": 50,
                                             "strategies": ["circular"], "outputs": {"joints": False},
                                             "balance": "lipm"},
                          timeout=150)  # the human's leg seed networks may be trained first  # fmt: skip
        assert json.loads(replies[0].ok.payload.to_bytes())["stage"] == "accepted"
        assert json.loads(replies[-1].ok.payload.to_bytes())["final"] is True
    finally:
        stop.set()
        thread.join(120)
