"""A learned first guess for a real robot's leg: sole pose in the root frame to the leg's joints."""

from __future__ import annotations

import hashlib
import math

import numpy as np
import torch
from torch import nn

from stairs.ik.network_cache import NetworkCache
from stairs.robot.leg_chain import LegChain

__all__ = ["SAGITTAL_SPAN", "LegSeedNetwork"]

SAGITTAL_SPAN = 1.6
"""Half-width of the trained range of the hip, knee and ankle pitch joints about the crouch, in
[rad] (within the joint limits): the stair descents planned use up to 1.5 rad from it."""

_WIDTH = 64
_TRAIN_STEPS = 2000
_BATCH = 4096
_SAMPLES = 200_000
_VERSION = 1  # bump when the architecture or the training changes: old cache files stop matching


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
            nn.Linear(9, _WIDTH), nn.Tanh(), nn.Linear(_WIDTH, _WIDTH), nn.Tanh(), nn.Linear(_WIDTH, joints)
        )
        self.register_buffer("mean", torch.zeros(9))
        self.register_buffer("scale", torch.ones(9))

    def forward(self, features: torch.Tensor) -> torch.Tensor:
        return self.body((features - self.mean) / self.scale)

    def guess(self, poses: np.ndarray) -> np.ndarray:
        """(m, k) joint guesses [rad] for sole poses (m, 4, 4) in the root frame."""
        with torch.no_grad():
            out = self(torch.as_tensor(_features(poses), dtype=torch.float32))
        return out.double().numpy()

    def fit(self, chain: LegChain, low: np.ndarray, high: np.ndarray, seed: int) -> float:
        """Train on FK of joints uniform in [low, high] (k,) [rad]; returns the final RMS joint
        error [rad] on the last batch."""
        generator = torch.Generator().manual_seed(seed)
        rng = np.random.default_rng(seed)
        q = rng.uniform(low, high, (_SAMPLES, low.size))
        rotation, position, _, _ = chain.forward(np.tile(np.eye(4), (_SAMPLES, 1, 1)), q)
        poses = np.zeros((_SAMPLES, 4, 4))
        poses[:, :3, :3], poses[:, :3, 3] = rotation, position
        x = torch.as_tensor(_features(poses), dtype=torch.float32)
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

    @staticmethod
    def key(chain: LegChain, low: np.ndarray, high: np.ndarray, seed: int) -> str:
        """Cache key: a hash of everything the trained weights depend on."""
        digest = hashlib.sha256()
        for array in (chain.placements, chain.axes, low, high):
            digest.update(np.ascontiguousarray(array, dtype=np.float64).tobytes())
        # torch's version too: another release may train other weights from the same seed.
        digest.update(f"seed={seed};version={_VERSION};width={_WIDTH};torch={torch.__version__}".encode())
        return "leg-seed-" + digest.hexdigest()[:32]

    @classmethod
    def for_chain(cls, chain: LegChain, low: np.ndarray, high: np.ndarray, seed: int = 0) -> LegSeedNetwork:
        """The trained network of this leg and range: from memory, from the disk cache, or
        trained now (about 6 s per leg on this project's 2-core machine) and cached."""
        key = cls.key(chain, low, high, seed)
        net = NetworkCache.current().get_or_train(key, lambda: cls(low.size), lambda n: n.fit(chain, low, high, seed))
        return net.eval()


def _features(poses: np.ndarray) -> np.ndarray:
    """(m, 9): position [m] and the first two columns of the rotation."""
    return np.concatenate([poses[:, :3, 3], poses[:, :3, 0], poses[:, :3, 1]], axis=1)
