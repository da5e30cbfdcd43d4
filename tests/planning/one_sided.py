"""One-sided accelerations at a knot, from the trajectory's own closed form sampled beside it."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

STEP = 2e-5
"""[s] spacing of the one-sided stencils: truncation ~STEP^2, rounding ~1e-16 / STEP^2."""


def acceleration_jump(f: Callable[[np.ndarray], np.ndarray], knot: float) -> np.ndarray:
    """|a(knot+) - a(knot-)| per column of ``f(t)`` (n, k), by second-order one-sided
    differences on each side (the left side is rest before t = 0)."""

    def one_side(x: np.ndarray) -> np.ndarray:
        # x[0] at the knot, x[1..3] one, two, three steps away from it.
        return (2 * x[0] - 5 * x[1] + 4 * x[2] - x[3]) / STEP**2

    offsets = STEP * np.arange(4)
    right = one_side(f(knot + offsets))
    # f takes times in increasing order.
    left = one_side(f(knot - offsets[::-1])[::-1]) if knot > 0.0 else np.zeros_like(right)
    return np.abs(right - left)
