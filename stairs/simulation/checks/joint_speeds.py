"""Check: every joint speed within the model's ``velocityLimit``, at every sample."""

from __future__ import annotations

import numpy as np

from stairs.simulation.checks.verdict import Verdict
from stairs.simulation.plan_dynamics import PlanDynamics

__all__ = ["joint_speeds"]


def joint_speeds(dynamics: PlanDynamics) -> Verdict:
    """The largest joint speed over its limit."""
    ratio = dynamics.speed_ratio
    sample, joint = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    worst = float(ratio[sample, joint])
    return Verdict(
        check="joint speeds", passed=worst <= 1.0, worst=worst, limit=1.0, unit="x velocityLimit",
        sample=int(sample), time=float(dynamics.times[sample]), where=dynamics.joints[joint],
        what=(
            f"{abs(dynamics.velocities[sample, joint]):.2f} rad/s asked of a {dynamics.speed[joint]:.2f} rad/s limit "
            f"({worst:.2f} of it)"
        ),
    )  # fmt: skip
