"""A real robot's learned first guess of a leg's joints, as numpy arrays: its key, its inputs,
its guess.

Torch-free: a plan whose networks are cached imports no torch. Training is
:class:`~stairs.ik.leg_seed_network.LegSeedNetwork`'s, imported only to train.
"""

from __future__ import annotations

import hashlib

import numpy as np

from stairs.disk_cache import installed_version
from stairs.ik.network_cache import NetworkCache
from stairs.ik.tanh_mlp import TanhMLP
from stairs.robot.leg_chain import LegChain

__all__ = ["SAGITTAL_SPAN", "VERSION", "WIDTH", "leg_seed_weights", "pose_features", "seed_guess", "seed_key"]

SAGITTAL_SPAN = 1.6
"""Half-width of the trained range of the hip, knee and ankle pitch joints about the crouch, in
[rad] (within the joint limits): the stair descents planned use up to 1.5 rad from it."""

WIDTH = 64
"""Hidden units per layer."""

VERSION = 2  # bump when the architecture or the training changes: old cache files stop matching


def seed_key(chain: LegChain, low: np.ndarray, high: np.ndarray, seed: int) -> str:
    """Cache key: a hash of everything the trained weights depend on (torch's version too:
    another release may train other weights from the same seed)."""
    digest = hashlib.sha256()
    for array in (chain.placements, chain.axes, low, high):
        digest.update(np.ascontiguousarray(array, dtype=np.float64).tobytes())
    digest.update(f"seed={seed};version={VERSION};width={WIDTH};torch={installed_version('torch')}".encode())
    return "leg-seed-" + digest.hexdigest()[:32]


def pose_features(poses: np.ndarray) -> np.ndarray:
    """(m, 9) network inputs of (m, 4, 4) sole poses: position [m] and the first two columns of
    the rotation."""
    return np.concatenate([poses[:, :3, 3], poses[:, :3, 0], poses[:, :3, 1]], axis=1)


def leg_seed_weights(chain: LegChain, low: np.ndarray, high: np.ndarray, seed: int = 0) -> TanhMLP:
    """The trained network of this leg and joint range (k,), (k,) [rad]: from memory, from the
    disk cache, or trained now (about 6 s per leg on this project's 2-core machine) and cached."""
    return NetworkCache.current().get_or_train(seed_key(chain, low, high, seed), lambda: _train(chain, low, high, seed))


def seed_guess(network: TanhMLP, poses: np.ndarray) -> np.ndarray:
    """(m, k) joint guesses [rad] for sole poses (m, 4, 4) in the leg's root frame."""
    return network(pose_features(poses)).astype(np.float64)


def _train(chain: LegChain, low: np.ndarray, high: np.ndarray, seed: int) -> TanhMLP:
    from stairs.ik.leg_seed_network import LegSeedNetwork  # imports torch: only to train

    net = LegSeedNetwork(low.size)
    net.fit(chain, low, high, seed)
    return net.weights()
