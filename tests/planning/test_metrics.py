"""Support polygon of the feet in contact, and metrics that are properties of the plan, not of the rate."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.planning.feet import AIRBORNE, FLAT, SOLE_PIVOT, TOE_PIVOT
from stairs.planning.metrics import support_interval


def _points() -> dict[str, np.ndarray]:
    # Foot 1: A at 0.0, S at 0.1, T at 0.15; foot 2 one tread ahead.
    pts = {}
    for leg, x in ((1, 0.0), (2, 0.29)):
        for name, dx in (("A", 0.0), ("S", 0.1), ("T", 0.15)):
            pts[f"{name}{leg}"] = np.tile([x + dx, 0.0], (4, 1))
    return pts


def test_a_flat_real_foot_supports_from_its_heel_the_paper_foot_from_its_ankle() -> None:
    contact = np.array([[FLAT, SOLE_PIVOT, TOE_PIVOT, FLAT], [AIRBORNE] * 4])
    lo, hi = support_interval(_points(), contact)
    np.testing.assert_allclose(lo, [0.0, 0.1, 0.15, 0.0])
    lo, hi = support_interval(_points(), contact, heel=0.06)
    np.testing.assert_allclose(lo, [-0.06, 0.1, 0.15, -0.06])  # the heel only counts when flat
    np.testing.assert_allclose(hi, 0.15)
    both = np.array([[TOE_PIVOT] * 4, [FLAT] * 4])
    lo, hi = support_interval(_points(), both, heel=0.06)
    np.testing.assert_allclose(lo, 0.15)  # the rear toe tip, ahead of the front heel at 0.23
    np.testing.assert_allclose(hi, 0.44)


@pytest.mark.slow
@pytest.mark.parametrize(
    "request_data",
    [
        {},
        {"robot": {"name": "talos_legs"}, "stairs": {"steps": 2}},
        {"robot": {"name": "human"}, "stairs": {"steps": 2}, "balance": "multibody"},
    ],
    ids=["paper_toe_foot", "talos_legs", "human"],
)
def test_acceleration_and_jerk_are_properties_of_the_plan_not_of_the_rate(request_data: dict) -> None:
    """At 2 kHz max |acc| is within 2 % and max |jerk| within 5 % of 1 kHz, for every strategy,
    in the reported metrics and in plain finite differences of the planned joints (on C1
    knots the jerk doubled with the rate: 12 233 and 24 837 rad/s^3 at 1 and 2 kHz)."""
    from stairs.planning.planner import plan
    from stairs.planning.request import parse_request

    plans = {rate: plan(parse_request({**request_data, "rate_hz": rate}).to_config()) for rate in (1000, 2000)}
    for name in plans[1000].plans:
        low, high = plans[1000].plans[name], plans[2000].plans[name]
        for key, tolerance in (("max_abs_joint_acc", 0.02), ("max_abs_joint_jerk", 0.05),
                               ("max_abs_hip_z_acc", 0.02), ("max_abs_hip_z_jerk", 0.05),
                               ("max_abs_stance_joint_acc", 0.02), ("max_abs_stance_joint_jerk", 0.05)):  # fmt: skip
            a, b = getattr(low.metrics, key), getattr(high.metrics, key)
            assert abs(b - a) <= tolerance * a, (name, key, a, b)
        sampled = {}
        for rate, sp in ((1000, low), (2000, high)):
            theta, dt = sp.joints[:, :4], 1.0 / rate
            sampled[rate] = (
                np.abs(np.diff(theta, 2, axis=0)).max() / dt**2,
                np.abs(np.diff(theta, 3, axis=0)).max() / dt**3,
            )
        assert abs(sampled[2000][0] - sampled[1000][0]) <= 0.02 * sampled[1000][0], (name, sampled)
        assert abs(sampled[2000][1] - sampled[1000][1]) <= 0.05 * sampled[1000][1], (name, sampled)
        # The reported figures are those differences, up to the stencil.
        assert low.metrics.max_abs_joint_acc == pytest.approx(sampled[1000][0], rel=0.02)
        assert low.metrics.max_abs_joint_jerk == pytest.approx(sampled[1000][1], rel=0.05)
