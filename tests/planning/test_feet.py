"""Both feet over a descent: contact states and phase events of the rigid foot."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from stairs.planning.feet import FLAT, TOE_PIVOT, FeetTrajectory
from stairs.planning.gait import step_sequence
from stairs.planning.gait_parameters import FootParameters, Timing
from stairs.planning.metrics import support_interval
from stairs.planning.plan_result import Plan
from stairs.planning.stairs import Stairs
from stairs.planning.swing import foot_points
from stairs.robot.parameters import LegGeometry
from tests.planning.one_sided import acceleration_jump

LEG = LegGeometry(0.40, 0.40, 0.08, 0.04)
TIMING = Timing()
RIGID = FootParameters(theta_a=0.0, theta_b=0.5, rigid=True)
HELD = FootParameters(theta_a=0.0, theta_b=0.5, rigid=True, theta_l=0.3, heel_hold=0.2)


def _feet(foot: FootParameters) -> tuple[np.ndarray, FeetTrajectory]:
    steps = step_sequence(2)
    t = np.arange(round((len(steps) * TIMING.t3 + TIMING.t2) * 100) + 1) * 0.01
    stairs = Stairs(0.17, 0.29, 2, LEG.foot)
    return t, FeetTrajectory.plan(t, steps, stairs, (LEG, LEG), foot, TIMING)


@pytest.mark.slow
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


@pytest.mark.slow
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


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["toe-foot", "rigid", "held"])
@pytest.mark.parametrize(("rise", "tread"), [(0.17, 0.29), (0.15, 0.30), (0.12, 0.34)])
def test_the_feet_have_no_acceleration_jump_at_any_knot(rise: float, tread: float, kind: str) -> None:
    """Lift-off, bridge, cycloid and landing join with continuous acceleration: at every phase
    change of either foot the jump (of its ankle and its link angles) is under 1e-3 of that
    coordinate's largest acceleration; a held rigid foot's hold and landing pitch too."""
    foot = {
        "toe-foot": FootParameters(),
        "rigid": FootParameters(theta_a=0.0, rigid=True),
        "held": replace(HELD, theta_b=FootParameters().theta_b),
    }[kind]
    stairs = Stairs(rise, tread, 3, LEG.foot)
    steps = step_sequence(3)

    def ankles(t: np.ndarray) -> np.ndarray:
        f = FeetTrajectory.plan(t, steps, stairs, (LEG, LEG), foot, TIMING)
        return np.concatenate([f.ankle[0], f.ankle[1], f.sole.T, f.toe.T], axis=1)

    t = np.arange(0.0, 4 * TIMING.t3 + TIMING.t2, 5e-4)
    largest = np.abs(np.gradient(np.gradient(ankles(t), t, axis=0), t, axis=0)).max(axis=0)
    events = FeetTrajectory.plan(t[:2], steps, stairs, (LEG, LEG), foot, TIMING).events
    assert {e.name for e in events} >= {"swing: Bezier bridge", "swing: cycloid", "stance: foot flat"}
    for event in events:
        jump = acceleration_jump(ankles, event.time)
        assert np.all(jump <= 1e-3 * largest), (event, jump, largest)


@pytest.mark.slow
def test_a_held_rigid_foot_stays_flat_then_rolls_and_lands_at_its_own_pitch() -> None:
    t, feet = _feet(HELD)
    tau = t - TIMING.t3  # leg 2 lifts off in step 2 and lands at the start of step 3
    hold = (tau >= -1e-9) & (tau < HELD.heel_hold - 1e-9)
    assert hold.sum() == 20  # 0.2 s at 100 Hz
    assert np.all(feet.sole[1, hold] == 0.0)
    assert np.all(feet.contact[1, hold] == FLAT)
    rolling = (tau > HELD.heel_hold + 1e-9) & (tau < TIMING.t2 - 1e-9)
    assert np.all(feet.sole[1, rolling] > 0.0)
    assert np.all(feet.contact[1, rolling] == TOE_PIVOT)
    lift_end = int(np.argmin(np.abs(tau - TIMING.t2)))
    touch = int(np.argmin(np.abs(tau - TIMING.t3)))
    assert feet.sole[1, lift_end] == pytest.approx(HELD.theta_b, abs=1e-12)
    assert feet.sole[1, touch] == pytest.approx(HELD.theta_l, abs=1e-12)
    # Landing, the foot turns flat by t2 - heel_hold and stays flat while the other lifts off.
    landed = tau - TIMING.t3
    flat = (landed >= TIMING.t2 - HELD.heel_hold + 1e-9) & (landed <= TIMING.t3)
    assert np.all(feet.sole[1, flat] == 0.0)
    assert np.all(feet.contact[1, flat] == FLAT)
    assert np.all(feet.contact[1, (landed > 1e-9) & (landed < TIMING.t2 - HELD.heel_hold - 1e-9)] == TOE_PIVOT)
    # Over the swing the pitch turns from theta_b to theta_l, monotone.
    swing = (tau > TIMING.t2) & (tau < TIMING.t3)
    assert np.all(np.diff(feet.sole[1, swing]) <= 1e-12)
    np.testing.assert_array_equal(feet.sole, feet.toe)
    names = [(round(e.time, 9), e.name) for e in feet.events if e.leg == 2][:5]
    assert names[0] == (TIMING.t3 + HELD.heel_hold, "lift-off: foot rotation about T")
    assert names[-1] == (2 * TIMING.t3 + TIMING.t2 - HELD.heel_hold, "stance: foot flat")


def _support(feet: FeetTrajectory) -> tuple[np.ndarray, np.ndarray]:
    points = {}
    for k in (0, 1):
        chain = foot_points(feet.ankle[k], feet.sole[k], feet.toe[k], LEG)
        for i, name in enumerate("AST"):
            points[f"{name}{k + 1}"] = chain[:, i]
    return support_interval(points, feet.contact, heel=0.06)


@pytest.mark.slow
@pytest.mark.parametrize("foot", [RIGID, HELD])
def test_with_a_heel_hold_the_support_holds_both_sides_of_the_rear_toe_while_the_front_foot_lands(
    foot: FootParameters,
) -> None:
    """A ZMP continuous in time passes from the rear foot to the front one over the rear toe
    tip; it can stay 1 cm inside the support only while the support reaches 1 cm past that
    toe on both sides. Without a hold a rigid rear foot rolls onto its toe as the front one
    lands on its own: the two polygons meet at the rear toe for one sample only."""
    t, feet = _feet(foot)
    lo, hi = _support(feet)
    for step in (2, 3):  # leg 2 then leg 1 is the rear foot as the other lands
        rear = 2 - step % 2
        start = int(np.argmin(np.abs(t - (step - 1) * TIMING.t3)))
        toe = foot_points(feet.ankle[rear - 1, start : start + 1], np.zeros(1), np.zeros(1), LEG)[0, 2, 0]
        window = slice(start - 50, start + 50)
        both = (lo[window] <= toe - 0.01) & (hi[window] >= toe + 0.01)
        if foot.heel_hold == 0.0:
            assert both.sum() == 1, step  # the touch-down sample
        else:
            assert both.sum() >= round(foot.heel_hold * 100), step  # the whole hold, 100 Hz


def test_the_feet_points_on_their_targets_are_the_planned_bodys_own(default_plan: Plan) -> None:
    """The balance takes the support and ground plane from the feet's targets, without the
    body's IK: they are the planar model's points of a plan to its IK's residual."""
    legs = (default_plan.robot.parameters.leg(1), default_plan.robot.parameters.leg(2))
    feet = default_plan.feet.points(legs)
    for sp in default_plan.plans.values():
        residual = float(sp.ik_residual.max())
        for name, xz in feet.items():
            np.testing.assert_allclose(xz, sp.points[name], atol=residual + 1e-12)
