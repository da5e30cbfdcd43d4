"""Python client of the planning service: replica discovery, spreading, retries."""

from __future__ import annotations

import itertools
import json
import threading
from dataclasses import dataclass
from typing import Any

import zenoh

from planning.exceptions import StairsError
from service.server import RRD_ENCODING

__all__ = ["NoFinalReply", "PlanClient", "ServiceError", "ServiceResult"]


class ServiceError(StairsError):
    """The service answered with an error reply.

    Attributes:
        code: "not_json", "schema", "infeasible", "limits", "overload" or "internal".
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
        attempts: how many replicas were tried.
    """

    result: dict[str, Any]
    recording: bytes | None
    replica: str
    attempts: int


class PlanClient:
    """Sends plan requests to replicas found by their liveliness tokens, round robin.

    A liveliness subscriber (with history) keeps the set of live replicas current, so no
    request pays for discovery. A request that ends without its final reply (the replica died,
    or the query timed out) is retried on another replica; error replies raise
    :class:`ServiceError` (``overload`` moves on to the next replica first).

    Args:
        timeout: seconds to wait for one replica's final reply.
        discovery_timeout: seconds to wait for a first replica to appear.
    """

    def __init__(
        self, session: zenoh.Session, prefix: str = "stairs", timeout: float = 120.0, discovery_timeout: float = 3.0
    ) -> None:
        self.session = session
        self.prefix = prefix
        self.timeout = timeout
        self.discovery_timeout = discovery_timeout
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
        """Plan ``request`` (the same JSON as ``stairs plan --config``) on some replica."""
        payload = json.dumps(request).encode()
        tried: list[str] = []
        last_error: ServiceError | None = None
        for attempt in range(1, attempts + 1):
            everyone = self.replicas()
            alive = [r for r in everyone if r not in tried] or everyone
            if not alive:
                break
            replica = alive[next(self._counter) % len(alive)]
            tried.append(replica)
            try:
                outcome = self._ask(replica, payload)
            except ServiceError as err:
                if err.code != "overload":
                    raise
                last_error = err
                continue
            if outcome is not None:
                result, recording = outcome
                return ServiceResult(result, recording, replica, attempt)
        if last_error is not None:
            raise last_error
        raise NoFinalReply(None, f"no final reply after trying replicas {tried or 'none (none alive)'}")

    def _ask(self, replica: str, payload: bytes) -> tuple[dict[str, Any], bytes | None] | None:
        key = f"{self.prefix}/replica/{replica}/plan"
        recording = None
        replies = self.session.get(
            key, payload=payload, consolidation=zenoh.ConsolidationMode.NONE, timeout=self.timeout
        )
        for reply in replies:
            if reply.err is not None:
                try:
                    body = json.loads(reply.err.payload.to_bytes())
                except (json.JSONDecodeError, UnicodeDecodeError):
                    return None  # zenoh's own error (a timeout): no final reply from this replica
                if not isinstance(body, dict):
                    return None
                raise ServiceError(body.get("code", "internal"), body.get("message", ""), body.get("field"), replica)
            sample = reply.ok
            if sample is None:
                continue
            if str(sample.encoding) == RRD_ENCODING:
                recording = sample.payload.to_bytes()
                continue
            body = json.loads(sample.payload.to_bytes())
            if body.get("final") is True:
                return body, recording
        return None  # the stream ended without a final reply
