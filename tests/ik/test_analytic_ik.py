"""Closed-form leg IK: the identity with forward kinematics on the reachable set."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stairs.exceptions import RequestError, TargetOutOfReach
from stairs.ik import AnalyticIK, IKSolver, make_solver
from stairs.planning.planner_config import PlannerConfig
from stairs.planning.request import parse_request
from stairs.robot.parameters import LegGeometry

LEG = LegGeometry(0.40, 0.40, 0.12, 0.05)


@settings(max_examples=200, deadline=None)
@given(
    st.floats(-math.pi + 1e-3, math.pi - 1e-3),
    st.floats(1e-3, math.pi - 1e-3),
    st.floats(0.2, 0.6),
    st.floats(0.2, 0.6),
)
def test_ik_of_fk_is_identity_on_human_branch(hip: float, knee: float, thigh: float, shank: float) -> None:
    leg = LegGeometry(thigh, shank, 0.1, 0.05)
    target = IKSolver.forward(np.array([hip]), np.array([knee]), leg)
    sol = AnalyticIK().solve(target, leg, 1)
    assert sol.knee[0] == pytest.approx(knee, abs=1e-7)
    # The angle it was given, on the branch every solver returns, not a turn away from it.
    assert sol.hip[0] == pytest.approx(hip, abs=1e-7)
    assert sol.residual[0] < 1e-12


def test_fk_of_ik_reaches_random_targets_with_knee_forward() -> None:
    rng = np.random.default_rng(3)
    r = rng.uniform(0.05, 0.799, 500)
    a = rng.uniform(-math.pi, math.pi, 500)
    targets = np.stack([r * np.cos(a), r * np.sin(a)], axis=1)
    sol = AnalyticIK().solve(targets, LEG, 2)
    np.testing.assert_allclose(IKSolver.forward(sol.hip, sol.knee, LEG), targets, atol=1e-12)
    assert np.all(sol.knee >= 0.0)
    # Knee in front of the hip-ankle line for a target straight below: x_K > 0.
    below = AnalyticIK().solve(np.array([[0.0, -0.7]]), LEG, 1)
    assert LEG.thigh * math.cos(below.hip[0]) > 0.0


def test_out_of_reach_raises_with_the_sample() -> None:
    targets = np.array([[0.0, -0.5], [0.0, -0.81], [0.0, -0.9]])
    with pytest.raises(TargetOutOfReach) as err:
        AnalyticIK().solve(targets, LEG, 2)
    assert (err.value.leg, err.value.index) == (2, 1)
    assert err.value.distance == pytest.approx(0.81)
    assert err.value.reach == pytest.approx(0.8)


def test_unknown_solver_lists_choices() -> None:
    with pytest.raises(ValueError, match=r"^unknown solver") as low:
        make_solver("pseudo-inverse")
    reason = "unknown solver 'pseudo-inverse'; valid choices: analytic, neural, neural-amortised, neural-paper"
    assert str(low.value) == reason
    assert not isinstance(low.value, RequestError)  # the IK layer speaks no request's language
    # The front doors name their field, in the same words.
    with pytest.raises(RequestError) as err:
        PlannerConfig(ik="pseudo-inverse")
    assert (err.value.field, err.value.reason) == ("ik", reason)
    with pytest.raises(RequestError) as err:
        parse_request({"ik": "pseudo-inverse"})
    assert (err.value.field, err.value.reason) == ("ik", f"{reason} (got 'pseudo-inverse')")  # as schema errors end
