"""The paper's neural IK, sequential and batched, against the closed form."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from stairs.exceptions import NoSolutionFound, TargetOutOfReach
from stairs.ik.analytic_ik import AnalyticIK
from stairs.ik.batched_ik import BatchedIK
from stairs.ik.gradient_descent import THRESHOLD, Training
from stairs.ik.instant_networks import InstantNetworks
from stairs.ik.neural_ik import NeuralIK
from stairs.ik.paper_ik import PaperIK
from stairs.planning.plan_result import Plan
from stairs.robot.parameters import LegGeometry

# Ankle error allowed by the paper's stopping rule: E < 1e-6 cm^2.
ACCURACY = np.sqrt(THRESHOLD) / 100.0


def _targets(plan: Plan, leg: int, rows: slice = slice(None)) -> np.ndarray:
    sp = plan.plans["brachistochrone"]
    return (sp.targets[f"A{leg}"] - sp.points["H"])[rows]


def _angles(plan: Plan, leg: int, rows: slice = slice(None)) -> np.ndarray:
    col = 0 if leg == 1 else 2
    return plan.plans["brachistochrone"].joints[rows, col : col + 2]


@pytest.mark.slow
def test_batched_mode_matches_the_closed_form_on_every_sample(default_plan: Plan, neural_plan: Plan) -> None:
    # The neural plan used BatchedIK for both legs of every strategy; the hip path is the same.
    for name, sp in neural_plan.plans.items():
        ref = default_plan.plans[name]
        assert float(sp.ik_residual.max()) < ACCURACY
        np.testing.assert_allclose(sp.points["H"], ref.points["H"], atol=1e-15)
        for col in range(4):
            delta = np.abs(NeuralIK.wrap(sp.joints[:, col] - ref.joints[:, col]))
            # 1e-5 m at the ankle moves an angle by at most ~1e-3 rad where the knee is near 0.2.
            assert float(delta.max()) < 1e-3, (name, col)
        assert np.all(sp.joints[:, [1, 3]] > 0.0)  # the closed form's (human) knee branch


@pytest.mark.parametrize("rows", [slice(0, 300), slice(2300, 2500)])
def test_paper_mode_agrees_with_batched_mode_and_the_closed_form(default_plan: Plan, rows: slice) -> None:
    # Rows 2300-2500 bring the knee down to its 0.2 rad limit, where gradient descent is slowest.
    leg = default_plan.robot.parameters.leg(1)
    targets = _targets(default_plan, 1, rows)
    paper = PaperIK().solve(targets, leg, 1)
    batched = BatchedIK().solve(targets, leg, 1)
    for sol in (paper, batched):
        assert bool(sol.converged.all())
        assert float(sol.residual.max()) < ACCURACY
        np.testing.assert_allclose(np.stack([sol.hip, sol.knee], 1), _angles(default_plan, 1, rows), atol=1e-3)
    np.testing.assert_allclose(paper.knee, batched.knee, atol=1e-3)
    assert int(paper.iterations.max()) <= 5000
    if rows.start == 0:  # the first instant starts cold; later ones start warm, with fewer steps
        assert paper.iterations[1:].mean() < paper.iterations[0]


def test_same_seed_same_answer_other_seed_same_solution(default_plan: Plan) -> None:
    leg = default_plan.robot.parameters.leg(2)
    targets = _targets(default_plan, 2, slice(0, 1000, 5))
    a = BatchedIK(seed=7).solve(targets, leg, 2)
    b = BatchedIK(seed=7).solve(targets, leg, 2)
    c = BatchedIK(seed=8).solve(targets, leg, 2)
    np.testing.assert_array_equal(a.hip, b.hip)
    np.testing.assert_array_equal(a.iterations, b.iterations)
    assert not np.array_equal(a.hip, c.hip)
    np.testing.assert_allclose(a.knee, c.knee, atol=1e-3)


@pytest.mark.parametrize("solver", [PaperIK(), BatchedIK()])
def test_out_of_reach_raises_before_training(solver: NeuralIK) -> None:
    leg = LegGeometry(0.4, 0.4, 0.12, 0.05)
    targets = np.array([[0.0, -0.6], [0.0, -0.7], [0.0, -0.85]])
    with pytest.raises(TargetOutOfReach) as err:
        solver.solve(targets, leg, 2)
    assert (err.value.leg, err.value.index) == (2, 2)
    assert (
        str(err.value)
        == "stairs: leg 2 cannot reach its ankle target at sample 2: hip to ankle 0.8500 m > reach 0.8000 m"
    )


class _BackwardIK(NeuralIK):
    """Networks that answer the exact backward-branch solution (knee < 0): converged, wrong."""

    name = "backward"

    def train(self, x: torch.Tensor, leg: LegGeometry, generator: torch.Generator) -> Training:
        forward = AnalyticIK().solve(x.numpy(), leg, 1)
        # Mirror across the hip-ankle line: thigh turned by twice the knee's share, knee negated.
        share = np.arctan2(leg.shank * np.sin(forward.knee), leg.thigh + leg.shank * np.cos(forward.knee))
        nets = InstantNetworks.initial(x.shape[0], generator, self.device)
        nets.params[:, 50] = torch.as_tensor(forward.hip + 2.0 * share)
        nets.params[:, 51] = torch.as_tensor(-forward.knee)
        loss, _ = nets.loss_and_gradient(x, leg)
        return Training(nets, torch.zeros(x.shape[0], dtype=torch.int64), loss)


def test_an_answer_on_the_backward_knee_branch_is_an_error(default_plan: Plan) -> None:
    leg = default_plan.robot.parameters.leg(1)
    targets = _targets(default_plan, 1, slice(100, 110))
    with pytest.raises(NoSolutionFound) as err:
        _BackwardIK().solve(targets, leg, 1)
    assert (err.value.leg, err.value.index, err.value.solver) == (1, 0, "backward")
    assert str(err.value).startswith(
        "ik: solver 'backward' failed for leg 1 at sample 0: the network chose the backward"
    )


@pytest.mark.parametrize("solver", [PaperIK(), BatchedIK()])
def test_no_target_and_one_target(solver: NeuralIK) -> None:
    leg = LegGeometry(0.4, 0.4, 0.12, 0.05)
    none = solver.solve(np.zeros((0, 2)), leg, 1)
    assert none.hip.shape == none.iterations.shape == (0,)
    one = solver.solve(np.array([[0.1, -0.7]]), leg, 1)
    assert float(one.residual[0]) < ACCURACY
    assert bool(one.converged[0])


def test_a_non_finite_target_is_named_not_solved() -> None:
    leg = LegGeometry(0.4, 0.4, 0.12, 0.05)
    with pytest.raises(TargetOutOfReach) as err:
        BatchedIK().solve(np.array([[0.1, -0.7], [np.nan, -0.7]]), leg, 1)
    assert str(err.value) == "stairs: leg 1 has a non-finite ankle target at sample 1"


@pytest.mark.slow
def test_an_unconverged_instant_is_trained_again_from_its_predecessor(
    default_plan: Plan, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Make the batch report instant 5 unconverged: the retry must start from instant 4's
    # trained network and converge, and its iterations add to the batch's.
    import stairs.ik.batched_ik as batched

    calls: list[int] = []

    def first_call_leaves_instant_5_open(nets: InstantNetworks, x: torch.Tensor, leg: LegGeometry) -> Training:
        result = real_train(nets, x, leg)
        calls.append(nets.size)
        if len(calls) == 1:
            loss = result.loss.clone()
            loss[5] = 1.0
            return Training(result.networks, result.iterations, loss)
        return result

    from stairs.ik.gradient_descent import train as real_train

    monkeypatch.setattr(batched, "train", first_call_leaves_instant_5_open)
    leg = default_plan.robot.parameters.leg(1)
    sol = BatchedIK().solve(_targets(default_plan, 1, slice(0, 40)), leg, 1)
    assert calls == [40, 1]
    assert bool(sol.converged.all())
    assert float(sol.residual[5]) < ACCURACY
