"""The report's figures from a simulator's series: slip, errors, tilt, the verdict."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

from stairs.planning.feet import AIRBORNE, FLAT
from stairs.simulation.simulation_report import REACHED, SimulationReport

WEIGHT = 500.0  # [N]


def _series(n: int = 101) -> dict[str, np.ndarray]:
    t = np.linspace(0.0, 1.0, n)
    root_ref = np.stack([t * 0.3, np.zeros(n), np.full(n, 0.9)], axis=1)
    feet = np.zeros((n, 2, 3))
    feet[:, 1, 1] = -0.17
    force = np.zeros((n, 2, 3))
    force[:, :, 2] = WEIGHT / 2
    return {"t": t, "root": root_ref.copy(), "root_ref": root_ref, "tilt": np.zeros(n), "feet": feet, "force": force}


def _report(series: dict[str, np.ndarray], contact: np.ndarray, fall: float | None = None) -> SimulationReport:
    t = series["t"]
    dynamics: Any = SimpleNamespace(
        t=t, foot_forces=np.broadcast_to([0.0, 0.0, WEIGHT / 2], (t.size, 2, 3)), weight=WEIGHT
    )
    return SimulationReport.of("circular", series, fall, 0.25, contact, t, dynamics, False, ())


def test_a_plan_followed_exactly_reports_nothing_parted() -> None:
    series = _series()
    report = _report(series, np.full((2, series["t"].size), FLAT))
    assert report.standing
    assert (report.base_error, report.tilt_error, report.foot_slip, report.force_error) == (0.0, 0.0, 0.0, 0.0)
    assert report.saturation == 0.25


def test_a_stance_foot_sliding_on_its_tread_is_slip_but_not_while_it_settles_or_swings() -> None:
    series = _series()
    t = series["t"]
    contact = np.full((2, t.size), FLAT)
    contact[0, :40] = AIRBORNE  # leg 1 lands at t = 0.4 s
    series["feet"][:, 0, 0] = np.where(t >= 0.4, 0.02 * (t - 0.4), 5.0 * t)  # drifts 2 cm/s once down
    series["feet"][:, 0, 0] += np.where((t >= 0.4) & (t < 0.44), 0.003, 0.0)  # settling: not counted
    report = _report(series, contact)
    # From its first instant past the settling (t = 0.45 s) to the end: 0.55 s at 2 cm/s.
    assert report.foot_slip == pytest.approx(0.02 * 0.55, abs=1e-9)


def test_the_root_parting_and_tilting_is_measured_and_a_fall_or_a_short_end_is_not_standing() -> None:
    series = _series()
    contact = np.full((2, series["t"].size), FLAT)
    series["root"][-1, 2] -= 0.05
    series["tilt"][50] = 0.2
    report = _report(series, contact)
    assert (report.base_error, report.base_error_end, report.tilt_error) == pytest.approx((0.05, 0.05, 0.2))
    assert report.standing  # 5 cm lower at the end is still standing, its x-y on the plan's
    series["root"][-1, 0] += REACHED + 0.01
    assert not _report(series, contact).standing  # ended short of (or past) the bottom
    assert not _report(_series(), contact, fall=0.6).standing


def test_the_contact_force_error_is_the_rms_of_the_vertical_force_difference_over_the_weight() -> None:
    series = _series()
    series["force"][::2, 0, 2] += 0.1 * WEIGHT  # every other instant 10 % more
    report = _report(series, np.full((2, series["t"].size), FLAT))
    n = series["t"].size
    assert report.force_error == pytest.approx(0.1 * np.sqrt(((n + 1) // 2) / n))
