"""Training of the amortised IK's network (torch): one network per leg geometry that maps any
reachable ankle target to joint angles. Answering with it is numpy's
(:mod:`stairs.ik.workspace_weights`)."""

from __future__ import annotations

import math

import torch
from torch import nn

from stairs.ik.tanh_mlp import TanhMLP
from stairs.ik.workspace_weights import HIP_RANGE, KNEE_RANGE, OFFSET
from stairs.robot.parameters import LegGeometry

__all__ = ["WorkspaceNetwork"]

_WIDTH = 32
_TRAIN_STEPS = 2000
_BATCH = 1024


class WorkspaceNetwork(nn.Module):
    """3-32-32-2 tanh MLP: hip-relative ankle target to (thigh, knee) angles.

    Inputs are the target and its distance from the hip, scaled by the leg's reach. Trained
    without any joint-angle labels: targets are drawn over the workspace (the image of
    HIP_RANGE x KNEE_RANGE under eq. 26-27) and the loss is their forward-kinematics error, as in
    the paper's per-instant networks, plus a penalty on negative knees that rules out the
    backward branch (which the FK loss alone cannot tell apart). Near a straight knee the FK
    loss hardly depends on the knee angle, so the guess is rough there (up to ~0.2 rad); the
    Gauss-Newton refinement that follows is what makes it exact. Runs in float32: it only
    guesses.
    """

    def __init__(self, leg: LegGeometry) -> None:
        super().__init__()
        self.leg = leg
        self.body = nn.Sequential(
            nn.Linear(3, _WIDTH), nn.Tanh(), nn.Linear(_WIDTH, _WIDTH), nn.Tanh(), nn.Linear(_WIDTH, 2)
        )

    def forward(self, targets: torch.Tensor) -> torch.Tensor:
        """(n, 2) hip-relative targets in [m] -> (n, 2) thigh and knee angles in [rad] (float32)."""
        t = targets.to(torch.float32) / self.leg.reach
        out = self.body(torch.cat([t, torch.linalg.vector_norm(t, dim=1, keepdim=True)], dim=1))
        # Offsets put an untrained network at a hanging leg with a bent knee.
        return out + torch.tensor(OFFSET, dtype=out.dtype, device=out.device)

    def weights(self) -> TanhMLP:
        """The trained network as numpy arrays (what the cache keeps and the solver runs)."""
        return TanhMLP.from_layers([self.body[0], self.body[2], self.body[4]], offset=OFFSET)

    def ankle(self, angles: torch.Tensor) -> torch.Tensor:
        """Eq. 26-27 in torch: (n, 2) angles in [rad] -> hip-relative ankles in [m]."""
        hip, shank = angles[:, 0], angles[:, 0] + angles[:, 1]
        x = self.leg.thigh * torch.cos(hip) + self.leg.shank * torch.cos(shank)
        z = -(self.leg.thigh * torch.sin(hip) + self.leg.shank * torch.sin(shank))
        return torch.stack([x, z], dim=1)

    def sample_targets(self, n: int, generator: torch.Generator) -> torch.Tensor:
        """(n, 2) targets spread over the workspace, in [m]."""
        u = torch.rand(n, 2, generator=generator)
        angles = torch.stack(
            [
                HIP_RANGE[0] + (HIP_RANGE[1] - HIP_RANGE[0]) * u[:, 0],
                KNEE_RANGE[0] + (KNEE_RANGE[1] - KNEE_RANGE[0]) * u[:, 1],
            ],
            dim=1,
        )
        return self.ankle(angles)

    def fit(self, seed: int) -> float:
        """Train on the FK loss only; returns the final mean ankle error in [m]."""
        generator = torch.Generator().manual_seed(seed)
        for p in self.parameters():  # reproducible initial weights, independent of global state
            with torch.no_grad():
                bound = 1.0 / math.sqrt(p.shape[-1]) if p.dim() > 1 else 0.1
                p.copy_((torch.rand(p.shape, generator=generator) * 2.0 - 1.0) * bound)
        optimiser = torch.optim.Adam(self.parameters(), lr=1e-2)
        schedule = torch.optim.lr_scheduler.CosineAnnealingLR(optimiser, _TRAIN_STEPS, eta_min=1e-5)
        error = torch.tensor(0.0)
        for _ in range(_TRAIN_STEPS):
            targets = self.sample_targets(_BATCH, generator)
            angles = self(targets)
            error = ((self.ankle(angles) - targets) ** 2).sum(dim=1)
            backward_knee = torch.relu(-angles[:, 1]) ** 2
            optimiser.zero_grad()
            (error.mean() / self.leg.reach**2 + backward_knee.mean()).backward()
            optimiser.step()
            schedule.step()
        return float(error.detach().sqrt().mean())
