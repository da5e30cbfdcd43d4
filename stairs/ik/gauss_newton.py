"""Gauss-Newton refinement of 2-link leg angles on the exact forward kinematics."""

from __future__ import annotations

import numpy as np

from stairs.robot.parameters import LegGeometry

__all__ = ["TOLERANCE", "refine"]

TOLERANCE = 1e-12
"""A sample counts as refined once its ankle error is under this, in [m]."""

DAMPING = 1e-14
"""Levenberg-Marquardt damping in [m^2]: keeps the step finite at a straight knee (det J = 0)
and is negligible elsewhere (J^T J is ~0.01-0.1 m^2)."""


def refine(
    hip: np.ndarray, knee: np.ndarray, targets: np.ndarray, leg: LegGeometry, steps: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """At most ``steps`` Gauss-Newton steps on eq. 26-27 for every sample at once.

    The step is ``(J^T J + mu I)^-1 J^T e`` in closed form for the 2x2 system, with
    ``a = l1 sin t1``, ``b = l2 sin(t1 + t2)``, ``c = l1 cos t1``, ``d = l2 cos(t1 + t2)``: the
    ankle is ``(c + d, -(a + b))`` and ``J = [[-(a + b), -b], [-(c + d), -d]]``, so
    ``det J = -l1 l2 sin t2``. Away from a straight knee this is the Newton step and converges
    quadratically from a guess on the right branch; near a straight knee convergence slows to
    linear (a knee under ~0.03 rad may need more than ``steps``), and the damping keeps the
    step finite at the singularity. A non-finite sample stays non-finite and counts as failed.
    Written with few array operations, because on large batches each one is a pass over memory.

    Args:
        hip, knee: (n,) initial angles in [rad] (not modified).
        targets: (n, 2) hip-relative ankle targets in [m].
        steps: most refinement steps; all samples stop together once all are refined.

    Returns:
        hip, knee in [rad], residual (n,) in [m], and the steps each sample needed.
    """
    hip, knee = np.array(hip, dtype=float), np.array(knee, dtype=float)
    tx, tz = targets[:, 0], targets[:, 1]
    taken = np.zeros(hip.shape, dtype=np.int64)
    for k in range(steps + 1):
        shank = hip + knee
        a, c = leg.thigh * np.sin(hip), leg.thigh * np.cos(hip)
        b, d = leg.shank * np.sin(shank), leg.shank * np.cos(shank)
        x = c + d
        z = -(a + b)
        ex, ez = tx - x, tz - z
        residual = np.hypot(ex, ez)
        residual = np.where(np.isfinite(residual), residual, np.inf)
        open_ = residual > TOLERANCE
        if k == steps or not bool(open_.any()):
            break
        taken += open_
        # J^T e and J^T J (+ mu) with J columns j1 = (z, -x) and j2 = (-b, -d).
        g1, g2 = z * ex - x * ez, -(b * ex + d * ez)
        h11 = x * x + z * z + DAMPING
        h12 = -(z * b) + x * d
        h22 = b * b + d * d + DAMPING
        det = h11 * h22 - h12 * h12
        with np.errstate(divide="ignore", invalid="ignore"):  # a non-finite sample stays non-finite
            hip = hip + (h22 * g1 - h12 * g2) / det
            knee = knee + (h11 * g2 - h12 * g1) / det
    return hip, knee, residual, taken
