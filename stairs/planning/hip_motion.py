"""Hip trajectory of a whole descent for one strategy: pendulum x, curve z, and the ZMP."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from stairs.planning.gait import Step
from stairs.planning.gait_parameters import Timing
from stairs.planning.hip import HipCurve
from stairs.planning.stairs import Stairs
from stairs.planning.time_law import smoothstep
from stairs.planning.zmp import PendulumSegment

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
        curves: per step, the hip curve in step-local coordinates (from (0, 0) to (dx, -dz);
            None for a step that holds the hip).
        segments: per step, the pendulum segment in step-local x (None likewise).
        lateral: (n,) the hip's sideways position y [m] relative to its rest between the feet,
            or None: in the sagittal plane (the paper's plan, a planar robot).
    """

    hip: np.ndarray
    zmp: np.ndarray
    curves: tuple[HipCurve | None, ...]
    segments: tuple[PendulumSegment | None, ...]
    lateral: np.ndarray | None = None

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

        With ``timing.t_lower`` the height holds until then and the curve is run through in
        time over the rest of the forward motion: ``z = curve(dx w(v))`` with
        ``v = (tau - t_lower) / (t_stop - t_lower)`` and ``w`` the quintic smoothstep, whose
        first two derivatives vanish at both ends, so the height leaves its hold with a
        continuous velocity and acceleration (its jerk is bounded: C2).
        """
        n = t.size
        hip = np.empty((n, 2))
        zmp = np.empty(n)
        period = timing.t3
        index = np.minimum((t // period).astype(int), len(steps))
        tau = t - index * period
        begins = np.searchsorted(index, np.arange(len(steps) + 1), side="left")
        ends = np.searchsorted(index, np.arange(len(steps) + 1), side="right")

        def rest(step: Step) -> tuple[float, float]:
            foot = stairs.ankle(step.stance_tread)
            return float(foot[0] + pose.forward), float(foot[1] + pose.height)

        curves: list[HipCurve | None] = []
        segments: list[PendulumSegment | None] = []
        # Steps of equal geometry and sampling repeat the same motion shifted: solve each once.
        shapes: dict[tuple[float, float, float, int, float], tuple[HipCurve, PendulumSegment, np.ndarray]] = {}
        previous = rest(steps[0])
        for k, step in enumerate(steps):
            end = rest(step)
            rows = slice(begins[k], ends[k])
            if end == previous:
                hip[rows] = end
                zmp[rows] = end[0]
                curves.append(None)
                segments.append(None)
                continue
            # The pendulum height is the hip's height above the new stance tread at the start.
            height = previous[1] - float(stairs.ankle(step.stance_tread)[1])
            moving = slice(begins[k], begins[k] + int(np.searchsorted(tau[rows], timing.t_stop, side="left")))
            dx, dz = end[0] - previous[0], previous[1] - end[1]
            # The key holds where the samples fall in the step: at a rate that does not divide
            # t3 the grid shifts from step to step.
            first = float(tau[moving.start]) if moving.stop > moving.start else 0.0
            key = (round(dx, 12), round(dz, 12), round(height, 12), moving.stop - moving.start, round(first, 12))
            if key not in shapes:
                segment = PendulumSegment.rest_to_rest(0.0, dx, height, timing.t_stop)
                curve = strategy((0.0, 0.0), (dx, -dz))
                x = segment.position(tau[moving])
                lowering = timing.t_lower
                z = curve.height(x if lowering is None else _lowered(tau[moving], dx, lowering, timing.t_stop))
                shapes[key] = (curve, segment, np.stack([x, z, segment.zmp(tau[moving])], axis=1))
            curve, segment, shape = shapes[key]
            hip[moving, 0] = previous[0] + shape[:, 0]
            hip[moving, 1] = previous[1] + shape[:, 1]
            zmp[moving] = previous[0] + shape[:, 2]
            holding = slice(moving.stop, ends[k])
            hip[holding] = end
            zmp[holding] = end[0]
            curves.append(curve)
            segments.append(segment)
            previous = end
        settle = slice(begins[len(steps)], None)
        hip[settle] = previous
        zmp[settle] = previous[0]
        return cls(hip, zmp, tuple(curves), tuple(segments))


def _lowered(tau: np.ndarray, dx: float, t_lower: float, t_stop: float) -> np.ndarray:
    """Where along the curve [m] the hip is at step times ``tau`` (n,) [s] when it starts to
    lower at ``t_lower`` [s]: 0 until then, ``dx`` at ``t_stop`` [s], a quintic of time between
    (a warp of x instead crowded the lowering into the moments after ``t_lower``, where x
    still moves fast: 5.0 m/s^2 of vertical acceleration for the brachistochrone on the
    paper's stairs at ``t_lower`` 1.5 s, against 1.1 m/s^2 in time)."""
    return dx * smoothstep((tau - t_lower) / (t_stop - t_lower))
