"""Check: the 6-D contact wrench inside the cone of the touching points' friction pyramids."""

from __future__ import annotations

import numpy as np

from stairs.simulation.checks.verdict import Verdict
from stairs.simulation.plan_dynamics import PlanDynamics

__all__ = ["HELP_TOLERANCE", "contact_wrench"]

HELP_TOLERANCE = 1e-3
"""Outside help (:attr:`PlanDynamics.help_ratio`) below which the feet make the motion: a
thousandth of the weight, or its moment over a millimetre (the QP's own round-off is 1e-6)."""


def contact_wrench(dynamics: PlanDynamics) -> Verdict:
    """The most outside help the motion needs: the wrench no contact forces inside the friction
    pyramids give (force over the weight, moment over the weight times 1 m)."""
    help_ratio = dynamics.help_ratio
    row = int(np.argmax(help_ratio))
    missing = dynamics.missing[row]
    axis = "xy"[int(np.argmax(np.abs(missing[3:5])))]  # the moment it lacks: about x (sideways) or y
    return Verdict(
        check="contact wrench", passed=bool(help_ratio[row] <= HELP_TOLERANCE), worst=float(help_ratio[row]),
        limit=HELP_TOLERANCE, unit="x weight", sample=int(dynamics.index[row]), time=float(dynamics.t[row]), where="",
        what=(
            f"the soles' contact points cannot make the motion's wrench: {np.linalg.norm(missing[:3]):.1f} N "
            f"({np.linalg.norm(missing[:3]) / dynamics.weight * 100:.2f} % of the weight) and "
            f"{np.linalg.norm(missing[3:]):.1f} N m (about {axis}, around the contacts' centre) would have to come "
            f"from elsewhere, at {np.mean(help_ratio > HELP_TOLERANCE) * 100:.0f} % of the samples checked"
        ),
    )  # fmt: skip
