"""Check: a foot planned on a tread touches it with its own collision geometry, not floating."""

from __future__ import annotations

import numpy as np

from stairs.simulation.checks.verdict import Verdict
from stairs.simulation.foot_contacts import CONTACT_TOLERANCE
from stairs.simulation.plan_dynamics import PlanDynamics

__all__ = ["toe_contact"]


def toe_contact(dynamics: PlanDynamics) -> Verdict:
    """The largest gap [m] between a foot planned in contact and the tread under it (a pivot
    about the bounding box's toe edge where the real toe is rounded floats; a foot below the
    tread sinks), :data:`CONTACT_TOLERANCE` allowed."""
    gap = np.abs(np.nan_to_num(dynamics.touch_gap, nan=0.0))
    row, leg = np.unravel_index(int(np.argmax(gap)), gap.shape)
    signed = float(dynamics.touch_gap[row, leg]) if gap[row, leg] > 0 else 0.0
    state = "floats" if signed > 0 else "sinks"
    return Verdict(
        check="toe contact", passed=float(gap[row, leg]) <= CONTACT_TOLERANCE, worst=float(gap[row, leg]),
        limit=CONTACT_TOLERANCE, unit="m", sample=int(dynamics.index[row]), time=float(dynamics.t[row]),
        where=f"leg {leg + 1}",
        what=f"the foot planned on its tread {state} {abs(signed) * 1e3:.1f} mm from it (its collision geometry)",
    )  # fmt: skip
