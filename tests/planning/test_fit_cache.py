"""Swing fits kept on disk: read back exactly, keyed by all they depend on, bounded, never trusted blindly."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import stairs.planning.fit_cache as fit_cache
import stairs.planning.swing_fit as swing_fit
from stairs.planning.fit_cache import FitCache
from stairs.planning.gait_parameters import FootParameters, Timing
from stairs.planning.planner import PlannerConfig, plan
from stairs.planning.stairs import Stairs
from stairs.robot.parameters import LegGeometry

LEG = LegGeometry(0.4, 0.4, 0.12, 0.05)


@pytest.fixture
def empty_cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    monkeypatch.setenv("STAIRS_CACHE_DIR", str(tmp_path))
    swing_fit._fit_swing.cache_clear()  # nothing in this process's memory either
    yield tmp_path / "swing-fits"
    swing_fit._fit_swing.cache_clear()


def _config() -> PlannerConfig:
    # Steep stairs, whose swings Table III's shape does not clear: the fits are solved by IPOPT.
    return PlannerConfig(rise=0.20, tread=0.22, steps=2, rate_hz=100.0, strategies=("circular",))


@pytest.mark.slow
def test_a_fit_read_back_plans_the_same_descent_bit_for_bit(empty_cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    first = plan(_config())
    files = sorted(empty_cache.glob("*.json"))
    assert files
    assert any(shape.adapted for shape in first.feet.shapes)  # solved, not Table III's
    # A new process: nothing in memory, and solving is not allowed, so each fit must be read.
    swing_fit._fit_swing.cache_clear()

    def no_solving(*args: object) -> None:
        raise AssertionError("a swing was solved again although its fit is on disk")

    monkeypatch.setattr(swing_fit, "_solve_swing", no_solving)
    again = plan(_config())
    assert again.feet.shapes == first.feet.shapes
    np.testing.assert_array_equal(again.plans["circular"].joints, first.plans["circular"].joints)


def test_the_key_names_every_input_and_the_code(monkeypatch: pytest.MonkeyPatch) -> None:
    stairs = Stairs(0.17, 0.29, 3, LEG.foot)
    foot, timing = FootParameters(), Timing()
    inputs = ((0.0, 0.0), (0.29, -0.17), LEG, foot, timing, stairs, (0, 1))
    key = FitCache.key(*inputs)
    assert FitCache.key(*inputs) == key
    changed = [
        ((0.0, 0.0), (0.29, -0.18), LEG, foot, timing, stairs, (0, 1)),
        ((0.0, 0.0), (0.29, -0.17), replace(LEG, toe=0.06), foot, timing, stairs, (0, 1)),
        ((0.0, 0.0), (0.29, -0.17), LEG, replace(foot, theta_b=1.0), timing, stairs, (0, 1)),
        ((0.0, 0.0), (0.29, -0.17), LEG, foot, replace(timing, t2=1.4), stairs, (0, 1)),
        ((0.0, 0.0), (0.29, -0.17), LEG, foot, timing, replace(stairs, tread=0.30), (0, 1)),
        ((0.0, 0.0), (0.29, -0.17), LEG, foot, timing, stairs, (1, 2)),
        ((0.0, 0.0), (0.29, -0.17 + 1e-15), LEG, foot, timing, stairs, (0, 1)),  # to the last bit
    ]
    assert len({FitCache.key(*c) for c in changed} | {key}) == len(changed) + 1
    monkeypatch.setattr(fit_cache, "_code_version", lambda: "another planner")
    assert FitCache.key(*inputs) != key


@pytest.mark.slow
def test_an_unreadable_fit_is_solved_again_and_replaced(empty_cache: Path, caplog: pytest.LogCaptureFixture) -> None:
    first = plan(_config())
    for path in empty_cache.glob("*.json"):
        path.write_text("{not json")
    swing_fit._fit_swing.cache_clear()
    again = plan(_config())
    assert again.feet.shapes == first.feet.shapes
    assert "ignoring the unreadable swing fit" in caplog.text
    assert all(
        path.read_text().startswith("{") and path.read_text() != "{not json" for path in empty_cache.glob("*.json")
    )


@pytest.mark.slow
def test_the_fits_keep_their_bound(empty_cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(fit_cache, "MAX_FILES", 2)
    for rise in (0.12, 0.14, 0.16):
        plan(PlannerConfig(rise=rise, steps=1, rate_hz=50.0, strategies=("circular",)))
    assert len(list(empty_cache.glob("*.json"))) == 2
