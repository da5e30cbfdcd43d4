"""Training the per-instant networks: the stopping rule and the batch semantics."""

from __future__ import annotations

import numpy as np
import torch

from stairs.ik.gradient_descent import MAX_ITERATIONS, THRESHOLD, train
from stairs.ik.instant_networks import InstantNetworks
from stairs.robot.parameters import BipedParameters

LEG = BipedParameters().leg(1)
CPU = torch.device("cpu")
TARGETS = torch.tensor([[0.10, -0.70], [0.25, -0.55], [-0.05, -0.75]], dtype=torch.float64)


def test_training_stops_under_the_threshold_and_reports_iterations() -> None:
    nets = InstantNetworks.initial(3, torch.Generator().manual_seed(0), CPU)
    result = train(nets, TARGETS, LEG)
    assert bool(result.converged.all())
    assert float(result.loss.max()) < THRESHOLD
    loss, _ = result.networks.loss_and_gradient(TARGETS, LEG)
    np.testing.assert_array_equal(loss.numpy(), result.loss.numpy())  # reported loss is the real one
    assert int(result.iterations.min()) > 0
    assert int(result.iterations.max()) <= MAX_ITERATIONS


def test_a_converged_network_is_not_touched() -> None:
    nets = InstantNetworks.initial(3, torch.Generator().manual_seed(0), CPU)
    trained = train(nets, TARGETS, LEG).networks
    again = train(trained, TARGETS, LEG)
    assert again.iterations.tolist() == [0, 0, 0]
    assert torch.equal(again.networks.params, trained.params)


def test_batch_members_train_independently() -> None:
    # Training three networks together gives each exactly what training it alone gives.
    nets = InstantNetworks.initial(3, torch.Generator().manual_seed(4), CPU)
    together = train(nets, TARGETS, LEG)
    for k in range(3):
        alone = train(nets.take(torch.tensor([k])), TARGETS[k : k + 1], LEG)
        assert int(alone.iterations[0]) == int(together.iterations[k])
        np.testing.assert_allclose(alone.networks.params[0].numpy(), together.networks.params[k].numpy(), atol=1e-12)


def test_inputs_are_not_modified() -> None:
    nets = InstantNetworks.initial(3, torch.Generator().manual_seed(0), CPU)
    before = nets.params.clone()
    train(nets, TARGETS, LEG)
    assert torch.equal(nets.params, before)
