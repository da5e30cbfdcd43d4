"""Gauss-Newton refinement of 2-link leg angles on the exact forward kinematics."""

from __future__ import annotations

import torch

from robot.parameters import LegGeometry

__all__ = ["TOLERANCE", "refine"]

TOLERANCE = 1e-12
"""A sample counts as refined once its ankle error is under this, in [m]."""


def refine(
    hip: torch.Tensor, knee: torch.Tensor, targets: torch.Tensor, leg: LegGeometry, steps: int
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
    """At most ``steps`` Gauss-Newton steps on eq. 26-27 for every sample at once.

    For this square system a Gauss-Newton step is the Newton step ``J^-1 e``, solved in closed
    form. With ``a = l1 sin t1``, ``b = l2 sin(t1 + t2)``, ``c = l1 cos t1``, ``d = l2 cos(t1 + t2)``
    the ankle is ``(c + d, -(a + b))`` and ``J = [[-(a + b), -b], [-(c + d), -d]]``, so
    ``det J = -l1 l2 sin t2``: well defined away from a straight knee, and quadratically
    convergent from a guess on the right branch. Written with as few tensor operations as
    possible, because on large batches each one is a pass over memory.

    Args:
        hip, knee: (n,) initial angles in [rad] (not modified).
        targets: (n, 2) hip-relative ankle targets in [m].
        steps: most refinement steps; all samples stop together once all are refined.

    Returns:
        hip, knee in [rad], residual (n,) in [m], and the steps each sample needed.
    """
    hip, knee = hip.clone(), knee.clone()
    tx, tz = targets[:, 0], targets[:, 1]
    taken = torch.zeros_like(hip, dtype=torch.int64)
    for k in range(steps + 1):
        shank = hip + knee
        a, c = leg.thigh * torch.sin(hip), leg.thigh * torch.cos(hip)
        b, d = leg.shank * torch.sin(shank), leg.shank * torch.cos(shank)
        x = c + d
        z = -(a + b)
        ex, ez = tx - x, tz - z
        residual = torch.hypot(ex, ez)
        open_ = residual > TOLERANCE
        if k == steps or not bool(open_.any()):
            break
        taken += open_
        det = -(z * d + b * x)
        hip += (b * ez - d * ex) / det
        knee += (x * ex + z * ez) / det
    return hip, knee, residual, taken
