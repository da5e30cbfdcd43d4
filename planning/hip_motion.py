"""Hip trajectory of a whole descent for one strategy: pendulum x, curve z, and the ZMP."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planning.gait import Step
from planning.hip import HipCurve
from planning.stairs import Stairs
from planning.timing import Timing
from planning.zmp import PendulumSegment

__all__ = ["HipMotion", "HipPose"]


@dataclass(frozen=True)
class HipPose:
    """Where the hip rests between steps, relative to the stance foot.

    Attributes:
        forward: hip x minus the stance ankle x, in [m].
        height: hip z minus the stance tread z, in [m] (the adaptive hip height).
    """

    forward: float
    height: float


@dataclass(frozen=True)
class HipMotion:
    """Hip positions and ZMP at every sample, and the curves and segments that made them.

    Attributes:
        hip: (n, 2) hip [x, z] in [m].
        zmp: (n,) ZMP x of the one-mass model, in [m].
        curves: one hip curve per step that moves the hip (None for a step that holds it).
        segments: one pendulum segment per step that moves the hip (None likewise).
    """

    hip: np.ndarray
    zmp: np.ndarray
    curves: tuple[HipCurve | None, ...]
    segments: tuple[PendulumSegment | None, ...]

    @classmethod
    def plan(
        cls,
        t: np.ndarray,
        steps: list[Step],
        stairs: Stairs,
        timing: Timing,
        pose: HipPose,
        strategy: type[HipCurve],
    ) -> HipMotion:
        """Each step moves the hip from rest over one stance foot to rest over the next.

        During [0, t_stop] hip x follows the rest-to-rest pendulum segment and hip z the
        strategy's curve z(x); during [t_stop, t3] and after the last step the hip holds.
        A step whose stance foot does not change (the first) holds the hip throughout.
        """
        n = t.size
        hip = np.empty((n, 2))
        zmp = np.empty(n)
        period = timing.t3
        index = np.minimum((t // period).astype(int), len(steps))
        tau = t - index * period

        def rest(step: Step) -> tuple[float, float]:
            foot = stairs.ankle(step.stance_tread)
            return float(foot[0] + pose.forward), float(foot[1] + pose.height)

        curves: list[HipCurve | None] = []
        segments: list[PendulumSegment | None] = []
        previous = rest(steps[0])
        for step in steps:
            end = rest(step)
            mask = index == step.index - 1
            if end == previous:
                hip[mask] = end
                zmp[mask] = end[0]
                curves.append(None)
                segments.append(None)
                continue
            # The pendulum height is the hip's height above the new stance tread at the start.
            height = previous[1] - float(stairs.ankle(step.stance_tread)[1])
            segment = PendulumSegment.rest_to_rest(previous[0], end[0], height, timing.t_stop)
            curve = strategy(previous, end)
            moving = mask & (tau < timing.t_stop)
            x = segment.position(tau[moving])
            hip[moving, 0] = x
            hip[moving, 1] = curve.height(x)
            zmp[moving] = segment.zmp(tau[moving])
            holding = mask & ~moving
            hip[holding] = end
            zmp[holding] = end[0]
            curves.append(curve)
            segments.append(segment)
            previous = end
        settle = index == len(steps)
        hip[settle] = previous
        zmp[settle] = previous[0]
        return cls(hip, zmp, tuple(curves), tuple(segments))
