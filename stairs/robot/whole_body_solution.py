"""What a whole-body leg IK returns: the configurations and how near each sole came."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["WholeBodySolution"]


@dataclass(frozen=True)
class WholeBodySolution:
    """Joint trajectories of a real robot.

    Attributes:
        q: (n, nq) configurations (base pose, legs solved, other joints neutral).
        position_error: (2, n) distance of each sole frame from its target, in [m].
        rotation_error: (2, n) angle between each sole frame and its target, in [rad].
        iterations: (n,) solver iterations per sample.
    """

    q: np.ndarray
    position_error: np.ndarray
    rotation_error: np.ndarray
    iterations: np.ndarray
