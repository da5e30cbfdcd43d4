"""Python client of the planning service: replica discovery, spreading, retries."""

from __future__ import annotations

import itertools
import json
import threading
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import zenoh

from stairs.exceptions import StairsError
from stairs.service.server import ARROW_ENCODING, RRD_ENCODING

__all__ = ["RETRY_ELSEWHERE", "NoFinalReply", "PlanClient", "ServiceError", "ServiceResult"]

RETRY_ELSEWHERE = ("overload", "shutting_down")
"""Error codes after which the client asks the next replica at once."""


class ServiceError(StairsError):
    """The service answered with an error reply.

    Attributes:
        code: "not_json", "schema", "infeasible", "ik", "limits", "overload", "shutting_down" or "internal".
        replica: which replica answered, when known.
    """

    def __init__(self, code: str, message: str, field: str | None, replica: str | None = None) -> None:
        self.code = code
        self.replica = replica
        super().__init__(field, message)


class NoFinalReply(StairsError):
    """No replica gave a final reply: none reachable, or each one died or timed out."""

    code = "unavailable"


@dataclass(frozen=True)
class ServiceResult:
    """A completed request.

    Attributes:
        result: the result document (``"final": true``).
        recording: the .rrd bytes when the request asked for them.
        replica: the replica that answered.
        attempts: how many queries were sent (each replica answering overload counts too).
        arrow: the Arrow IPC stream of the series when the request asked for ``outputs.format``
            ``arrow`` (the document then leaves them out).
    """

    result: dict[str, Any]
    recording: bytes | None
    replica: str
    attempts: int
    arrow: bytes | None = None

    def series(self) -> dict[str, dict[str, np.ndarray]]:
        """Every strategy's per-sample series as numpy arrays by column name (``t``,
        ``joints.theta1``, ``points.A1.x``, ``zmp_x``, ``configuration`` (n, nq), ...), from
        the Arrow reply or the JSON document alike."""
        from stairs.planning.plan_series import read_series, series_from_document

        return read_series(self.arrow) if self.arrow is not None else series_from_document(self.result)


class PlanClient:
    """Sends plan requests to replicas found by their liveliness tokens, round robin.

    A liveliness subscriber (with history) keeps the set of live replicas current, so no
    request pays for discovery. Retries are described in :meth:`plan`; error replies that are
    not retried raise :class:`ServiceError`.

    Args:
        timeout: seconds to wait for one replica's final reply.
        discovery_timeout: seconds to wait for a first replica to appear.
        busy_wait: most seconds to keep retrying while every replica answers ``overload`` or
            ``shutting_down`` (waits of 0.05 s doubling to 1 s between rounds).
    """

    def __init__(
        self,
        session: zenoh.Session,
        prefix: str = "stairs",
        timeout: float = 120.0,
        discovery_timeout: float = 3.0,
        busy_wait: float = 30.0,
    ) -> None:
        self.session = session
        self.prefix = prefix
        self.timeout = timeout
        self.discovery_timeout = discovery_timeout
        self.busy_wait = busy_wait
        self._counter = itertools.count()
        self._alive: set[str] = set()
        self._changed = threading.Condition()
        self._subscriber = session.liveliness().declare_subscriber(f"{prefix}/alive/*", self._on_token, history=True)

    def __enter__(self) -> PlanClient:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Stop following the replicas' liveliness."""
        self._subscriber.undeclare()

    def _on_token(self, sample: zenoh.Sample) -> None:
        replica = str(sample.key_expr).rsplit("/", 1)[-1]
        with self._changed:
            if sample.kind == zenoh.SampleKind.PUT:
                self._alive.add(replica)
            else:
                self._alive.discard(replica)
            self._changed.notify_all()

    def replicas(self) -> list[str]:
        """Ids of the replicas alive now, sorted; waits briefly for a first one to appear."""
        with self._changed:
            self._changed.wait_for(lambda: bool(self._alive), timeout=self.discovery_timeout)
            return sorted(self._alive)

    def wait_for_replicas(self, count: int, timeout: float) -> list[str]:
        """Block until at least ``count`` replicas are alive or ``timeout`` [s] passes; the ids."""
        with self._changed:
            self._changed.wait_for(lambda: len(self._alive) >= count, timeout=timeout)
            return sorted(self._alive)

    def info(self, replica: str | None = None) -> dict[str, Any]:
        """``<prefix>/info`` of one replica (any when None)."""
        key = f"{self.prefix}/info" if replica is None else f"{self.prefix}/replica/{replica}/info"
        for reply in self.session.get(key, timeout=10.0):
            if reply.ok is not None:
                return dict(json.loads(reply.ok.payload.to_bytes()))
        raise NoFinalReply(None, f"no answer from {key}")

    def plan(self, request: dict[str, Any], attempts: int = 3) -> ServiceResult:
        """Plan ``request`` (the same JSON as ``stairs plan --config``) on some replica.

        After ``overload`` or ``shutting_down`` the next replica at once, and when every live
        replica answered so, again after a wait, for up to ``busy_wait`` seconds; these do not
        count against ``attempts``. Otherwise up to ``attempts`` queries: after ``internal``
        another replica, once; after this client's timeout the same replica if it is still
        alive (the replica joins the identical request to the one it is still planning, so
        nothing is planned twice); after a replica vanished mid-request another one.
        """
        payload = json.dumps(request).encode()
        tried: list[str] = []
        busy: set[str] = set()  # answered overload or shutting_down since the last wait
        last_error: ServiceError | None = None
        again: str | None = None  # a replica still planning this request after our timeout
        internal_retried = False
        queries, delay, give_up = 0, 0.05, time.monotonic() + self.busy_wait
        while queries < attempts:
            everyone = self.replicas()
            if again is not None and again in everyone:
                replica = again
            else:
                free = [r for r in everyone if r not in busy]
                fresh = [r for r in free if r not in tried] or free
                if not fresh:
                    if not busy or time.monotonic() + delay > give_up:
                        break
                    time.sleep(delay)  # every replica is busy: back off, then a new round
                    delay, busy = min(2.0 * delay, 1.0), set()
                    continue
                replica = fresh[next(self._counter) % len(fresh)]
            again = None
            tried.append(replica)
            try:
                outcome = self._ask(replica, payload)
            except ServiceError as err:
                last_error = err
                if err.code in RETRY_ELSEWHERE:
                    busy.add(replica)
                    continue
                if err.code == "internal" and not internal_retried:
                    internal_retried, queries = True, queries + 1
                    continue
                raise
            queries += 1
            if isinstance(outcome, tuple):
                result, recording, arrow = outcome
                return ServiceResult(result, recording, replica, len(tried), arrow)
            if outcome == "timeout":
                again = replica
        if last_error is not None:
            raise last_error
        raise NoFinalReply(None, f"no final reply after trying replicas {tried or 'none (none alive)'}")

    def _ask(self, replica: str, payload: bytes) -> tuple[dict[str, Any], bytes | None, bytes | None] | str:
        """The final result, recording and Arrow series, or why there is none: "timeout" (zenoh's
        own error reply: this client gave up waiting) or "ended" (the stream closed without a
        final reply)."""
        key = f"{self.prefix}/replica/{replica}/plan"
        recording = arrow = None
        replies = self.session.get(
            key,
            payload=payload,
            consolidation=zenoh.ConsolidationMode.NONE,
            timeout=self.timeout,
            # Replies take the query's congestion control: with zenoh's default (drop after 1 ms
            # in a full transmit queue) final replies queued behind a 31 MB result were lost.
            congestion_control=zenoh.CongestionControl.BLOCK,
        )
        for reply in replies:
            if reply.err is not None:
                try:
                    body = json.loads(reply.err.payload.to_bytes())
                except (json.JSONDecodeError, UnicodeDecodeError):
                    return "timeout"  # zenoh's own error: no final reply from this replica in time
                if not isinstance(body, dict):
                    return "timeout"
                raise ServiceError(body.get("code", "internal"), body.get("message", ""), body.get("field"), replica)
            sample = reply.ok
            if sample is None:
                continue
            if str(sample.encoding) == RRD_ENCODING:
                recording = sample.payload.to_bytes()
                continue
            if str(sample.encoding) == ARROW_ENCODING:
                arrow = sample.payload.to_bytes()
                continue
            body = json.loads(sample.payload.to_bytes())
            if body.get("final") is True:
                return body, recording, arrow
        return "ended"  # the replica died or withdrew mid-request
