"""The zenoh planning service: one replica, its queryables, its worker pool."""

from __future__ import annotations

import json
import multiprocessing
import os
import re
import socket
import threading
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from importlib import metadata
from typing import Any

import zenoh

from planning.exceptions import RequestError, StairsError
from planning.hip import STRATEGIES
from planning.request import parse_request
from robot.catalogue import ROBOT_NAMES
from service.limits import LimitExceeded, ServiceLimits
from service.worker import plan_request, start_worker, warm_up

__all__ = ["RRD_ENCODING", "PlanningServer", "default_replica_id"]

RRD_ENCODING = "application/vnd.rerun.rrd"
"""Encoding of the recording reply."""


def default_replica_id() -> str:
    """``<host>-<pid>``, restricted to characters valid in a key expression chunk."""
    return re.sub(r"[^A-Za-z0-9_-]", "-", f"{socket.gethostname()}-{os.getpid()}")


def _error_payload(code: str, message: str, field_name: str | None) -> bytes:
    return json.dumps({"code": code, "message": message, "field": field_name}).encode()


def _reply_error(query: zenoh.Query, code: str, message: str, field_name: str | None) -> None:
    """Answer ``query`` with one error reply and finish it."""
    with query:
        query.reply_err(_error_payload(code, message, field_name), encoding=zenoh.Encoding.APPLICATION_JSON)


@dataclass
class PlanningServer:
    """Serves ``<prefix>/plan``, ``<prefix>/replica/<id>/plan`` and ``<prefix>/info``.

    Requests are validated in the zenoh callback, then planned in a pool of spawned worker
    processes; at most ``limits.workers + limits.queue`` requests are in flight, more get an
    ``overload`` error at once. :meth:`run` returns after ``stop`` is set and every accepted
    request has had its final reply.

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
    _lock: threading.Condition = field(default_factory=threading.Condition)
    _pool: ProcessPoolExecutor | None = None
    _closing: bool = False

    def _new_pool(self) -> ProcessPoolExecutor:
        context = multiprocessing.get_context("spawn")  # never fork a process holding zenoh state
        pool = ProcessPoolExecutor(
            max_workers=self.limits.workers, mp_context=context, initializer=start_worker, initargs=(os.getpid(),)
        )
        # Start and warm every worker now, not on the first request.
        for f in [pool.submit(warm_up) for _ in range(self.limits.workers)]:
            f.result()
        return pool

    def run(self, stop: threading.Event, on_ready: Any = None) -> None:
        """Serve until ``stop`` is set; ``on_ready()`` is called once the replica is reachable."""
        self._pool = self._new_pool()  # before the session exists
        self._closing = False
        try:
            with zenoh.open(self.config) as session:
                token = session.liveliness().declare_token(f"{self.prefix}/alive/{self.replica}")
                plans = [
                    session.declare_queryable(f"{self.prefix}/plan", self._on_plan, complete=True),
                    session.declare_queryable(
                        f"{self.prefix}/replica/{self.replica}/plan", self._on_plan, complete=True
                    ),
                ]
                infos = [
                    session.declare_queryable(f"{self.prefix}/info", self._on_info),
                    session.declare_queryable(f"{self.prefix}/replica/{self.replica}/info", self._on_info),
                ]
                if on_ready is not None:
                    on_ready()
                stop.wait()
                # No new work (a callback already under way is refused), finish what was
                # accepted, then leave.
                with self._lock:
                    self._closing = True
                token.undeclare()
                for q in plans:
                    q.undeclare()
                with self._lock:
                    self._lock.wait_for(lambda: self._in_flight == 0)
                for q in infos:
                    q.undeclare()
        finally:
            pool, self._pool = self._pool, None
            if pool is not None:
                pool.shutdown(wait=True, cancel_futures=True)

    def info(self) -> dict[str, Any]:
        """What ``<prefix>/info`` answers."""
        from ik import SOLVERS

        with self._lock:
            in_flight, served = self._in_flight, self._served
        return {
            "service": "stairs",
            "version": metadata.version("stairs-descent"),
            "replica": self.replica,
            "prefix": self.prefix,
            "robots": list(ROBOT_NAMES),
            "strategies": list(STRATEGIES),
            "ik": sorted(SOLVERS),
            "limits": self.limits.as_dict(),
            "in_flight": in_flight,
            "queue_depth": max(0, in_flight - self.limits.workers),
            "served": served,
        }

    def _on_info(self, query: zenoh.Query) -> None:
        with query:
            query.reply(query.key_expr, json.dumps(self.info()).encode(), encoding=zenoh.Encoding.APPLICATION_JSON)

    def _on_plan(self, query: zenoh.Query) -> None:
        with self._lock:
            capacity = self.limits.workers + self.limits.queue
            refused = "closing" if self._closing else "overload" if self._in_flight >= capacity else None
            if refused is None:
                self._in_flight += 1
            depth = max(0, self._in_flight - self.limits.workers)
        if refused is not None:
            message = (
                f"replica {self.replica} is shutting down; try another replica"
                if refused == "closing"
                else f"replica {self.replica} has {capacity} requests in flight; try again or another replica"
            )
            _reply_error(query, "overload", message, None)
            return
        try:
            data = self._validate(query)
        except StairsError as err:
            self._release()
            _reply_error(query, err.code, err.reason, err.field)
            return
        except Exception as err:  # noqa: BLE001  a bug in validation must not cost a slot or the reply
            self._release()
            _reply_error(query, "internal", f"could not validate the request: {type(err).__name__}: {err}", None)
            return
        try:
            progress = {"stage": "accepted", "replica": self.replica, "queue_depth": depth}
            query.reply(query.key_expr, json.dumps(progress).encode(), encoding=zenoh.Encoding.APPLICATION_JSON)
            future = self._submit(data)
        except Exception as err:  # noqa: BLE001  the slot must come back and the client hear why, whatever failed
            self._release()
            _reply_error(query, "internal", f"could not start planning: {type(err).__name__}: {err}", None)
            return
        future.add_done_callback(lambda f: self._finish(query, f))

    def _submit(self, data: dict[str, Any]) -> Future:
        """Hand a request to the pool; a pool broken by a dead worker is replaced once."""
        with self._lock:
            pool = self._pool
        if pool is None:
            raise RuntimeError("the worker pool is closed")
        try:
            return pool.submit(plan_request, data)
        except BrokenProcessPool:
            with self._lock:
                if self._pool is pool:
                    self._pool = self._new_pool()
                    pool.shutdown(wait=False, cancel_futures=True)
                fresh = self._pool
            if fresh is None:
                raise RuntimeError("the worker pool is closed") from None
            return fresh.submit(plan_request, data)

    def _validate(self, query: zenoh.Query) -> dict[str, Any]:
        payload = query.payload
        raw = payload.to_bytes() if payload is not None else b"{}"
        if len(raw) > self.limits.max_payload_bytes:
            raise LimitExceeded(
                None, f"request of {len(raw)} bytes exceeds the limit of {self.limits.max_payload_bytes}"
            )
        try:
            data = json.loads(raw or b"{}")
        except (json.JSONDecodeError, UnicodeDecodeError) as err:
            raise _NotJson(None, f"request is not valid JSON: {err}") from None
        except RecursionError:
            raise _NotJson(None, "request is nested too deeply to be read") from None
        request = parse_request(data)
        self.limits.check(request)
        request.to_config().stairs()  # the planner's own checks, before a worker is taken
        return request.model_dump(mode="json")

    def _finish(self, query: zenoh.Query, future: Future) -> None:
        try:
            with query:
                try:
                    outcome = future.result()
                except Exception as err:  # noqa: BLE001  any worker failure is an internal error; keep serving
                    query.reply_err(
                        _error_payload("internal", f"planning failed: {type(err).__name__}: {err}", None),
                        encoding=zenoh.Encoding.APPLICATION_JSON,
                    )
                    return
                if len(outcome) == 3:
                    code, message, field_name = outcome
                    query.reply_err(_error_payload(code, message, field_name), encoding=zenoh.Encoding.APPLICATION_JSON)
                    return
                result, recording = outcome
                if recording is not None:
                    query.reply(query.key_expr, recording, encoding=zenoh.Encoding(RRD_ENCODING))
                query.reply(query.key_expr, result, encoding=zenoh.Encoding.APPLICATION_JSON)
        finally:
            self._release(served=True)

    def _release(self, served: bool = False) -> None:
        with self._lock:
            self._in_flight -= 1
            self._served += int(served)
            self._lock.notify_all()


class _NotJson(RequestError):
    code = "not_json"
