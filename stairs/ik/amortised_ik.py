"""Amortised neural IK: one trained network per leg, one forward pass, then Gauss-Newton."""

from __future__ import annotations

import numpy as np

from stairs.exceptions import NoSolutionFound
from stairs.ik.gauss_newton import refine
from stairs.ik.ik_solver import IKSolution, IKSolver
from stairs.ik.workspace_weights import HIP_RANGE, KNEE_RANGE, guess, workspace_weights
from stairs.robot.parameters import LegGeometry

__all__ = ["AmortisedIK"]

REFINE_STEPS = 40
"""Most Gauss-Newton steps after the network's guess: 3-5 in the workspace; a knee within
0.01 rad of straight takes ~11, an exactly straight one ~19 (all samples stop together once
every one is refined)."""

ACCURACY = 1e-9
"""Largest accepted ankle error after refinement, in [m]."""


class AmortisedIK(IKSolver):
    """The network of :class:`~stairs.ik.workspace_network.WorkspaceNetwork` guesses, exact FK
    refines.

    The network is trained once per leg geometry and seed (torch, on the CPU) and cached on
    disk as arrays, so a plan costs one numpy forward pass and a few vectorised Newton steps,
    and imports no torch once the network is cached.

    Args:
        seed: seeds the network's training.
    """

    name = "neural-amortised"

    def __init__(self, seed: int = 0) -> None:
        self.seed = seed

    def solve(self, targets: np.ndarray, leg: LegGeometry, leg_index: int) -> IKSolution:
        targets = self.as_targets(targets)
        self.check_reach(targets, leg, leg_index)
        if not len(targets):
            return self.empty()
        hip0, knee0 = guess(workspace_weights(leg, self.seed), targets, leg)
        hip, knee, residual, steps = refine(hip0, knee0, targets, leg, REFINE_STEPS)
        hip, knee = self.wrap(hip), self.wrap(knee)
        bad = ~(residual <= ACCURACY) | (knee < 0.0)  # NaN is bad too
        if np.any(bad):
            k = int(np.argmax(bad))
            raise NoSolutionFound(
                self.name,
                leg_index,
                k,
                f"refinement ended {residual[k]:.3g} m from the target with knee {knee[k]:.4f} rad; the network "
                f"is trained for thigh angles in [{HIP_RANGE[0]:g}, {HIP_RANGE[1]:g}] rad and knee angles in "
                f"[{KNEE_RANGE[0]:g}, {KNEE_RANGE[1]:g}] rad",
            )
        return IKSolution(hip, knee, residual, steps, np.ones(len(targets), dtype=bool))
