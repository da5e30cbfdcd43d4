"""The hip over a whole descent: at rest between steps, C2 at every knot for every strategy."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stairs.planning.adaptive_height import adaptive_pose
from stairs.planning.feet import FeetTrajectory
from stairs.planning.gait import step_sequence
from stairs.planning.hip import STRATEGIES
from stairs.planning.hip_motion import HipMotion
from stairs.planning.planner import PlannerConfig
from stairs.planning.request import parse_request
from tests.planning.one_sided import acceleration_jump


def knots(config: PlannerConfig) -> list[float]:
    """Every phase change of the feet and every start and stop of the hip, in [s]."""
    p, timing = config.robot.parameters, config.timing
    steps = step_sequence(config.steps)
    grid = np.linspace(0.0, len(steps) * timing.t3, 11)
    feet = FeetTrajectory.plan(grid, steps, config.stairs(), (p.leg(1), p.leg(2)), config.foot, timing)
    lowering = () if timing.t_lower is None else (timing.t_lower,)
    hip = {k * timing.t3 + d for k in range(len(steps)) for d in (0.0, timing.t_stop, *lowering)}
    return sorted({e.time for e in feet.events} | hip)


CONFIGS = {
    "paper": PlannerConfig(),
    "talos_legs": parse_request({"robot": {"name": "talos_legs"}}).to_config(),
    "steep": PlannerConfig(rise=0.15, tread=0.30, steps=2),
    "lowered at lift-off": parse_request({"timing": {"t_lower": 1.5}}).to_config(),
    "talos lowered early": parse_request({"robot": {"name": "talos_legs"}, "timing": {"t_lower": 0.4}}).to_config(),
}


@pytest.mark.slow
@pytest.mark.parametrize("robot", list(CONFIGS))
@pytest.mark.parametrize("name", list(STRATEGIES))
def test_the_hip_has_no_acceleration_jump_at_any_knot(robot: str, name: str) -> None:
    config = CONFIGS[robot]
    p = config.robot.parameters
    legs = (p.leg(1), p.leg(2))
    steps = step_sequence(config.steps)
    pose = adaptive_pose(config.stairs(), legs, config.foot, config.timing)

    def hip(t: np.ndarray) -> np.ndarray:
        return HipMotion.plan(t, steps, config.stairs(), config.timing, pose, STRATEGIES[name]).hip

    t = np.arange(0.0, len(steps) * config.timing.t3, 5e-4)
    x = hip(t)
    largest = np.abs(np.gradient(np.gradient(x, t, axis=0), t, axis=0)).max(axis=0)
    assert np.all(largest > 0.0)
    for knot in knots(config):
        jump = acceleration_jump(hip, knot)
        assert np.all(jump <= 1e-3 * largest), (knot, jump, largest)


def test_the_hip_and_its_zmp_are_at_rest_at_the_start_and_stop_of_each_step() -> None:
    config = CONFIGS["paper"]
    p, timing = config.robot.parameters, config.timing
    legs = (p.leg(1), p.leg(2))
    steps = step_sequence(config.steps)
    pose = adaptive_pose(config.stairs(), legs, config.foot, timing)
    for k in range(1, len(steps)):
        for at in (k * timing.t3, k * timing.t3 + timing.t_stop):
            t = at + np.array([-1e-3, 0.0, 1e-3])
            motion = HipMotion.plan(t, steps, config.stairs(), timing, pose, STRATEGIES["circular"])
            # The ZMP is under the hip at rest: it joins the holds without a jump.
            assert motion.zmp[1] == pytest.approx(motion.hip[1, 0], abs=1e-12)
            np.testing.assert_allclose(motion.hip[0], motion.hip[2], atol=1e-8)  # at rest: third order


# The held height is the rest plus the curve's height at its own start, zero only in exact
# arithmetic (a radius times a cosine), so it may differ from the rest in the last bits: 5 ulps
# at most on the paper's stairs, measured over the three strategies.
_HELD_ULPS = 8


@pytest.mark.parametrize("name", list(STRATEGIES))
@settings(max_examples=15, deadline=None)
@given(fraction=st.floats(0.02, 0.98))
def test_a_hip_lowered_at_t_lower_holds_its_height_until_then_on_the_papers_forward_motion(
    name: str, fraction: float
) -> None:
    paper = CONFIGS["paper"]
    t_lower = fraction * paper.timing.t_stop
    timing = replace(paper.timing, t_lower=t_lower)
    p = paper.robot.parameters
    legs = (p.leg(1), p.leg(2))
    steps = step_sequence(paper.steps)
    pose = adaptive_pose(paper.stairs(), legs, paper.foot, paper.timing)
    t = np.arange(0.0, len(steps) * timing.t3 + timing.t2, 1e-3)
    before = HipMotion.plan(t, steps, paper.stairs(), paper.timing, pose, STRATEGIES[name])
    after = HipMotion.plan(t, steps, paper.stairs(), timing, pose, STRATEGIES[name])
    # The forward motion and its ZMP are the paper's; only the height waits.
    np.testing.assert_array_equal(after.hip[:, 0], before.hip[:, 0])
    np.testing.assert_array_equal(after.zmp, before.zmp)
    tau = t % timing.t3
    for k in range(1, len(steps)):
        step = (t >= k * timing.t3) & (t < (k + 1) * timing.t3)
        z, z_paper = after.hip[step, 1], before.hip[step, 1]
        rest = z_paper[0]
        holding = tau[step] <= t_lower
        np.testing.assert_array_max_ulp(z[holding], np.full(int(holding.sum()), rest), maxulp=_HELD_ULPS)
        assert np.all(z_paper[holding][1:] < rest)  # the paper's hip is lowering by then
        # It reaches the same rest by t_stop, as low as the paper's hip goes.
        np.testing.assert_allclose(z[tau[step] >= timing.t_stop], z_paper[tau[step] >= timing.t_stop], atol=1e-12)
        assert z.min() == pytest.approx(z_paper.min(), abs=1e-12)
