"""Amortised neural IK: one trained network per leg, refined, cached on disk."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

import stairs.ik.network_cache as network_cache
from stairs.exceptions import TargetOutOfReach
from stairs.ik.amortised_ik import AmortisedIK
from stairs.ik.analytic_ik import AnalyticIK
from stairs.ik.cache_limits import CacheLimits
from stairs.ik.network_cache import cache_dir
from stairs.ik.workspace_network import WorkspaceNetwork
from stairs.ik.workspace_weights import features, network_key, workspace_weights
from stairs.planning.plan_result import Plan
from stairs.robot.parameters import LegGeometry


def test_every_sample_of_the_default_plan_matches_the_closed_form(default_plan: Plan) -> None:
    solver = AmortisedIK()
    for sp in default_plan.plans.values():
        for leg, col in ((1, 0), (2, 2)):
            targets = sp.targets[f"A{leg}"] - sp.points["H"]
            sol = solver.solve(targets, default_plan.robot.parameters.leg(leg), leg)
            assert float(sol.residual.max()) < 1e-9
            np.testing.assert_allclose(sol.hip, sp.joints[:, col], atol=1e-6, rtol=0.0)
            np.testing.assert_allclose(sol.knee, sp.joints[:, col + 1], atol=1e-6, rtol=0.0)
            assert int(sol.iterations.max()) <= 6


def test_the_trained_network_is_cached_on_disk_and_reused(default_plan: Plan, monkeypatch: pytest.MonkeyPatch) -> None:
    leg = default_plan.robot.parameters.leg(1)
    targets = default_plan.plans["circular"].targets["A1"][::97] - default_plan.plans["circular"].points["H"][::97]
    first = AmortisedIK().solve(targets, leg, 1)
    path = cache_dir() / "ik" / f"{network_key(leg, 0)}.npz"
    assert path.is_file()
    # A new process: nothing in memory, and training is not allowed, so it must load the file.
    monkeypatch.setattr(network_cache, "_SHARED", {})

    def no_training(self: WorkspaceNetwork, seed: int) -> float:
        raise AssertionError("retrained although a cached network exists")

    monkeypatch.setattr(WorkspaceNetwork, "fit", no_training)
    again = AmortisedIK().solve(targets, leg, 1)
    np.testing.assert_array_equal(first.hip, again.hip)
    np.testing.assert_array_equal(first.knee, again.knee)


def test_an_unreadable_cache_file_is_retrained_and_replaced(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    monkeypatch.setenv("STAIRS_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(network_cache, "_SHARED", {})
    leg = LegGeometry(0.4, 0.4, 0.12, 0.05)
    path = tmp_path / "ik" / f"{network_key(leg, 0)}.npz"
    path.parent.mkdir(parents=True)
    path.write_bytes(b"not an npz archive")
    fitted: list[int] = []
    monkeypatch.setattr(WorkspaceNetwork, "fit", lambda self, seed: fitted.append(seed) or 0.0)
    workspace_weights(leg, 0)
    assert fitted == [0]
    assert "ignoring the unreadable IK network cache" in caplog.text
    assert path.stat().st_size > 100  # replaced by a real archive


def test_the_cached_arrays_answer_as_the_torch_network_does() -> None:
    """Numpy evaluates what torch holds: the same float32 guess, to float32 rounding (any
    weights tell a wrong layer, order or offset; these are torch's own random ones), and an
    archive read back answers bit for bit."""
    leg = LegGeometry(0.4, 0.4, 0.12, 0.05)
    torch.manual_seed(3)
    net = WorkspaceNetwork(leg)
    targets = net.sample_targets(2000, torch.Generator().manual_seed(5))
    with torch.no_grad():
        expected = net(targets).numpy()
    weights = net.weights()
    inputs = features(targets.double().numpy(), leg)
    np.testing.assert_allclose(weights(inputs), expected, rtol=0.0, atol=2e-6)
    again = type(weights).from_bytes(weights.to_bytes())
    np.testing.assert_array_equal(again(inputs), weights(inputs))


def test_a_plan_from_a_cached_network_imports_no_torch(default_plan: Plan) -> None:
    """A fresh process plans the default descent with the cached network and never loads torch
    (1.7-3.4 s of its start on this machine)."""
    assert default_plan.plans  # its network is in the session's cache now
    probe = (
        "import sys; from stairs.planning.planner import PlannerConfig, plan; "
        "p = plan(PlannerConfig(rate_hz=100.0)); assert p.plans; print('torch' in sys.modules)"
    )
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "False"


def test_straight_and_nearly_straight_knees_are_refined_exactly() -> None:
    leg = LegGeometry(0.4, 0.4, 0.12, 0.05)
    knees = np.array([0.0, 0.01, 0.03, 0.05, 0.2])
    targets = AnalyticIK.forward(np.full(5, 1.4), knees, leg)
    sol = AmortisedIK().solve(targets, leg, 1)
    assert float(sol.residual.max()) < 1e-9
    np.testing.assert_allclose(sol.knee[1:], knees[1:], atol=1e-6)
    assert abs(float(sol.knee[0])) < 1e-5  # at full stretch the knee is only pinned to sqrt(error)


def test_no_target_and_one_target() -> None:
    leg = LegGeometry(0.4, 0.4, 0.12, 0.05)
    assert AmortisedIK().solve(np.zeros((0, 2)), leg, 1).hip.shape == (0,)
    assert float(AmortisedIK().solve(np.array([[0.1, -0.7]]), leg, 1).residual[0]) < 1e-9


def test_cache_key_follows_the_geometry_the_seed_and_torch(monkeypatch: pytest.MonkeyPatch) -> None:
    a = LegGeometry(0.4, 0.4, 0.12, 0.05)
    assert network_key(a, 0) == network_key(LegGeometry(0.4, 0.4, 0.2, 0.1), 0)  # feet irrelevant
    assert network_key(a, 0) != network_key(LegGeometry(0.4, 0.41, 0.12, 0.05), 0)
    assert network_key(a, 0) != network_key(a, 1)
    before = network_key(a, 0)
    monkeypatch.setattr("stairs.ik.workspace_weights.installed_version", lambda name: "99.0")
    assert network_key(a, 0) != before  # another torch may train other weights


def test_cache_dir_honours_the_environment(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv("STAIRS_CACHE_DIR", str(tmp_path / "here"))
    assert cache_dir() == tmp_path / "here"
    monkeypatch.delenv("STAIRS_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_dir() == tmp_path / "xdg" / "stairs-descent"


def test_out_of_reach_raises_the_solver_error(default_plan: Plan) -> None:
    leg = default_plan.robot.parameters.leg(1)
    with pytest.raises(TargetOutOfReach) as err:
        AmortisedIK().solve(np.array([[0.0, -0.5], [0.3, -0.8]]), leg, 1)
    assert (err.value.leg, err.value.index) == (1, 1)


def test_answers_are_on_the_human_branch_across_the_workspace(default_plan: Plan) -> None:
    leg = default_plan.robot.parameters.leg(1)
    targets = WorkspaceNetwork(leg).sample_targets(5000, torch.Generator().manual_seed(11)).double().numpy()
    distance = np.linalg.norm(targets, axis=1)
    keep = distance < leg.reach_at_knee(0.05)  # away from the straight-knee singularity
    sol = AmortisedIK().solve(targets[keep], leg, 1)
    assert float(sol.residual.max()) < 1e-9
    assert np.all(sol.knee > 0.0)


def test_the_cache_keeps_its_bounds_and_evicts_the_least_recently_used(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    # Each new seed trains and stores a network: files, bytes and memory stay within the bounds.
    monkeypatch.setenv("STAIRS_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("STAIRS_CACHE_MAX_FILES", "2")
    monkeypatch.setenv("STAIRS_CACHE_MAX_IN_MEMORY", "1")
    monkeypatch.setattr(network_cache, "_SHARED", {})
    monkeypatch.setattr(WorkspaceNetwork, "fit", lambda self, seed: 0.0)  # the bounds, not the training
    leg = LegGeometry(0.4, 0.4, 0.12, 0.05)
    keys = [network_key(leg, seed) for seed in range(4)]
    for seed in range(3):
        workspace_weights(leg, seed)
    cache = network_cache.NetworkCache.current()
    assert cache.in_memory() == [keys[2]]
    assert sorted(p.stem for p in (tmp_path / "ik").glob("*.npz")) == sorted(keys[1:3])
    # Seed 1 used again: seed 2 is now the least recently used and goes when seed 3 comes.
    workspace_weights(leg, 1)
    workspace_weights(leg, 3)
    assert sorted(p.stem for p in (tmp_path / "ik").glob("*.npz")) == sorted([keys[1], keys[3]])
    # The byte bound: one file's size allows one file.
    size = cache.path(keys[3]).stat().st_size
    monkeypatch.setenv("STAIRS_CACHE_MAX_BYTES", str(size))
    workspace_weights(leg, 0)
    assert [p.stem for p in (tmp_path / "ik").glob("*.npz")] == [keys[0]]


def test_cache_limits_from_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("STAIRS_CACHE_MAX_FILES", "5")
    monkeypatch.setenv("STAIRS_CACHE_MAX_BYTES", "not a number")
    limits = CacheLimits.from_env()
    assert (limits.max_files, limits.max_bytes) == (5, CacheLimits().max_bytes)
