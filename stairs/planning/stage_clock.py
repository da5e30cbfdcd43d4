"""Wall time per planning stage, the ``timing`` of every plan."""

from __future__ import annotations

import time

__all__ = ["StageClock"]


class StageClock:
    """Accumulates wall time per stage name, in [s]."""

    def __init__(self) -> None:
        self.stages: dict[str, float] = {}
        self._last = time.perf_counter()

    def lap(self, stage: str) -> None:
        now = time.perf_counter()
        self.stages[stage] = self.stages.get(stage, 0.0) + now - self._last
        self._last = now
