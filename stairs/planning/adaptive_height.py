"""Adaptive hip height: lower the hip until the landing toe just reaches the next tread."""

from __future__ import annotations

import math

import numpy as np

from stairs.exceptions import InfeasiblePlan
from stairs.planning.gait_parameters import FootParameters, Timing
from stairs.planning.hip_motion import HipPose
from stairs.planning.stairs import Stairs
from stairs.planning.swing import lift_off
from stairs.planning.zmp import PendulumSegment
from stairs.robot.parameters import LegGeometry

__all__ = ["KNEE_LIMIT", "SQUAT_LIMIT", "adaptive_pose", "hip_ceiling"]

KNEE_LIMIT = 0.2
"""[rad] least knee flexion: the leg's joint limit at full stretch (a human knee never locks
during stair descent, and a straight knee is a kinematic singularity)."""

SQUAT_LIMIT = 0.5
"""Lowest hip height above the stance tread, as a fraction of the leg length."""


def adaptive_pose(
    stairs: Stairs, legs: tuple[LegGeometry, LegGeometry], foot: FootParameters, timing: Timing
) -> HipPose:
    """Hip rest pose between steps, from the 4-link chain toe, sole, ankle, knee, hip.

    At touch-down the landing foot has its toe tip on the new tread and its sole and toe
    links at their landing angles (sole level, toe link at theta_b; a rigid foot at theta_l
    where given); its knee is at
    :data:`KNEE_LIMIT`, the most a knee stretches. The hip x comes from the one-mass model:
    the ZMP of the rest-to-rest pendulum must stay on the stance foot at the end of double
    support (x = half a tread ahead) and as it stops the hip (it leads the hip's rest point by
    ``lead``, the most the ZMP passes it), so the hip rests midway between those bounds. The
    hip height is then the highest at which the landing leg reaches its toe-down ankle
    position, the lower over both legs.
    """
    d, h = stairs.tread, stairs.rise
    foot_length = min(leg.foot for leg in legs)
    lead = 0.0
    height = math.nan
    forward = math.nan
    # The lead depends on the pendulum height, which depends on the hip height: three passes
    # settle it to well below a micrometre.
    for _ in range(3):
        forward = 0.5 * (0.5 * d + foot_length - lead)
        heights = []
        for i, leg in enumerate(legs, start=1):
            offset = lift_off(np.array([timing.t2]), leg, foot.landing(), timing)[0][0]
            reach = leg.reach_at_knee(KNEE_LIMIT)
            dx = forward - d - float(offset[0])
            if abs(dx) >= reach:
                raise InfeasiblePlan(
                    "stairs.tread",
                    f"{d:.4f} m: leg {i} cannot reach the next tread ({abs(dx):.4f} m ahead of the hip, "
                    f"reach {reach:.4f} m)",
                )
            heights.append(math.sqrt(reach**2 - dx**2) - h + float(offset[1]))
        height = min(heights)
        check_height(height, legs, h)
        segment = PendulumSegment.rest_to_rest(0.0, d, height + h, timing.t_stop)
        lead = float(np.max(segment.zmp(np.linspace(0.0, timing.t_stop, 301)))) - d
    return HipPose(forward=forward, height=height)


def check_height(height: float, legs: tuple[LegGeometry, LegGeometry], rise: float) -> None:
    """Refuse a hip rest height below the squat limit: the rise is too high for the legs."""
    lowest = SQUAT_LIMIT * min(leg.reach for leg in legs)
    if height < lowest:
        raise InfeasiblePlan(
            "stairs.rise",
            f"{rise:.4f} m is too high for this robot: the landing toe reaches the next tread only "
            f"with the hip {height:.4f} m above the stance tread, below the squat limit {lowest:.4f} m "
            f"({SQUAT_LIMIT} of the leg length)",
        )


def hip_ceiling(hip: np.ndarray, ankle: np.ndarray, leg: LegGeometry, leg_index: int, t: np.ndarray) -> np.ndarray:
    """Highest hip z [m] at each sample for which the leg still reaches its ankle target.

    Raises InfeasiblePlan where the target is too far ahead or behind for any hip height.
    """
    reach = leg.reach_at_knee(KNEE_LIMIT)
    dx = hip[:, 0] - ankle[:, 0]
    far = np.abs(dx) >= reach
    if np.any(far):
        i = int(np.argmax(far))
        raise InfeasiblePlan(
            "stairs.tread",
            f"leg {leg_index} cannot reach its ankle target at t = {t[i]:.4f} s: it is {abs(dx[i]):.4f} m "
            f"from the hip horizontally, reach {reach:.4f} m",
        )
    return ankle[:, 1] + np.sqrt(reach**2 - dx**2)
