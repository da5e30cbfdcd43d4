"""The answers a replica gave lately, kept for a retry that arrives just after them."""

from __future__ import annotations

import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["Answer", "RecentAnswers"]


@dataclass(frozen=True)
class Answer:
    """What a plan's queries were answered with.

    Attributes:
        failure: the error payload (JSON), or None for a plan.
        result: the result document (JSON); None with a failure.
        recording: the Rerun recording, where one was asked.
        series: the Arrow series, where they were asked.
    """

    failure: bytes | None
    result: bytes | None = None
    recording: bytes | None = None
    series: bytes | None = None

    @property
    def size(self) -> int:
        """Bytes held."""
        return sum(len(p) for p in (self.failure, self.result, self.recording, self.series) if p is not None)


class RecentAnswers:
    """Answers by request fingerprint for ``ttl_s`` seconds, at most ``max_bytes`` in all
    (the oldest go first), so that a client whose query timed out as its answer was sent gets
    that answer on its retry instead of a second plan. Not thread-safe: the server holds its
    lock around every call.
    """

    def __init__(self, ttl_s: float, max_bytes: int, clock: Callable[[], float] = time.monotonic) -> None:
        if not ttl_s >= 0.0 or max_bytes < 0:
            raise ValueError(f"ttl_s and max_bytes must be >= 0, got {ttl_s!r} and {max_bytes!r}")
        self.ttl_s = ttl_s
        self.max_bytes = max_bytes
        self._clock = clock
        self._answers: OrderedDict[str, tuple[float, Answer]] = OrderedDict()
        self._bytes = 0

    def __len__(self) -> int:
        self._expire()
        return len(self._answers)

    def put(self, key: str, answer: Answer) -> None:
        """Keep ``answer`` for ``key`` (replacing an older one); one larger than ``max_bytes``
        is not kept."""
        self._drop(key)
        if answer.size > self.max_bytes or self.ttl_s == 0.0:
            return
        self._answers[key] = (self._clock(), answer)
        self._bytes += answer.size
        while self._bytes > self.max_bytes:
            self._drop(next(iter(self._answers)))

    def get(self, key: str) -> Answer | None:
        """The answer kept for ``key``, None where there is none or it is older than ``ttl_s``."""
        self._expire()
        found = self._answers.get(key)
        return found[1] if found is not None else None

    def _expire(self) -> None:
        now = self._clock()
        while self._answers:
            key, (at, _) = next(iter(self._answers.items()))
            if now - at <= self.ttl_s:
                break
            self._drop(key)

    def _drop(self, key: str) -> None:
        found = self._answers.pop(key, None)
        if found is not None:
            self._bytes -= found[1].size
