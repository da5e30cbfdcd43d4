"""The network cache trains a network once when several processes ask for it together."""

from __future__ import annotations

import multiprocessing
import os
import time
from pathlib import Path

import pytest
import torch
from torch import nn

from stairs.ik.network_cache import NetworkCache

KEY = "test-network"


def _train(net: nn.Module, log: Path) -> None:
    with log.open("a") as f:
        f.write(f"{os.getpid()}\n")
    time.sleep(1.0)  # long enough that the other process asks while this one trains
    with torch.no_grad():
        for p in net.parameters():
            p.fill_(float(os.getpid()))


def _ask(directory: str, log: str) -> float:
    os.environ["STAIRS_CACHE_DIR"] = directory
    net = NetworkCache.current().get_or_train(KEY, lambda: nn.Linear(2, 2), lambda n: _train(n, Path(log)))
    return float(net.weight[0, 0])


def test_two_processes_asking_together_train_once_and_get_the_same_network(tmp_path: Path) -> None:
    log = tmp_path / "trained.txt"
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        answers = pool.starmap(_ask, [(str(tmp_path), str(log))] * 2)
    trainers = log.read_text().split()
    assert len(trainers) == 1
    assert answers == [float(trainers[0])] * 2  # the second read the first one's file
    assert (tmp_path / "ik" / f"{KEY}.pt").is_file()


def test_a_network_of_another_class_under_the_key_is_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("STAIRS_CACHE_DIR", str(tmp_path))
    cache = NetworkCache.current()
    cache.remember(KEY, nn.Linear(2, 2))
    with pytest.raises(TypeError, match="holds a Linear under test-network"):
        cache.get_or_train(KEY, lambda: nn.Sequential(nn.Linear(2, 2)), lambda n: None)
