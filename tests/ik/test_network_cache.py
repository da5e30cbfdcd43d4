"""The network cache trains a network once when several processes ask for it together, and
reads back only archives whose layers chain."""

from __future__ import annotations

import io
import itertools
import multiprocessing
import os
import threading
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
    time.sleep(1.0)  # the other process asks while this one trains
    weight = np.full((2, 2), float(os.getpid()), np.float32)
    return TanhMLP((weight,), (np.zeros(2, np.float32),), np.zeros(2, np.float32), np.ones(2, np.float32),
                   np.zeros(2, np.float32))  # fmt: skip


def _ask(directory: str, log: str, together: threading.Barrier) -> float:
    os.environ["STAIRS_CACHE_DIR"] = directory
    together.wait(60)  # both ask at once, however late the second process started
    net = NetworkCache.current().get_or_train(KEY, lambda: _train(Path(log)))
    return float(net.weights[0][0, 0])


@pytest.mark.slow
def test_two_processes_asking_together_train_once_and_get_the_same_network(tmp_path: Path) -> None:
    log = tmp_path / "trained.txt"
    context = multiprocessing.get_context("spawn")
    with context.Manager() as manager, context.Pool(2) as pool:
        together = manager.Barrier(2)
        answers = pool.starmap(_ask, [(str(tmp_path), str(log), together)] * 2)
    trainers = log.read_text().split()
    assert len(trainers) == 1
    assert answers == [float(trainers[0])] * 2  # the second read the first one's file
    assert (tmp_path / "ik" / f"{KEY}.npz").is_file()


def _layers(*widths: int) -> TanhMLP:
    rng = np.random.default_rng(0)
    weights = tuple(rng.normal(size=(b, a)).astype(np.float32) for a, b in itertools.pairwise(widths))
    biases = tuple(np.zeros(w.shape[0], np.float32) for w in weights)
    return TanhMLP(weights, biases, np.zeros(widths[0], np.float32), np.ones(widths[0], np.float32),
                   np.zeros(widths[-1], np.float32))  # fmt: skip


def test_an_archive_whose_layers_do_not_chain_is_refused() -> None:
    good = _layers(3, 4, 2)
    assert TanhMLP.from_bytes(good.to_bytes())(np.zeros((5, 3))).shape == (5, 2)
    bad = TanhMLP((good.weights[0], good.weights[1].T), good.biases, good.mean, good.scale, good.offset)
    with pytest.raises(ValueError, match="after width 4"):
        TanhMLP.from_bytes(bad.to_bytes())


def _archive(**arrays: np.ndarray) -> bytes:
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return buffer.getvalue()


def _single_array() -> bytes:
    buffer = io.BytesIO()
    np.save(buffer, np.zeros(3))
    return buffer.getvalue()


@pytest.mark.parametrize(
    ("make", "reason"),
    [
        (lambda good: b"", "not an archive"),
        (lambda good: b"not an archive", "not an archive"),
        (lambda good: _single_array(), "a single array"),
        (lambda good: _archive(mean=good.mean, scale=good.scale, offset=good.offset), "no layers"),
        (lambda good: _archive(weight0=good.weights[0], mean=good.mean, scale=good.scale, offset=good.offset),
         "without its layers"),
        (lambda good: TanhMLP(good.weights, good.biases, np.zeros((), np.float32), good.scale, good.offset).to_bytes(),
         "not a vector"),
    ],
    ids=["empty", "text", "a single array", "no layers", "no bias", "a scalar mean"],
)  # fmt: skip
def test_a_damaged_or_foreign_file_is_a_value_error(make: object, reason: str) -> None:
    """What NetworkCache.get catches to retrain: never another exception, which would end a worker."""
    data = make(_layers(3, 4, 2))  # type: ignore[operator]
    with pytest.raises(ValueError, match=reason):
        TanhMLP.from_bytes(data)


def test_the_arrays_are_read_only() -> None:
    """One network is shared by every thread that plans with it."""
    net = _layers(3, 4, 2)
    with pytest.raises(ValueError, match="read-only"):
        net.weights[0][0, 0] = 1.0
