"""Both feet over a descent: contact states and phase events of the rigid foot."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.planning.feet import FLAT, TOE_PIVOT, FeetTrajectory
from stairs.planning.gait import step_sequence
from stairs.planning.gait_parameters import FootParameters, Timing
from stairs.planning.stairs import Stairs
from stairs.robot.parameters import LegGeometry
from tests.planning.one_sided import acceleration_jump

LEG = LegGeometry(0.40, 0.40, 0.08, 0.04)
TIMING = Timing()
RIGID = FootParameters(theta_a=0.0, theta_b=0.5, rigid=True)


def _feet(foot: FootParameters) -> tuple[np.ndarray, FeetTrajectory]:
    steps = step_sequence(2)
    t = np.arange(round((len(steps) * TIMING.t3 + TIMING.t2) * 100) + 1) * 0.01
    stairs = Stairs(0.17, 0.29, 2, LEG.foot)
    return t, FeetTrajectory.plan(t, steps, stairs, (LEG, LEG), foot, TIMING)


def test_a_rigid_foot_is_flat_at_rest_and_on_its_toe_tip_while_it_turns() -> None:
    t, feet = _feet(RIGID)
    # Leg 2 lifts off in step 2, from t3 to t3 + t2, and lands in the first t2 of step 3.
    for start in (TIMING.t3, 2 * TIMING.t3):
        rows = np.flatnonzero((t >= start - 1e-9) & (t <= start + TIMING.t2 + 1e-9))
        turning = (feet.sole[1, rows] != 0.0) & (feet.sole[1, rows] != RIGID.theta_b)
        assert turning.sum() > 100  # the roll is there, sampled
        assert np.all(feet.contact[1, rows[turning]] == TOE_PIVOT)
    lift_start = int(np.argmin(np.abs(t - TIMING.t3)))
    land_end = int(np.argmin(np.abs(t - (2 * TIMING.t3 + TIMING.t2))))
    assert feet.contact[1, lift_start] == FLAT  # still flat at the instant the roll starts
    assert feet.contact[1, land_end] == FLAT  # flat again when the landing roll ends
    assert feet.sole[1, lift_start] == feet.sole[1, land_end] == 0.0
    np.testing.assert_array_equal(feet.sole, feet.toe)  # one rigid body


def test_a_rigid_foot_names_its_turns_about_the_toe_tip() -> None:
    _, rigid = _feet(RIGID)
    _, paper = _feet(FootParameters())
    leg2 = [e.name for e in rigid.events if e.leg == 2]
    assert leg2[:5] == [
        "lift-off: foot rotation about T",
        "swing: Bezier bridge",
        "swing: cycloid",
        "landing: foot rotation about T",
        "stance: foot flat",
    ]
    assert not any("about S" in e.name for e in rigid.events)
    assert sum("about S" in e.name for e in paper.events) == 2 * len(paper.swings)


@pytest.mark.parametrize("rigid", [False, True])
@pytest.mark.parametrize(("rise", "tread"), [(0.17, 0.29), (0.15, 0.30), (0.12, 0.34)])
def test_the_feet_have_no_acceleration_jump_at_any_knot(rise: float, tread: float, rigid: bool) -> None:
    """Lift-off, bridge, cycloid and landing join with continuous acceleration: at every phase
    change of either foot the jump is under 1e-3 of that coordinate's largest acceleration."""
    foot = FootParameters(theta_a=0.0, rigid=True) if rigid else FootParameters()
    stairs = Stairs(rise, tread, 3, LEG.foot)
    steps = step_sequence(3)

    def ankles(t: np.ndarray) -> np.ndarray:
        f = FeetTrajectory.plan(t, steps, stairs, (LEG, LEG), foot, TIMING)
        return np.concatenate([f.ankle[0], f.ankle[1]], axis=1)

    t = np.arange(0.0, 4 * TIMING.t3 + TIMING.t2, 5e-4)
    largest = np.abs(np.gradient(np.gradient(ankles(t), t, axis=0), t, axis=0)).max(axis=0)
    events = FeetTrajectory.plan(t[:2], steps, stairs, (LEG, LEG), foot, TIMING).events
    assert {e.name for e in events} >= {"swing: Bezier bridge", "swing: cycloid", "stance: foot flat"}
    for event in events:
        jump = acceleration_jump(ankles, event.time)
        assert np.all(jump <= 1e-3 * largest), (event, jump, largest)
