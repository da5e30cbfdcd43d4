"""The network cache trains a network once when several processes ask for it together, and
reads back only archives whose layers chain."""

from __future__ import annotations

import itertools
import multiprocessing
import os
import time
from pathlib import Path

import numpy as np
import pytest

from stairs.ik.network_cache import NetworkCache
from stairs.ik.tanh_mlp import TanhMLP

KEY = "test-network"


def _train(log: Path) -> TanhMLP:
    with log.open("a") as f:
        f.write(f"{os.getpid()}\n")
    time.sleep(1.0)  # long enough that the other process asks while this one trains
    weight = np.full((2, 2), float(os.getpid()), np.float32)
    return TanhMLP((weight,), (np.zeros(2, np.float32),), np.zeros(2, np.float32), np.ones(2, np.float32),
                   np.zeros(2, np.float32))  # fmt: skip


def _ask(directory: str, log: str) -> float:
    os.environ["STAIRS_CACHE_DIR"] = directory
    net = NetworkCache.current().get_or_train(KEY, lambda: _train(Path(log)))
    return float(net.weights[0][0, 0])


@pytest.mark.slow
def test_two_processes_asking_together_train_once_and_get_the_same_network(tmp_path: Path) -> None:
    log = tmp_path / "trained.txt"
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        answers = pool.starmap(_ask, [(str(tmp_path), str(log))] * 2)
    trainers = log.read_text().split()
    assert len(trainers) == 1
    assert answers == [float(trainers[0])] * 2  # the second read the first one's file
    assert (tmp_path / "ik" / f"{KEY}.npz").is_file()


def test_an_archive_whose_layers_do_not_chain_is_refused() -> None:
    good = _layers(3, 4, 2)
    assert TanhMLP.from_bytes(good.to_bytes())(np.zeros((5, 3))).shape == (5, 2)
    bad = TanhMLP((good.weights[0], good.weights[1].T), good.biases, good.mean, good.scale, good.offset)
    with pytest.raises(ValueError, match="after width 4"):
        TanhMLP.from_bytes(bad.to_bytes())


def _layers(*widths: int) -> TanhMLP:
    rng = np.random.default_rng(0)
    weights = tuple(rng.normal(size=(b, a)).astype(np.float32) for a, b in itertools.pairwise(widths))
    biases = tuple(np.zeros(w.shape[0], np.float32) for w in weights)
    return TanhMLP(weights, biases, np.zeros(widths[0], np.float32), np.ones(widths[0], np.float32),
                   np.zeros(widths[-1], np.float32))  # fmt: skip
