"""Training of a real robot's learned first guess for a leg (torch): sole pose in the root frame
to the leg's joints. Answering with it is numpy's (:mod:`stairs.ik.leg_seed_weights`)."""

from __future__ import annotations

import math

import numpy as np
import torch
from torch import nn

from stairs.ik.leg_seed_weights import WIDTH, pose_features
from stairs.ik.tanh_mlp import TanhMLP
from stairs.robot.leg_chain import LegChain

__all__ = ["LegSeedNetwork"]

_TRAIN_STEPS = 2000
_BATCH = 4096
_SAMPLES = 200_000


class LegSeedNetwork(nn.Module):
    """9-64-64-k tanh MLP: a sole pose (position, first two rotation columns) in the leg's root
    frame to the leg's k joint angles [rad].

    Trained on the forward kinematics of joints drawn over the gait the planner asks of a leg:
    the pitch joints (hip, knee, ankle) within :data:`SAGITTAL_SPAN` of the crouch and the
    joint limits, the others at the crouch, where the planar gait keeps them. No labels are
    needed beyond the FK itself. It only guesses (about 0.02 rad from the answer); the batched
    Newton makes it exact, and a guess that does not converge is solved from a converged
    neighbour as before (``BatchedWholeBodyIK``).
    """

    mean: torch.Tensor
    scale: torch.Tensor

    def __init__(self, joints: int) -> None:
        super().__init__()
        self.body = nn.Sequential(
            nn.Linear(9, WIDTH), nn.Tanh(), nn.Linear(WIDTH, WIDTH), nn.Tanh(), nn.Linear(WIDTH, joints)
        )
        self.register_buffer("mean", torch.zeros(9))
        self.register_buffer("scale", torch.ones(9))

    def forward(self, features: torch.Tensor) -> torch.Tensor:
        return self.body((features - self.mean) / self.scale)

    def weights(self) -> TanhMLP:
        """The trained network as numpy arrays (what the cache keeps and the whole-body IK runs)."""
        return TanhMLP.from_layers([self.body[0], self.body[2], self.body[4]], self.mean, self.scale)

    def fit(self, chain: LegChain, low: np.ndarray, high: np.ndarray, seed: int) -> float:
        """Train on FK of joints uniform in [low, high] (k,) [rad]; returns the final RMS joint
        error [rad] on the last batch."""
        generator = torch.Generator().manual_seed(seed)
        rng = np.random.default_rng(seed)
        q = rng.uniform(low, high, (_SAMPLES, low.size))
        rotation, position, _, _ = chain.forward(np.tile(np.eye(4), (_SAMPLES, 1, 1)), q)
        poses = np.zeros((_SAMPLES, 4, 4))
        poses[:, :3, :3], poses[:, :3, 3] = rotation, position
        x = torch.as_tensor(pose_features(poses), dtype=torch.float32)
        y = torch.as_tensor(q, dtype=torch.float32)
        with torch.no_grad():
            self.mean.copy_(x.mean(0))
            self.scale.copy_(x.std(0) + 1e-6)
            for p in self.body.parameters():  # reproducible initial weights, independent of global state
                bound = 1.0 / math.sqrt(p.shape[-1]) if p.dim() > 1 else 0.1
                p.copy_((torch.rand(p.shape, generator=generator) * 2.0 - 1.0) * bound)
        optimiser = torch.optim.Adam(self.body.parameters(), lr=3e-3)
        schedule = torch.optim.lr_scheduler.CosineAnnealingLR(optimiser, _TRAIN_STEPS, eta_min=1e-5)
        loss = torch.tensor(0.0)
        for _ in range(_TRAIN_STEPS):
            batch = torch.randint(0, _SAMPLES, (_BATCH,), generator=generator)
            loss = ((self(x[batch]) - y[batch]) ** 2).mean()
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            schedule.step()
        return float(loss.detach().sqrt())
