"""The zenoh planning service: one replica, its queryables, its worker processes."""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import socket
import threading
from concurrent.futures import Future
from dataclasses import dataclass, field, replace
from typing import Any

import zenoh

from stairs import __version__
from stairs.exceptions import RequestError, StairsError
from stairs.planning.hip import STRATEGIES
from stairs.planning.request import load_json, parse_request
from stairs.robot.catalogue import REAL_ROBOTS, ROBOT_NAMES
from stairs.service.dispatcher import Dispatcher, Job, WorkerDied
from stairs.service.limits import LimitExceeded, ServiceLimits
from stairs.service.recent_answers import Answer, RecentAnswers
from stairs.service.writers.arrow_writer import ARROW_ENCODING

__all__ = ["ARROW_ENCODING", "RRD_ENCODING", "PlanningServer", "default_replica_id"]

RRD_ENCODING = "application/vnd.rerun.rrd"
"""Encoding of the recording reply."""

_JSON = zenoh.Encoding.APPLICATION_JSON


def default_replica_id() -> str:
    """``<host>-<pid>``, restricted to characters valid in a key expression chunk."""
    return re.sub(r"[^A-Za-z0-9_-]", "-", f"{socket.gethostname()}-{os.getpid()}")


def _error_payload(code: str, message: str, field_name: str | None) -> bytes:
    return json.dumps({"code": code, "message": message, "field": field_name}).encode()


def _reply_error(query: zenoh.Query, code: str, message: str, field_name: str | None) -> None:
    """Answer ``query`` with one error reply and finish it."""
    with query:
        query.reply_err(_error_payload(code, message, field_name), encoding=_JSON)


@dataclass
class PlanningServer:
    """Serves ``<prefix>/plan``, ``<prefix>/replica/<id>/plan`` and ``<prefix>/info``.

    A request takes one of ``limits.workers + limits.queue`` slots (more get ``overload`` at
    once), is validated in the zenoh callback and planned by the :class:`Dispatcher`'s worker
    processes. A query whose payload is byte for byte that of a request still in flight (a
    client's retry after its timeout) joins it instead of planning it again; one that arrives
    within ``limits.recent_s`` after that request's answer gets the same answer (a retry whose
    first query timed out as the answer was sent), not a second plan. After ``stop`` is
    set, :meth:`run` withdraws the liveliness token, answers new requests with
    ``shutting_down`` until every accepted one has had its final reply, then returns.

    Attributes:
        config: zenoh session configuration.
        prefix: key-expression prefix.
        replica: this replica's id (key-expression chunk).
        limits: caps and pool sizes.
    """

    config: zenoh.Config
    prefix: str = "stairs"
    replica: str = field(default_factory=default_replica_id)
    limits: ServiceLimits = field(default_factory=ServiceLimits)
    _in_flight: int = 0
    _served: int = 0
    _planned: int = 0
    _replayed: int = 0
    _sending: int = 0
    _jobs: dict[str, Job] = field(default_factory=dict)
    _recent: RecentAnswers = field(init=False)
    _lock: threading.Condition = field(default_factory=threading.Condition)
    _dispatcher: Dispatcher | None = None
    _closing: bool = False

    def __post_init__(self) -> None:
        self._recent = RecentAnswers(self.limits.recent_s, self.limits.recent_bytes)

    def preload(self) -> None:
        """Load every real robot's model now, so that no request waits for it in a callback,
        and note which have their leg seed networks cached (:attr:`ServiceLimits.trained`)."""
        from stairs.robot.batched_whole_body_ik import BatchedWholeBodyIK
        from stairs.robot.real_robot import RealRobot

        trained = {name for name in REAL_ROBOTS if BatchedWholeBodyIK(RealRobot.load(name)).seeds_cached()}
        self.limits = replace(self.limits, trained=frozenset(trained))

    def run(self, stop: threading.Event, on_ready: Any = None) -> None:
        """Serve until ``stop`` is set; ``on_ready()`` is called once the replica is reachable."""
        self.limits.export_to_workers()
        # The models load while the workers start (both take seconds), both before any request.
        loader = threading.Thread(target=self.preload, name="stairs-preload")
        loader.start()
        self._dispatcher = Dispatcher(self.limits.workers, self._finish)
        try:
            self._dispatcher.start()  # before the session exists: workers are spawned, never forked
        finally:
            loader.join()
        self._closing = False
        try:
            with zenoh.open(self.config) as session:
                queryables = [
                    session.declare_queryable(f"{self.prefix}/plan", self._on_plan, complete=True),
                    session.declare_queryable(
                        f"{self.prefix}/replica/{self.replica}/plan", self._on_plan, complete=True
                    ),
                    session.declare_queryable(f"{self.prefix}/info", self._on_info),
                    session.declare_queryable(f"{self.prefix}/replica/{self.replica}/info", self._on_info),
                ]
                # The token last: a client that sees it finds the replica's queryables there.
                token = session.liveliness().declare_token(f"{self.prefix}/alive/{self.replica}")
                if on_ready is not None:
                    on_ready()
                stop.wait()
                # Clients stop choosing this replica; one that still asks hears why at once.
                with self._lock:
                    self._closing = True
                token.undeclare()
                with self._lock:
                    self._lock.wait_for(lambda: self._in_flight == 0 and self._sending == 0)
                for q in queryables:
                    q.undeclare()
        finally:
            dispatcher, self._dispatcher = self._dispatcher, None
            if dispatcher is not None:
                dispatcher.close()

    def info(self) -> dict[str, Any]:
        """What ``<prefix>/info`` answers."""
        from stairs.ik import SOLVERS

        with self._lock:
            in_flight, served, planned, replayed = self._in_flight, self._served, self._planned, self._replayed
        dispatcher = self._dispatcher
        stats = dispatcher.stats() if dispatcher is not None else {"queued": 0, "running": 0, "worker_restarts": 0}
        return {
            "service": "stairs",
            "version": __version__,
            "replica": self.replica,
            "prefix": self.prefix,
            "robots": list(ROBOT_NAMES),
            "strategies": list(STRATEGIES),
            "ik": sorted(SOLVERS),
            "limits": self.limits.as_dict(),
            "in_flight": in_flight,
            "queue_depth": stats["queued"],
            "served": served,
            "planned": planned,
            "replayed": replayed,
            "worker_restarts": stats["worker_restarts"],
            "closing": self._closing,
        }

    def _on_info(self, query: zenoh.Query) -> None:
        with query:
            query.reply(query.key_expr, json.dumps(self.info()).encode(), encoding=_JSON)

    def _on_plan(self, query: zenoh.Query) -> None:
        payload = query.payload
        raw = payload.to_bytes() if payload is not None else b""
        # An oversized payload is refused for its size; it is never worth hashing.
        key = hashlib.sha256(raw).hexdigest() if len(raw) <= self.limits.max_payload_bytes else None
        with self._lock:
            capacity = self.limits.workers + self.limits.queue
            job = None if self._closing or key is None else self._jobs.get(key)
            replay = self._recent.get(key) if job is None and not self._closing and key is not None else None
            if replay is not None:
                self._in_flight += 1  # freed by _deliver, as every answer's slot
                self._replayed += 1
            elif job is not None:
                job.queries.append(query)  # an identical request in flight: answer both with one plan
                refused = None
            elif self._closing:
                refused = "shutting_down"
            elif self._in_flight >= capacity:
                refused = "overload"
            else:
                refused = None
                self._in_flight += 1
                job = Job(key, [query])
                if key is not None:
                    self._jobs[key] = job
            depth = max(0, self._in_flight - self.limits.workers)
        if replay is not None:
            self._deliver([query], replay, planned=False)
            return
        if job is None:
            if refused == "shutting_down":
                message = f"replica {self.replica} is shutting down; try another replica"
            else:
                message = f"replica {self.replica} has {capacity} requests in flight; try again or another replica"
            _reply_error(query, str(refused), message, None)
            return
        progress = {"stage": "accepted", "replica": self.replica, "queue_depth": depth}
        if len(job.queries) > 1:
            # The plan it joined may end meanwhile and finish this query with its answer first.
            with contextlib.suppress(zenoh.ZError):
                query.reply(query.key_expr, json.dumps({**progress, "joined": True}).encode(), encoding=_JSON)
            return
        try:
            data, estimate, budget = self._validate(raw)
        except StairsError as err:
            self._fail(job, err.code, err.reason, err.field)
            return
        except Exception as err:  # noqa: BLE001  a bug in validation must not cost a slot or the reply
            self._fail(job, "internal", f"could not validate the request: {type(err).__name__}: {err}", None)
            return
        job.data, job.retry_budget_s = data, budget
        try:
            query.reply(query.key_expr, json.dumps({**progress, "estimate_s": estimate}).encode(), encoding=_JSON)
            if self._dispatcher is None:
                raise RuntimeError("the replica is not running")
            self._dispatcher.submit(job)
        except Exception as err:  # noqa: BLE001  the slot must come back and the client hear why, whatever failed
            self._fail(job, "internal", f"could not start planning: {type(err).__name__}: {err}", None)

    def _validate(self, raw: bytes) -> tuple[dict[str, Any], float, float]:
        """The normalised request, its estimated planning time [s] and its retries' budget [s],
        or the error that refuses it."""
        if len(raw) > self.limits.max_payload_bytes:
            raise LimitExceeded(
                None, f"request of {len(raw)} bytes exceeds the limit of {self.limits.max_payload_bytes}"
            )
        data = load_json(raw or b"{}", _NotJson)
        request = parse_request(data)
        estimate = self.limits.check(request)
        request.to_config().stairs()  # the planner's own checks, before a worker is taken
        return request.model_dump(mode="json"), round(estimate, 3), self.limits.retry_budget(request)

    def _fail(self, job: Job, code: str, message: str, field_name: str | None) -> None:
        """Answer every query of ``job`` with one error and free its slot."""
        with self._lock:
            if job.key is not None:
                self._jobs.pop(job.key, None)
            queries = list(job.queries)
        self._deliver(queries, Answer(_error_payload(code, message, field_name)), planned=False)

    def _finish(self, job: Job, future: Future) -> None:
        """Answer every query of ``job`` with the worker's outcome (runs on the dispatcher's thread)."""
        error = future.exception()
        planned = error is None or isinstance(error, StairsError)  # a refusal is a plan's answer too
        if isinstance(error, StairsError):
            answer = Answer(_error_payload(error.code, error.reason, error.field))
        elif isinstance(error, WorkerDied):
            answer = Answer(_error_payload("internal", f"planning failed: {error}", None))
        elif error is not None:
            answer = Answer(_error_payload("internal", f"planning failed: {type(error).__name__}: {error}", None))
        else:
            answer = Answer(None, *future.result())
        with self._lock:
            if job.key is not None:
                self._jobs.pop(job.key, None)  # later identical requests are answered from here, then planned afresh
                if planned:  # an internal failure is not the request's answer: a retry plans again
                    self._recent.put(job.key, answer)
            queries = list(job.queries)
        self._deliver(queries, answer, planned=planned)

    def _deliver(self, queries: list[zenoh.Query], answer: Answer, planned: bool) -> None:
        """Free the request's slot, count it, then send ``answer`` to each of ``queries``.

        Counted before the first reply goes out, so that a client holding its answer reads
        ``stairs/info`` with it counted and its slot free; ``run``'s drain still waits for the
        sends (``_sending``) before it closes the session.
        """
        with self._lock:
            self._in_flight -= 1
            self._served += len(queries)
            self._planned += int(planned)
            self._sending += 1
        try:
            for query in queries:
                _send(query, answer)
        finally:
            with self._lock:
                self._sending -= 1
                self._lock.notify_all()


def _send(query: zenoh.Query, answer: Answer) -> None:
    """Answer ``query`` with ``answer`` (recording and series before the result) and finish it."""
    try:
        with query:
            if answer.failure is not None:
                query.reply_err(answer.failure, encoding=_JSON)
                return
            if answer.recording is not None:
                query.reply(query.key_expr, answer.recording, encoding=zenoh.Encoding(RRD_ENCODING))
            if answer.series is not None:
                query.reply(query.key_expr, answer.series, encoding=zenoh.Encoding(ARROW_ENCODING))
            query.reply(query.key_expr, answer.result, encoding=_JSON)
    except zenoh.ZError:
        pass  # that client is gone (timed out); the others still get the answer


class _NotJson(RequestError):
    code = "not_json"
