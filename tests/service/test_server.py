"""The planning service against real zenoh on 127.0.0.1, each test with its own router."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import zenoh

from stairs.planning.planner import PlannerConfig, plan
from stairs.service.client import NoFinalReply, PlanClient, ServiceError
from stairs.service.limits import LimitExceeded
from stairs.service.server import ARROW_ENCODING, RRD_ENCODING, PlanningServer
from stairs.service.zenoh_config import Topology
from tests.service.zenoh_helpers import (
    accepted_slow_request,
    ask,
    client_session,
    free_port,
    patient,
    replica,
    router_session,
    wait_for_replicas,
    worker_pids,
)

SMALL = {"stairs": {"steps": 1}, "rate_hz": 100}


def session_config_for(port: int) -> zenoh.Config:
    return Topology("router", (f"tcp/127.0.0.1:{port}",), (), "flags").config()


def _verify_rrd(data: bytes, tmp_path: Path) -> None:
    path = tmp_path / "reply.rrd"
    path.write_bytes(data)
    exe = shutil.which("rerun") or str(Path(sys.executable).with_name("rerun"))
    run = subprocess.run(
        [exe, "rrd", "verify", str(path)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
        env={**os.environ, "CI": "1"},
    )
    assert run.returncode == 0, run.stderr


@pytest.mark.slow
def test_service_equals_in_process_and_streams_in_order(tmp_path: Path) -> None:
    port = free_port()
    with replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "solo", "--workers", "1"), client_session(port) as s:
        request = {"id": "eq-1", "stairs": {"steps": 1}, "rate_hz": 200, "outputs": {"recording": True}}
        replies = ask(s, "stairs/plan", request)
        assert [r.err is None for r in replies] == [True, True, True]
        progress, recording, final = (r.ok for r in replies)
        assert json.loads(progress.payload.to_bytes())["stage"] == "accepted"
        assert str(recording.encoding) == RRD_ENCODING
        assert str(final.encoding) == "application/json"
        doc = json.loads(final.payload.to_bytes())
        assert doc["final"] is True
        ref = plan(PlannerConfig(steps=1, rate_hz=200.0))
        for name, sp in ref.plans.items():
            got = doc["plans"][name]
            for i in range(9):
                np.testing.assert_array_equal(np.array(got["joints"][f"theta{i + 1}"]), sp.joints[:, i])
            np.testing.assert_array_equal(np.array(got["points"]["T2"]), sp.points["T2"])
            assert got["metrics"] == sp.metrics.as_dict()
        _verify_rrd(recording.payload.to_bytes(), tmp_path)


@pytest.mark.slow
def test_an_arrow_request_streams_its_series_as_their_own_reply(tmp_path: Path) -> None:
    from stairs.planning.plan_series import read_series
    from stairs.service.cli import main

    port = free_port()
    request = {"id": "arrow-1", "stairs": {"steps": 1}, "rate_hz": 200, "outputs": {"format": "arrow"}}
    with replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "arr", "--workers", "1"), client_session(port) as s:
        replies = ask(s, "stairs/plan", request)
        assert [r.err is None for r in replies] == [True, True, True]
        _, series, final = (r.ok for r in replies)
        assert str(series.encoding) == ARROW_ENCODING
        doc = json.loads(final.payload.to_bytes())
        assert doc["final"] is True
        assert doc["series"] == {"format": "arrow"}
        with PlanClient(s) as client:
            answer = client.plan({**request, "id": "arrow-2"})
            plain = client.plan({"id": "json-1", "stairs": {"steps": 1}, "rate_hz": 200})
        # `stairs request --format arrow --out DIR` writes the series beside the document (and
        # the recording, as --out always asks).
        argv = ["request", "--connect", f"tcp/127.0.0.1:{port}", "--steps", "1", "--rate", "200", "--quiet"]
        assert main([*argv, "--format", "arrow", "--out", str(tmp_path)]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plan.arrow", "plan.json", "plan.rrd"]
    assert read_series((tmp_path / "plan.arrow").read_bytes()).keys() == answer.series().keys()
    assert answer.arrow is not None
    assert plain.arrow is None
    ref = plan(PlannerConfig(steps=1, rate_hz=200.0))
    # The client's numpy arrays are the plan's, from either format.
    for got in (answer.series(), plain.series()):
        for name, sp in ref.plans.items():
            np.testing.assert_array_equal(got[name]["t"], sp.t)
            np.testing.assert_array_equal(got[name]["joints.theta5"], sp.joints[:, 4])
            np.testing.assert_array_equal(got[name]["zmp_x"], sp.zmp_x)
            np.testing.assert_array_equal(got[name]["support_x.max"], sp.support[1])


@pytest.mark.slow
def test_neural_ik_in_the_service_equals_in_process() -> None:
    # Workers are spawned processes: torch loads there, and the seed makes them agree exactly.
    port = free_port()
    request = {"stairs": {"steps": 1}, "rate_hz": 100, "strategies": ["circular"], "ik": "neural", "ik_seed": 5}
    with (
        replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "nn", "--workers", "1"),
        client_session(port) as s,
        PlanClient(s) as client,
    ):
        result = client.plan(request)
    ref = plan(PlannerConfig(steps=1, rate_hz=100.0, strategies=("circular",), ik="neural", ik_seed=5))
    got = result.result["plans"]["circular"]
    assert got["ik"]["solver"] == "neural"
    np.testing.assert_array_equal(np.array(got["joints"]["theta1"]), ref.plans["circular"].joints[:, 0])
    assert got["metrics"] == ref.plans["circular"].metrics.as_dict()


@pytest.mark.slow
def test_large_recording_and_default_consolidation(tmp_path: Path) -> None:
    port = free_port()
    with replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "big", "--workers", "1"), client_session(port) as s:
        # Six steps, three strategies at 1 kHz record more than 5 MB.
        with PlanClient(s) as client:
            result = client.plan({"stairs": {"steps": 6}, "outputs": {"recording": True}})
        assert result.recording is not None
        assert len(result.recording) > 5_000_000
        _verify_rrd(result.recording, tmp_path)
        # A plain get keeps only the last reply: it must be the whole final result.
        replies = list(s.get("stairs/plan", payload=json.dumps(SMALL).encode(), timeout=60))
        assert len(replies) == 1
        doc = json.loads(replies[0].ok.payload.to_bytes())
        assert doc["final"] is True
        assert set(doc["plans"]) == {"brachistochrone", "circular", "virtual_slope"}


@pytest.fixture(scope="module")
def errors_session() -> Iterator[zenoh.Session]:
    """One replica for every bad input below: each must leave it serving the next."""
    port = free_port()
    with replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "errs", "--workers", "1"), client_session(port) as s:
        yield s


@pytest.mark.slow
@pytest.mark.parametrize(
    ("payload", "code", "field", "message"),
    [
        (b"{not json", "not_json", None, "request is not valid JSON: Expecting property name enclosed in double quotes: line 1 column 2 (char 1)"),
        ({"stairs": {"rise": -0.1}}, "schema", "stairs.rise", "Input should be greater than 0 (got -0.1)"),
        ({"strategies": ["spline"]}, "schema", "strategies.0", "Input should be 'brachistochrone', 'circular' or 'virtual_slope' (got 'spline')"),
        ({"stairs": {"rise": 0.24, "tread": 0.20}, "strategies": ["circular"], "rate_hz": 50}, "infeasible", "stairs", None),
        ({"stairs": {"steps": 20}, "rate_hz": 2000}, "limits", "rate_hz", None),
        ({"ik": "neural-paper", "balance": "lipm"}, "limits", "ik", "46503 samples over all strategies with ik 'neural-paper' would take about 656 s to plan, over this service's limit of 60 s per request (4255 samples at most); use 'neural' (the same networks, batched) or lower rate_hz"),
        ({"robot": {"name": "talos_legs"}, "stairs": {"steps": 20}, "rate_hz": 2000}, "limits", "rate_hz", "450003 samples over all strategies exceed this service's limit of 300000; lower rate_hz or plan fewer strategies or steps"),
        (b'{"stairs": {"steps": ' + b"7" * 5000 + b"}}", "schema", "stairs.steps", "Input should be a finite number (got inf)"),
        ({"robot": {"links": {"l1": 1e200}}}, "schema", "robot.links.l1", "Input should be less than or equal to 2 (got 1e+200)"),
        (b"x" * 400_000, "limits", None, "request of 400000 bytes exceeds the limit of 327680"),
        (b"[" * 20_000 + b"]" * 20_000, "not_json", None, "request is nested too deeply to be read"),
        ({"stairs": {"tread": 0.15}}, "schema", "stairs.tread", None),
    ],
)  # fmt: skip
def test_bad_input_gets_its_error_and_service_keeps_serving(
    errors_session: zenoh.Session, payload: object, code: str, field: str | None, message: str | None
) -> None:
    s = errors_session
    replies = ask(s, "stairs/plan", payload)
    # Errors found when planning (infeasible) follow the "accepted" progress reply; the
    # error is always the last reply, so a default-consolidation client sees it.
    *before, last = replies
    assert [json.loads(r.ok.payload.to_bytes())["stage"] for r in before] == (
        ["accepted"] if code == "infeasible" else []
    )
    assert last.err is not None
    body = json.loads(last.err.payload.to_bytes())
    assert (body["code"], body["field"]) == (code, field)
    if message is not None:
        assert body["message"] == message
    info = json.loads(next(iter(s.get("stairs/info", timeout=10))).ok.payload.to_bytes())
    assert info["replica"] == "errs"
    assert info["in_flight"] == 0
    assert info["strategies"] == ["brachistochrone", "circular", "virtual_slope"]
    # And it still plans.
    with PlanClient(s) as client:
        assert client.plan({**SMALL, "strategies": ["circular"], "rate_hz": 50}).result["final"] is True


@pytest.mark.slow
def test_overload_is_immediate_and_the_client_backs_off_until_a_slot_frees() -> None:
    port = free_port()
    with (
        replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "tiny", "--workers", "1", "--queue", "0"),
        client_session(port) as s,
    ):
        worker, got = accepted_slow_request(s)
        with PlanClient(s, busy_wait=0.0) as client, pytest.raises(ServiceError) as err:
            client.plan(SMALL, attempts=1)
        assert err.value.code == "overload"
        # A patient client waits for the slot instead of failing.
        with PlanClient(s) as client:
            answer = client.plan(SMALL, attempts=1)
        assert answer.result["final"] is True
        assert answer.attempts >= 2  # at least one overload before the slot was free
        worker.join(60)
        assert json.loads(got[-1].ok.payload.to_bytes())["final"] is True


def _alpha_busy(s: zenoh.Session) -> bool:
    """Whether replica alpha has a request in flight, by its own stairs/info."""
    for reply in s.get("stairs/info", consolidation=zenoh.ConsolidationMode.NONE, timeout=5):
        if reply.ok is not None:
            info = json.loads(reply.ok.payload.to_bytes())
            if info.get("replica") == "alpha" and info.get("in_flight", 0) > 0:
                return True
    return False


@pytest.mark.slow
def test_two_replicas_share_the_load_and_survive_a_kill() -> None:
    port = free_port()
    endpoint = f"tcp/127.0.0.1:{port}"
    with (
        router_session(port),
        client_session(port) as s,
        replica("--connect", endpoint, "--replica", "alpha", "--workers", "1") as a,
        replica("--connect", endpoint, "--replica", "beta", "--workers", "1"),
    ):
        assert wait_for_replicas(s, 2) == ["alpha", "beta"]
        client = PlanClient(s, timeout=60)
        # The client's own liveliness subscriber may hear the tokens a moment later.
        assert client.wait_for_replicas(2, timeout=patient(30)) == ["alpha", "beta"]
        with ThreadPoolExecutor(4) as pool:
            # Each its own id: the same bytes again would be answered from the last answer.
            answers = list(pool.map(lambda k: client.plan({**SMALL, "id": f"share-{k}"}), range(40)))
        assert len(answers) == 40
        assert all(x.result["final"] for x in answers)
        by_replica = {r: sum(x.replica == r for x in answers) for r in ("alpha", "beta")}
        assert by_replica["alpha"] + by_replica["beta"] == 40
        assert min(by_replica.values()) >= 10

        # Kill alpha while requests are in flight: every request still completes. Each request
        # has its own id (identical bytes would be one job), and each takes seconds (the
        # paper's per-instant networks, 0.9 ms a sample): alpha dies once its own info says it
        # plans one, long before that one could be answered (with plans of 0.2 s the kill
        # once landed after alpha's last answer: nothing to retry).
        slow = {"stairs": {"steps": 1}, "rate_hz": 250, "strategies": ["circular"], "ik": "neural"}
        with ThreadPoolExecutor(4) as pool:
            futures = [pool.submit(client.plan, {**slow, "id": f"slow-{k}"}) for k in range(4)]
            deadline, busy = time.monotonic() + 60, False
            while time.monotonic() < deadline and not (busy := _alpha_busy(s)):
                time.sleep(0.01)
            a.process.send_signal(signal.SIGKILL)
            done = [f.result(timeout=180) for f in futures]
        assert busy  # alpha was planning when it died
        assert len(done) == 4
        assert all(x.result["final"] for x in done)
        # alpha had requests in flight when it died: those were retried on beta.
        assert any(x.attempts > 1 and x.replica == "beta" for x in done)
        # alpha's token goes once the router notices the dead session.
        deadline = time.monotonic() + 30
        while client.replicas() != ["beta"] and time.monotonic() < deadline:
            time.sleep(0.05)
        assert client.replicas() == ["beta"]
        client.close()


@pytest.mark.slow
def test_no_replica_is_a_failure_not_silence() -> None:
    port = free_port()
    with (
        router_session(port),
        client_session(port) as s,
        PlanClient(s, timeout=5, discovery_timeout=0.5) as client,
        pytest.raises(NoFinalReply, match="none alive"),
    ):
        client.plan(SMALL)


@pytest.mark.slow
def test_workers_end_with_a_killed_replica() -> None:
    port = free_port()
    with replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "orphans", "--workers", "2") as r:
        workers = worker_pids(r.process.pid)
        assert len(workers) >= 2
        r.process.send_signal(signal.SIGKILL)
        r.process.wait(30)
        deadline = time.monotonic() + 30
        while any(Path(f"/proc/{w}").exists() for w in workers) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert not [w for w in workers if Path(f"/proc/{w}").exists()]


@pytest.mark.slow
def test_a_real_robot_plans_in_the_service_as_in_process(tmp_path: Path, box_biped_robot: dict[str, object]) -> None:
    from stairs.planning.request import parse_request

    port = free_port()
    talos = {"robot": {"name": "talos_legs"}, "stairs": {"steps": 1}, "rate_hz": 100, "strategies": ["circular"]}
    box = {**talos, "robot": box_biped_robot}
    legs = json.loads(json.dumps(box_biped_robot["legs"]))
    legs[0]["sole"] = "left_toe"
    with (
        replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "talos", "--workers", "1"),
        client_session(port) as s,
        PlanClient(s) as client,
    ):
        results = [client.plan({**r, "outputs": {"recording": True, "configuration": True}}) for r in (talos, box)]
        # A URDF the robot layer refuses is the worker's schema error, named by its request field.
        *_, last = ask(s, "stairs/plan", {**box, "robot": {**box_biped_robot, "legs": legs}})
        assert last.err is not None
        body = json.loads(last.err.payload.to_bytes())
        assert (body["code"], body["field"]) == ("schema", "robot.legs.0.sole")
        assert body["message"].startswith("the model has no frame 'left_toe'; valid choices: universe, root_joint,")
    for request, result in zip((talos, box), results, strict=True):
        ref = plan(parse_request(request).to_config()).plans["circular"]
        assert ref.configuration is not None
        got = result.result["plans"]["circular"]
        assert result.result["robot"]["name"] == parse_request(request).robot.name
        np.testing.assert_array_equal(np.array(got["configuration"]), ref.configuration)
        assert got["metrics"] == ref.metrics.as_dict()
        assert result.recording is not None
        _verify_rrd(result.recording, tmp_path)


class _FakeQuery:
    """Just what PlanningServer._on_plan touches of a zenoh.Query."""

    def __init__(self) -> None:
        self.payload = None
        self.errors: list[dict] = []

    def __enter__(self) -> _FakeQuery:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def reply_err(self, payload: bytes, encoding: object = None) -> None:
        self.errors.append(json.loads(payload))


def test_a_bug_in_validation_is_an_internal_error_and_frees_its_slot(monkeypatch: pytest.MonkeyPatch) -> None:
    # No session or pool needed: validation runs before a worker is taken.
    server = PlanningServer(zenoh.Config(), replica="unit")

    def broken(query: object) -> dict:
        raise RuntimeError("the model has no joint 'x'")

    monkeypatch.setattr(server, "_validate", broken)
    query = _FakeQuery()
    server._on_plan(query)  # type: ignore[arg-type]
    assert query.errors == [
        {"code": "internal", "message": "could not validate the request: RuntimeError: the model has no joint 'x'",
         "field": None}
    ]  # fmt: skip
    assert server._in_flight == 0


class _WatchedQuery(_FakeQuery):
    """Records the server's counts at the moment the query is finished (its final reply)."""

    def __init__(self, server: PlanningServer) -> None:
        super().__init__()
        self.server = server
        self.at_final: tuple[int, int, int] | None = None

    def __exit__(self, *exc: object) -> None:
        self.at_final = (self.server._in_flight, self.server._served, self.server._sending)


def test_a_client_holding_its_answer_reads_its_slot_freed_and_the_drain_waits_for_the_send(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # The CI race: a client read stairs/info right after its `limits` error and saw in_flight 1.
    server = PlanningServer(zenoh.Config(), replica="unit")

    def refused(raw: bytes) -> dict:
        raise LimitExceeded("rate_hz", "too many samples")

    monkeypatch.setattr(server, "_validate", refused)
    query = _WatchedQuery(server)
    server._on_plan(query)  # type: ignore[arg-type]
    assert query.errors == [{"code": "limits", "message": "too many samples", "field": "rate_hz"}]
    assert query.at_final == (0, 1, 1)  # counted and freed before it went out, and still being sent
    assert (server._in_flight, server._served, server._sending) == (0, 1, 0)
