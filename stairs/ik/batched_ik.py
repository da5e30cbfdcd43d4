"""The paper's per-instant networks trained all at once, as one tensor program."""

from __future__ import annotations

import torch

from stairs.ik.gradient_descent import Training, train
from stairs.ik.instant_networks import InstantNetworks
from stairs.ik.neural_ik import BRANCH_TOLERANCE, NeuralIK
from stairs.robot.parameters import LegGeometry

__all__ = ["BatchedIK"]


class BatchedIK(NeuralIK):
    """Same networks, loss and stopping rule as :class:`PaperIK`; every instant at once.

    All networks of a plan start from fresh (seeded) weights and train together: one loop of
    at most MAX_ITERATIONS gradient steps over (n, 52) tensors, each network stopping on its
    own. Without the warm start a network could in principle settle on the backward knee
    branch or stop unconverged; such instants (none on the default plans, docs/ik.md) are
    trained once more from their trained predecessor, in time order, which is the paper's own
    warm start. The base class still refuses any answer left on the backward branch.
    """

    name = "neural"

    def train(self, x: torch.Tensor, leg: LegGeometry, generator: torch.Generator) -> Training:
        n = x.shape[0]
        result = train(InstantNetworks.initial(n, generator, self.device), x, leg)
        out, iterations, loss = result.networks, result.iterations, result.loss
        knee = self.wrap_tensor(out.angles(x)[:, 1])
        bad = torch.nonzero(~result.converged | (knee < -BRANCH_TOLERANCE))[:, 0].tolist()
        for k in bad:
            if k == 0:
                continue
            index = torch.tensor([k], device=self.device)
            retry = train(out.take(index - 1), x[k : k + 1], leg)
            out.put(index, retry.networks)
            iterations[index] += retry.iterations
            loss[index] = retry.loss
        return Training(out, iterations, loss)
