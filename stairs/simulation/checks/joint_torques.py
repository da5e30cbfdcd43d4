"""Check: every joint torque within the model's ``effortLimit``."""

from __future__ import annotations

import numpy as np

from stairs.simulation.checks.verdict import Verdict
from stairs.simulation.plan_dynamics import PlanDynamics

__all__ = ["joint_torques"]


def joint_torques(dynamics: PlanDynamics) -> Verdict:
    """The largest torque over its limit (RNEA with the contact forces of the QP)."""
    ratio = dynamics.torque_ratio
    row, joint = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    worst = float(ratio[row, joint])
    return Verdict(
        check="joint torques", passed=worst <= 1.0, worst=worst, limit=1.0, unit="x effortLimit",
        sample=int(dynamics.index[row]), time=float(dynamics.t[row]), where=dynamics.joints[joint],
        what=(
            f"{abs(dynamics.torques[row, joint]):.1f} N m asked of a {dynamics.effort[joint]:.1f} N m limit "
            f"({worst:.2f} of it)"
        ),
    )  # fmt: skip
