"""Amortised neural IK: one trained network per leg, one forward pass, then Gauss-Newton."""

from __future__ import annotations

import numpy as np
import torch

from stairs.exceptions import NoSolutionFound
from stairs.ik.gauss_newton import refine
from stairs.ik.ik_solver import IKSolution, IKSolver
from stairs.ik.neural_ik import default_device
from stairs.ik.workspace_network import HIP_RANGE, KNEE_RANGE, WorkspaceNetwork
from stairs.robot.parameters import LegGeometry

__all__ = ["AmortisedIK"]

REFINE_STEPS = 40
"""Most Gauss-Newton steps after the network's guess: 3-5 in the workspace; a knee within
0.01 rad of straight takes ~11, an exactly straight one ~19 (all samples stop together once
every one is refined)."""

ACCURACY = 1e-9
"""Largest accepted ankle error after refinement, in [m]."""


class AmortisedIK(IKSolver):
    """The network of :class:`WorkspaceNetwork` guesses, exact FK refines.

    The network is trained once per leg geometry and seed and cached on disk, so a plan costs
    one forward pass and a few vectorised Newton steps.

    Args:
        seed: seeds the network's training.
        device: torch device; None picks CUDA when available, else the CPU.
    """

    name = "neural-amortised"

    def __init__(self, seed: int = 0, device: torch.device | str | None = None) -> None:
        self.seed = seed
        self.device = torch.device(device) if device is not None else default_device()

    def solve(self, targets: np.ndarray, leg: LegGeometry, leg_index: int) -> IKSolution:
        targets = self.as_targets(targets)
        self.check_reach(targets, leg, leg_index)
        if not len(targets):
            return self.empty()
        net = WorkspaceNetwork.for_leg(leg, self.seed, self.device)
        x = torch.as_tensor(targets, dtype=torch.float64, device=self.device)
        with torch.no_grad():
            guess = net(x).to(torch.float64)
        hip, knee, residual, steps = refine(guess[:, 0], guess[:, 1], x, leg, REFINE_STEPS)
        hip_np, knee_np = self.wrap(hip.cpu().numpy()), self.wrap(knee.cpu().numpy())
        residual_np = residual.cpu().numpy()
        bad = ~(residual_np <= ACCURACY) | (knee_np < 0.0)  # NaN is bad too
        if np.any(bad):
            k = int(np.argmax(bad))
            raise NoSolutionFound(
                self.name,
                leg_index,
                k,
                f"refinement ended {residual_np[k]:.3g} m from the target with knee {knee_np[k]:.4f} rad; the network "
                f"is trained for thigh angles in [{HIP_RANGE[0]:g}, {HIP_RANGE[1]:g}] rad and knee angles in "
                f"[{KNEE_RANGE[0]:g}, {KNEE_RANGE[1]:g}] rad",
            )
        return IKSolution(hip_np, knee_np, residual_np, steps.cpu().numpy(), np.ones(len(targets), dtype=bool))
