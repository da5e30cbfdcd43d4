"""Check: every joint torque within the model's ``effortLimit``."""

from __future__ import annotations

from stairs.simulation.checks.verdict import Verdict, worst_ratio
from stairs.simulation.plan_dynamics import PlanDynamics

__all__ = ["joint_torques"]


def joint_torques(dynamics: PlanDynamics) -> Verdict:
    """The largest torque over its limit (RNEA with the contact forces of the QP)."""
    d = dynamics
    return worst_ratio(
        "joint torques", d.torque_ratio, d.index, d.t, d.joints, "x effortLimit",
        lambda row, j, worst: (
            f"{abs(d.torques[row, j]):.1f} N m asked of a {d.effort[j]:.1f} N m limit ({worst:.2f} of it)"
        ),
    )  # fmt: skip
