"""Base of the paper's neural solvers: device, seed, reach and branch checks, the answer."""

from __future__ import annotations

import abc

import numpy as np
import torch

from stairs.exceptions import NoSolutionFound
from stairs.ik.gradient_descent import Training
from stairs.ik.ik_solver import IKSolution, IKSolver
from stairs.robot.parameters import LegGeometry

__all__ = ["BRANCH_TOLERANCE", "NeuralIK", "default_device"]

BRANCH_TOLERANCE = 1e-6
"""A knee this far below zero, in [rad], is the backward branch, not rounding at a straight knee."""


def default_device() -> torch.device:
    """CUDA when torch sees a GPU, the CPU otherwise."""
    return torch.device("cuda" if torch.cuda.is_available() else "cpu")


class NeuralIK(IKSolver):
    """Per-instant networks of Table II trained on the FK loss; subclasses choose the order.

    Args:
        seed: seeds the networks' initial weights, so answers repeat exactly.
        device: torch device; None picks CUDA when available, else the CPU.
    """

    def __init__(self, seed: int = 0, device: torch.device | str | None = None) -> None:
        self.seed = seed
        self.device = torch.device(device) if device is not None else default_device()

    @abc.abstractmethod
    def train(self, x: torch.Tensor, leg: LegGeometry, generator: torch.Generator) -> Training:
        """Train one network per target of ``x`` (n, 2) in [m]; the result is in target order."""

    @staticmethod
    def wrap_tensor(angle: torch.Tensor) -> torch.Tensor:
        """:meth:`IKSolver.wrap` for tensors: angles in [rad] brought into [-pi, pi)."""
        wrapped = torch.remainder(angle + torch.pi, 2.0 * torch.pi) - torch.pi
        return torch.where(wrapped >= torch.pi, wrapped - 2.0 * torch.pi, wrapped)

    def solve(self, targets: np.ndarray, leg: LegGeometry, leg_index: int) -> IKSolution:
        targets = self.as_targets(targets)
        self.check_reach(targets, leg, leg_index)
        if not len(targets):
            return self.empty()
        x = torch.as_tensor(targets, dtype=torch.float64, device=self.device)
        training = self.train(x, leg, torch.Generator().manual_seed(self.seed))
        angles = training.networks.angles(x).cpu().numpy()
        hip = self.wrap(angles[:, 0])
        knee = self.wrap(angles[:, 1])
        wrong = knee < -BRANCH_TOLERANCE
        if np.any(wrong):
            index = int(np.argmax(wrong))
            raise NoSolutionFound(
                self.name, leg_index, index, f"the network chose the backward knee branch (knee {knee[index]:.4f} rad)"
            )
        residual = np.linalg.norm(self.forward(hip, knee, leg) - targets, axis=-1)
        return IKSolution(hip, knee, residual, training.iterations.cpu().numpy(), training.converged.cpu().numpy())
