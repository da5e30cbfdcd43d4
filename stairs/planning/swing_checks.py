"""The planar checks of a swinging foot against the stairs: which segments it may touch, and its clearance."""

from __future__ import annotations

import numpy as np

from stairs.exceptions import CollisionError
from stairs.planning.feet import AIRBORNE, FeetTrajectory
from stairs.planning.gait import Step
from stairs.planning.planar_clearance import foot_clearance
from stairs.planning.stairs import Stairs

__all__ = ["IK_ALLOWANCE", "foot_clearances", "ignore_masks"]

IK_ALLOWANCE = 1e-5
"""Largest IK residual, in [m], that the collision checks forgive (the paper's network threshold)."""


def ignore_masks(feet: FeetTrajectory, steps: list[Step], t: np.ndarray, period: float, segments: int) -> np.ndarray:
    """(2, n, segments): per leg and sample, the outline segments a swinging foot may touch by
    design (the treads it leaves from and lands on)."""
    step_of = np.minimum((t // period).astype(int), len(steps)) + 1
    ignore = np.zeros((2, t.size, segments), dtype=bool)
    for leg in (1, 2):
        airborne = feet.contact[leg - 1] == AIRBORNE
        for step in steps:
            if step.swing_leg == leg:
                rows = np.flatnonzero(airborne & (step_of == step.index))
                ignore[leg - 1][np.ix_(rows, np.array([2 * step.swing_from, 2 * step.swing_to]))] = True
    return ignore


def foot_clearances(
    points: dict[str, np.ndarray],
    feet: FeetTrajectory,
    stairs: Stairs,
    ignore: np.ndarray,
    t: np.ndarray,
    ik_residual: np.ndarray,
) -> np.ndarray:
    """Signed clearance per leg and sample; raises CollisionError on penetration.

    A foot resting on a tread sits within its IK residual of it (1e-5 m for the paper's
    networks), so only penetration deeper than that residual, and never more than
    IK_ALLOWANCE, is a collision: an unconverged sample does not excuse a deeper one.
    """
    profile = stairs.profile()
    out = np.empty((2, t.size))
    for leg in (1, 2):
        foot = np.stack([points[f"A{leg}"], points[f"S{leg}"], points[f"T{leg}"]], axis=1)
        airborne = feet.contact[leg - 1] == AIRBORNE
        out[leg - 1] = foot_clearance(
            foot, profile, stairs.surface(foot[..., 0]), ignore[leg - 1], np.flatnonzero(airborne)
        )
        depth = out[leg - 1] + np.minimum(ik_residual[leg - 1], IK_ALLOWANCE)
        worst = int(np.argmin(depth))
        if depth[worst] < -1e-9:
            raise CollisionError(leg, float(t[worst]), float(out[leg - 1, worst]))
    return out
