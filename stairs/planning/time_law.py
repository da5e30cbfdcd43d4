"""Rest-to-rest time laws: the quintic that starts and ends with zero velocity and acceleration."""

from __future__ import annotations

import numpy as np

__all__ = ["smoothstep", "smoothstep_between"]


def smoothstep(u: np.ndarray) -> np.ndarray:
    """Quintic ``10u^3 - 15u^4 + 6u^5`` on u clipped to [0, 1].

    It rises from 0 to 1 with zero first and second derivatives at both ends, so a motion
    driven by it joins a rest state with bounded jerk.
    """
    v = np.clip(u, 0.0, 1.0)
    return v * v * v * (10.0 + v * (-15.0 + 6.0 * v))


def smoothstep_between(t: np.ndarray, start: float, end: float) -> np.ndarray:
    """:func:`smoothstep` of time ``t`` [s] mapped from [start, end] [s] onto [0, 1]."""
    return smoothstep((np.asarray(t, dtype=float) - start) / (end - start))
