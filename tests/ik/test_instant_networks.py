"""The per-instant networks: the paper's loss and its hand-written gradient."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from stairs.ik.ik_solver import IKSolver
from stairs.ik.instant_networks import HUMAN_POSE, LOSS_UNIT, SIZE, InstantNetworks
from stairs.robot.parameters import BipedParameters

LEG = BipedParameters().leg(1)
CPU = torch.device("cpu")


def _networks(n: int, seed: int) -> tuple[InstantNetworks, torch.Tensor]:
    """Networks with every weight random (not the zero output layer of a fresh start)."""
    g = torch.Generator().manual_seed(seed)
    params = torch.randn(n, SIZE, generator=g, dtype=torch.float64) * 0.5
    x = torch.tensor([0.1, -0.6], dtype=torch.float64) + 0.1 * torch.randn(n, 2, generator=g, dtype=torch.float64)
    return InstantNetworks(params), x


def _loss(params: torch.Tensor, x: torch.Tensor) -> torch.Tensor:
    """The paper's loss written independently, from eq. 26-27 and a plain MLP, in [cm^2]."""
    n = params.shape[0]
    w1, b1 = params[:, :20].reshape(n, 10, 2), params[:, 20:30]
    w2, b2 = params[:, 30:50].reshape(n, 2, 10), params[:, 50:52]
    h = torch.sigmoid(torch.einsum("nij,nj->ni", w1, x) + b1)
    th = torch.einsum("nij,nj->ni", w2, h) + b2
    xa = LEG.thigh * torch.cos(th[:, 0]) + LEG.shank * torch.cos(th[:, 0] + th[:, 1])
    za = -(LEG.thigh * torch.sin(th[:, 0]) + LEG.shank * torch.sin(th[:, 0] + th[:, 1]))
    return LOSS_UNIT**2 * ((xa - x[:, 0]) ** 2 + (za - x[:, 1]) ** 2)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_loss_is_the_squared_ankle_error_in_cm2(seed: int) -> None:
    nets, x = _networks(5, seed)
    loss, _ = nets.loss_and_gradient(x, LEG)
    angles = nets.angles(x).numpy()
    ankle = IKSolver.forward(angles[:, 0], angles[:, 1], LEG)
    expected = np.sum(((ankle - x.numpy()) * 100.0) ** 2, axis=1)
    np.testing.assert_allclose(loss.numpy(), expected, rtol=1e-12)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_gradient_matches_autograd(seed: int) -> None:
    nets, x = _networks(7, seed)
    _, grad = nets.loss_and_gradient(x, LEG)
    params = nets.params.clone().requires_grad_(True)
    _loss(params, x).sum().backward()
    assert params.grad is not None
    np.testing.assert_allclose(grad.numpy(), params.grad.numpy(), rtol=1e-10, atol=1e-10)


def test_gradient_matches_finite_differences() -> None:
    nets, x = _networks(1, 3)
    _, grad = nets.loss_and_gradient(x, LEG)
    h = 1e-6
    numeric = np.empty(SIZE)
    for k in range(SIZE):
        step = torch.zeros(1, SIZE, dtype=torch.float64)
        step[0, k] = h
        up, _ = InstantNetworks(nets.params + step).loss_and_gradient(x, LEG)
        down, _ = InstantNetworks(nets.params - step).loss_and_gradient(x, LEG)
        numeric[k] = float(up[0] - down[0]) / (2.0 * h)
    np.testing.assert_allclose(grad[0].numpy(), numeric, rtol=1e-6, atol=1e-6)


def test_fresh_networks_answer_the_human_pose_and_differ_by_seed() -> None:
    a = InstantNetworks.initial(4, torch.Generator().manual_seed(0), CPU)
    b = InstantNetworks.initial(4, torch.Generator().manual_seed(0), CPU)
    c = InstantNetworks.initial(4, torch.Generator().manual_seed(1), CPU)
    x = torch.rand(4, 2, dtype=torch.float64)
    np.testing.assert_allclose(a.angles(x).numpy(), np.tile(HUMAN_POSE, (4, 1)))
    assert torch.equal(a.params, b.params)
    assert not torch.equal(a.params, c.params)
    # Hidden weights within torch's default bound, output layer zero.
    assert float(a.params[:, :30].abs().max()) <= 1.0 / math.sqrt(2.0)
    assert float(a.params[:, 30:50].abs().max()) == 0.0
