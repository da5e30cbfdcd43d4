"""The 3-D checks: each passes a feasible held pose and fails, naming where and when, what breaks it."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from stairs.planning.balance import BALANCE_MARGIN
from stairs.planning.plan_result import Plan
from stairs.simulation.checks import CHECKS, Verdict
from stairs.simulation.checks.contact_wrench import HELP_TOLERANCE, contact_wrench
from stairs.simulation.checks.joint_speeds import joint_speeds
from stairs.simulation.checks.joint_torques import joint_torques
from stairs.simulation.checks.support_margin import support_margin
from stairs.simulation.checks.toe_contact import toe_contact
from stairs.simulation.plan_dynamics import PlanDynamics
from tests.simulation.test_plan_dynamics import _static


@pytest.fixture(scope="module")
def held(default_plan: Plan) -> PlanDynamics:
    """The paper robot's first pose held still: feasible, light on its (placeholder) limits."""
    return _static(default_plan, 0)


def test_a_feasible_held_pose_passes_every_check(held: PlanDynamics) -> None:
    verdicts = [check(held) for check in CHECKS]
    assert [v.check for v in verdicts] == [
        "contact wrench", "support margin", "joint torques", "joint speeds", "toe contact",
    ]  # fmt: skip
    # The paper robot's feet are lines (its capsules' rims): a hull a sliver wide, which no ZMP
    # is a centimetre inside; the support margin is a check of 3-D soles (the planner runs it on those).
    assert [v.check for v in verdicts if not v.passed] == ["support margin"]
    assert verdicts[1].worst < 1e-3


def test_torques_past_their_limit_fail_at_the_joint_that_needs_most(held: PlanDynamics) -> None:
    weak = dataclasses.replace(held, effort=held.effort * 1e-3)
    verdict = joint_torques(weak)
    assert not verdict.passed
    ratio = np.abs(held.torques) / weak.effort
    row, joint = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    assert verdict.where == held.joints[joint]
    assert verdict.worst == pytest.approx(ratio[row, joint])
    assert verdict.sample == held.index[row]


def test_speeds_past_their_limit_fail_at_the_fastest_joint(held: PlanDynamics) -> None:
    velocities = np.zeros_like(held.velocities)
    velocities[1, 2] = -3.0 * held.speed[2]
    verdict = joint_speeds(dataclasses.replace(held, velocities=velocities))
    assert not verdict.passed
    assert (verdict.where, verdict.sample, verdict.worst) == (held.joints[2], 1, pytest.approx(3.0))
    assert verdict.time == pytest.approx(held.times[1])


def test_a_zmp_near_an_edge_fails_the_support_margin_where_it_is_least(held: PlanDynamics) -> None:
    margins = np.full_like(held.support_margin, 0.05)
    margins[1] = BALANCE_MARGIN - 1e-4
    verdict = support_margin(dataclasses.replace(held, support_margin=margins))
    assert not verdict.passed
    assert (verdict.sample, verdict.worst) == (held.index[1], pytest.approx(BALANCE_MARGIN - 1e-4))
    margins[1] = BALANCE_MARGIN
    assert support_margin(dataclasses.replace(held, support_margin=margins)).passed


def test_a_floating_foot_fails_the_toe_contact_with_its_gap(held: PlanDynamics) -> None:
    gap = np.full_like(held.touch_gap, np.nan)
    gap[:, 0] = 0.0
    gap[1, 1] = 0.004
    verdict = toe_contact(dataclasses.replace(held, touch_gap=gap))
    assert not verdict.passed
    assert (verdict.where, verdict.worst) == ("leg 2", pytest.approx(0.004))
    assert "floats 4.0 mm" in verdict.what
    gap[1, 1] = 0.0009  # within the tolerance
    assert toe_contact(dataclasses.replace(held, touch_gap=gap)).passed


def test_missing_help_fails_the_contact_wrench_and_says_how_much(held: PlanDynamics) -> None:
    missing = np.zeros_like(held.missing)
    missing[1, 2] = 2 * HELP_TOLERANCE * held.weight
    verdict = contact_wrench(dataclasses.replace(held, missing=missing))
    assert not verdict.passed
    assert verdict.worst == pytest.approx(2 * HELP_TOLERANCE)
    assert "(0.20 % of the weight)" in verdict.what
    # A moment alone fails it too: the weight's moment over 3 mm, sideways.
    missing[1, 2], missing[1, 3] = 0.0, 3e-3 * held.weight
    verdict = contact_wrench(dataclasses.replace(held, missing=missing))
    assert not verdict.passed
    assert verdict.worst == pytest.approx(3e-3)
    assert f"{3e-3 * held.weight:.1f} N m (about x" in verdict.what


def test_a_failed_check_warns_naming_itself_the_sample_and_the_time() -> None:
    verdict = Verdict("joint torques", False, 1.19, 1.0, "x effortLimit", 4711, 4.711, "knee", "too much")
    assert verdict.warning("circular") == (
        "circular: 3-D check 'joint torques' fails at t = 4.7110 s (sample 4711) (knee): too much"
    )


def test_a_joint_whose_model_gives_no_limit_is_not_judged_by_it(held: PlanDynamics) -> None:
    """A URDF's effort or velocity 0 says "none given": no ratio, not an infinite one."""
    unlimited = dataclasses.replace(held, effort=np.zeros_like(held.effort), speed=np.full_like(held.speed, np.inf))
    assert joint_torques(unlimited).passed
    assert joint_torques(unlimited).worst == 0.0
    assert joint_speeds(unlimited).worst == 0.0
