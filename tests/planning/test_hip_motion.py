"""The hip over a whole descent: at rest between steps, C2 at every knot for every strategy."""

from __future__ import annotations

import numpy as np
import pytest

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
    hip = {k * timing.t3 + d for k in range(len(steps)) for d in (0.0, timing.t_stop)}
    return sorted({e.time for e in feet.events} | hip)


CONFIGS = {
    "paper": PlannerConfig(),
    "talos_legs": parse_request({"robot": {"name": "talos_legs"}}).to_config(),
    "steep": PlannerConfig(rise=0.15, tread=0.30, steps=2),
}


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
