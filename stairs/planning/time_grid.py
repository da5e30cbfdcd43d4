"""The plan's sample times: one rule for the planner, its caps and the service's limits."""

from __future__ import annotations

from typing import Protocol

import numpy as np

__all__ = ["StepTimes", "descent_duration", "sample_count", "sample_times"]


class StepTimes(Protocol):
    """A step's timing as far as the grid needs it (the planner's ``Timing``, the request's
    ``timing``): ``t2`` the lift-off and ``t3`` the step's end, in [s] from its start."""

    @property
    def t2(self) -> float: ...

    @property
    def t3(self) -> float: ...


def descent_duration(steps: int, timing: StepTimes) -> float:
    """[s] how long a descent of ``steps`` rises lasts: a step per rise and the last foot's
    (``steps + 1`` swings of ``timing.t3``), then the closing double support (``timing.t2``)."""
    return (steps + 1) * timing.t3 + timing.t2


def sample_count(steps: int, timing: StepTimes, rate_hz: float) -> int:
    """How many samples one strategy's plan has at ``rate_hz`` [Hz]: both ends included,
    :func:`sample_times`'s size."""
    return round(descent_duration(steps, timing) / (1.0 / rate_hz)) + 1


def sample_times(steps: int, timing: StepTimes, rate_hz: float) -> np.ndarray:
    """(n,) the sample times [s], ``1 / rate_hz`` apart from 0 to the descent's end (rounded to
    the nearest sample)."""
    return np.arange(sample_count(steps, timing, rate_hz)) * (1.0 / rate_hz)
