"""The amortised IK's network as numpy arrays: its cache key, its inputs, its guess.

Torch-free: a plan whose network is cached imports no torch. Training, the one step that needs
torch, is :class:`~stairs.ik.workspace_network.WorkspaceNetwork`'s, imported only to train.
"""

from __future__ import annotations

import hashlib
import json
import math

import numpy as np

from stairs.disk_cache import installed_version
from stairs.ik.network_cache import NetworkCache
from stairs.ik.tanh_mlp import TanhMLP
from stairs.robot.parameters import LegGeometry

__all__ = ["HIP_RANGE", "KNEE_RANGE", "OFFSET", "VERSION", "features", "guess", "network_key", "workspace_weights"]

HIP_RANGE = (-0.5, 2.8)
"""Thigh angles of the trained workspace, in [rad] from the forward horizontal, downward positive."""

KNEE_RANGE = (0.0, 2.6)
"""Knee angles of the trained workspace, in [rad] (human branch)."""

OFFSET = (0.5 * math.pi, 1.0)
"""[rad] added to the network's output: an untrained network answers a hanging leg, knee bent."""

VERSION = 2  # bump when the architecture or the training changes: old cache files stop matching


def network_key(leg: LegGeometry, seed: int) -> str:
    """Cache key: a hash of everything the trained weights depend on (torch's version too: another
    release may train other weights from the same seed)."""
    torch = installed_version("torch")
    spec = {"thigh": leg.thigh, "shank": leg.shank, "seed": seed, "version": VERSION, "torch": torch}
    return hashlib.sha256(json.dumps(spec, sort_keys=True).encode()).hexdigest()[:32]


def features(targets: np.ndarray, leg: LegGeometry) -> np.ndarray:
    """(n, 3) float32 network inputs of (n, 2) hip-relative targets [m]: the target and its
    distance from the hip, in leg reaches."""
    t = np.asarray(targets, dtype=np.float32) / np.float32(leg.reach)
    return np.concatenate([t, np.linalg.norm(t, axis=1, keepdims=True)], axis=1)


def workspace_weights(leg: LegGeometry, seed: int) -> TanhMLP:
    """The trained network of this leg and seed: from memory, from the disk cache, or trained now
    (a few seconds) and cached for the next process."""
    return NetworkCache.current().get_or_train(network_key(leg, seed), lambda: _train(leg, seed))


def guess(network: TanhMLP, targets: np.ndarray, leg: LegGeometry) -> tuple[np.ndarray, np.ndarray]:
    """The network's thigh and knee angles (n,), (n,) [rad] for (n, 2) targets [m], as float64."""
    out = network(features(targets, leg)).astype(np.float64)
    return out[:, 0], out[:, 1]


def _train(leg: LegGeometry, seed: int) -> TanhMLP:
    from stairs.ik.workspace_network import WorkspaceNetwork  # imports torch: only to train

    net = WorkspaceNetwork(leg)
    net.fit(seed)
    return net.weights()
