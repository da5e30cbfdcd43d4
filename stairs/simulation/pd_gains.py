"""The joint PD's gains the simulation's motors and its controller share, from each joint's
torque limit."""

from __future__ import annotations

__all__ = ["DAMPING_TIME", "FULL_EFFORT_ERROR", "gains"]

FULL_EFFORT_ERROR = 0.1
"""[rad] the angle error at which the PD alone asks a joint's whole ``effortLimit``: ``kp =
effortLimit / 0.1``."""

DAMPING_TIME = 0.05
"""[s] ``kd = kp * 0.05``: the PD's damping over its stiffness."""


def gains(effort: float) -> tuple[float, float]:
    """(kp [N m/rad], kd [N m s/rad]) of a joint whose torque limit is ``effort`` [N m]."""
    kp = effort / FULL_EFFORT_ERROR
    return kp, kp * DAMPING_TIME
