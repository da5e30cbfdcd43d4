"""What a 3-D check found: passed or not, the worst value against its limit, where and when."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["Verdict", "worst_ratio"]


@dataclass(frozen=True)
class Verdict:
    """One check's answer for one strategy.

    Attributes:
        check: the check's name (``contact wrench``, ``joint torques``, ``joint speeds``,
            ``toe contact``).
        passed: the worst value is within the limit.
        worst: the worst value, in ``unit``; limit: the largest the check allows.
        unit: what ``worst`` and ``limit`` measure.
        sample: the sample of the worst value (the plan's index); time: its time [s].
        where: the joint or leg it is at ("" where it is the whole body).
        what: one sentence saying what the worst value means.
    """

    check: str
    passed: bool
    worst: float
    limit: float
    unit: str
    sample: int
    time: float
    where: str
    what: str

    def warning(self, strategy: str) -> str:
        """The warning a failed check gives, naming the check, the sample and the time."""
        at = f" ({self.where})" if self.where else ""
        return (
            f"{strategy}: 3-D check '{self.check}' fails at t = {self.time:.4f} s (sample {self.sample}){at}: "
            f"{self.what}"
        )

    def as_dict(self) -> dict[str, Any]:
        return {
            "passed": self.passed, "worst": self.worst, "limit": self.limit, "unit": self.unit,
            "sample": self.sample, "t": self.time, "where": self.where,
        }  # fmt: skip


def worst_ratio(
    check: str, ratio: np.ndarray, samples: np.ndarray, times: np.ndarray, joints: tuple[str, ...], unit: str,
    what: Callable[[int, int, float], str],
) -> Verdict:  # fmt: skip
    """The verdict of a per-joint ratio to a limit of 1 (rows ``samples`` at ``times`` [s]):
    the largest, where, when; ``what(row, joint, worst)`` says it in words."""
    row, joint = (int(i) for i in np.unravel_index(int(np.argmax(ratio)), ratio.shape))
    worst = float(ratio[row, joint])
    return Verdict(
        check=check, passed=worst <= 1.0, worst=worst, limit=1.0, unit=unit, sample=int(samples[row]),
        time=float(times[row]), where=joints[joint], what=what(row, joint, worst),
    )  # fmt: skip
