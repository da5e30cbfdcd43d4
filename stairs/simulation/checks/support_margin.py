"""Check: the multibody ZMP a margin inside the hull of the points where the feet touch."""

from __future__ import annotations

import numpy as np

from stairs.planning.balance import BALANCE_MARGIN
from stairs.simulation.checks.verdict import Verdict
from stairs.simulation.plan_dynamics import PlanDynamics

__all__ = ["support_margin"]


def support_margin(dynamics: PlanDynamics) -> Verdict:
    """The least distance [m] of the multibody ZMP inside the touching points' convex hull in
    x-y (:attr:`PlanDynamics.support_margin`), :data:`~stairs.planning.balance.BALANCE_MARGIN`
    asked (what the ``multibody`` balance plans for)."""
    margin = np.nan_to_num(dynamics.support_margin, nan=-np.inf)
    row = int(np.argmin(margin))
    worst = float(margin[row])
    zmp = dynamics.zmp[row]
    return Verdict(
        check="support margin", passed=worst >= BALANCE_MARGIN, worst=worst, limit=BALANCE_MARGIN, unit="m",
        sample=int(dynamics.index[row]), time=float(dynamics.t[row]), where="",
        what=(
            f"the multibody ZMP ({zmp[0]:.4f}, {zmp[1]:.4f}) m is {worst * 1e3:.1f} mm inside the feet's touching "
            f"points (asked {BALANCE_MARGIN * 1e3:.0f} mm; negative: outside)"
        ),
    )  # fmt: skip
