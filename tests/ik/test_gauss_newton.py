"""Gauss-Newton refinement on the exact leg kinematics."""

from __future__ import annotations

import numpy as np

from stairs.ik.analytic_ik import AnalyticIK
from stairs.ik.gauss_newton import TOLERANCE, refine
from stairs.robot.parameters import LegGeometry

LEG = LegGeometry(0.42, 0.38, 0.12, 0.05)


def test_converges_quadratically_to_the_closed_form_from_a_rough_guess() -> None:
    rng = np.random.default_rng(0)
    hip = rng.uniform(0.6, 2.2, 2000)
    knee = rng.uniform(0.3, 2.0, 2000)  # nearer a straight knee Newton needs more steps
    targets = AnalyticIK.forward(hip, knee, LEG)
    ref = AnalyticIK().solve(targets, LEG, 1)
    guess_hip = ref.hip + rng.uniform(-0.2, 0.2, 2000)
    guess_knee = ref.knee * rng.uniform(0.7, 1.3, 2000)
    h, k, residual, steps = refine(guess_hip, guess_knee, targets, LEG, steps=8)
    assert float(residual.max()) < TOLERANCE
    np.testing.assert_allclose(h, ref.hip, atol=1e-10)
    np.testing.assert_allclose(k, ref.knee, atol=1e-10)
    assert int(steps.max()) <= 6
    assert int(steps.min()) >= 1
    # The residual it reports is the true one.
    reached = AnalyticIK.forward(h, k, LEG)
    np.testing.assert_allclose(np.linalg.norm(reached - targets, axis=1), residual, atol=1e-15)


def test_stops_at_the_step_budget_and_leaves_inputs_alone() -> None:
    targets = np.array([[0.1, -0.7]])
    hip, knee = np.array([1.0]), np.array([1.2])
    _, _, residual, steps = refine(hip, knee, targets, LEG, steps=1)
    assert steps.tolist() == [1]
    assert float(residual[0]) > TOLERANCE
    assert hip.tolist() == [1.0]
    assert knee.tolist() == [1.2]
