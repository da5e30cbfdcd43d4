"""The paper's IK as it describes it: one network per instant, trained one after another."""

from __future__ import annotations

import torch

from stairs.ik.gradient_descent import Training, train
from stairs.ik.instant_networks import InstantNetworks
from stairs.ik.neural_ik import NeuralIK
from stairs.robot.parameters import LegGeometry

__all__ = ["PaperIK"]


class PaperIK(NeuralIK):
    """Table II, sequentially: instant k's network starts from instant k-1's trained weights.

    The first instant starts from fresh weights (:meth:`InstantNetworks.initial`). This is the
    reference the other modes are measured against, and the slowest: one Python loop of
    gradient steps per instant.
    """

    name = "neural-paper"

    def train(self, x: torch.Tensor, leg: LegGeometry, generator: torch.Generator) -> Training:
        n = x.shape[0]
        out = InstantNetworks.initial(n, generator, self.device)
        iterations = torch.empty(n, dtype=torch.int64, device=self.device)
        loss = torch.empty(n, dtype=torch.float64, device=self.device)
        current = out.take(torch.arange(1, device=self.device))
        for k in range(n):
            step = train(current, x[k : k + 1], leg)
            current = step.networks
            out.put(torch.tensor([k], device=self.device), current)
            iterations[k] = step.iterations[0]
            loss[k] = step.loss[0]
        return Training(out, iterations, loss)
