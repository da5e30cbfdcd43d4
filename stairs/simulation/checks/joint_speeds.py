"""Check: every joint speed within the model's ``velocityLimit``, at every sample."""

from __future__ import annotations

import numpy as np

from stairs.simulation.checks.verdict import Verdict, worst_ratio
from stairs.simulation.plan_dynamics import PlanDynamics

__all__ = ["joint_speeds"]


def joint_speeds(dynamics: PlanDynamics) -> Verdict:
    """The largest joint speed over its limit."""
    d = dynamics
    return worst_ratio(
        "joint speeds", d.speed_ratio, np.arange(d.times.size), d.times, d.joints, "x velocityLimit",
        lambda row, j, worst: (
            f"{abs(d.velocities[row, j]):.2f} rad/s asked of a {d.speed[j]:.2f} rad/s limit ({worst:.2f} of it)"
        ),
    )  # fmt: skip
