"""The paper's per-instant networks trained many at a time: warm starts in dyadic order."""

from __future__ import annotations

import torch

from ik.gradient_descent import THRESHOLD, Training, train
from ik.instant_networks import InstantNetworks
from ik.neural_ik import NeuralIK
from robot.parameters import LegGeometry

__all__ = ["BatchedIK"]

HEAD_STRIDE = 512
"""Instants 0, 512, 1024, ... are trained in sequence first (in [samples])."""


class BatchedIK(NeuralIK):
    """Same networks, loss and stopping rule as :class:`PaperIK`, trained as tensor batches.

    A network is only as good as its warm start: started cold, about a third of the instants
    of a plan land on the backward knee branch (docs/ik.md). So the instants are trained in
    dyadic order: the heads ``0, S, 2S, ...`` in sequence, each from the previous head; then
    all instants ``S/2 + kS`` at once, each from the trained instant ``S/2`` before it; then
    ``S/4 + kS/2``, and so on down to the odd instants, which start from the instant just
    before them, as in the paper. That is ``n/S`` small trainings and ``log2(S)`` batched ones
    instead of ``n`` sequential trainings.

    Args:
        head_stride: S, a power of two, in [samples].
    """

    name = "neural"

    def __init__(self, seed: int = 0, device: torch.device | str | None = None, head_stride: int = HEAD_STRIDE) -> None:
        super().__init__(seed, device)
        if head_stride < 1 or head_stride & (head_stride - 1):
            raise ValueError(f"head_stride must be a power of two, got {head_stride}")
        self.head_stride = head_stride

    def train(self, x: torch.Tensor, leg: LegGeometry, generator: torch.Generator) -> Training:
        n = x.shape[0]
        dev = self.device
        out = InstantNetworks.initial(n, generator, dev)
        iterations = torch.zeros(n, dtype=torch.int64, device=dev)
        loss = torch.empty(n, dtype=torch.float64, device=dev)

        def record(index: torch.Tensor, result: Training) -> None:
            out.put(index, result.networks)
            iterations[index] = result.iterations
            loss[index] = result.loss

        stride = self.head_stride
        heads = torch.arange(0, n, stride, device=dev)
        current = out.take(heads[:1])
        for k in heads.tolist():
            step = train(current, x[k : k + 1], leg)
            current = step.networks
            record(torch.tensor([k], device=dev), step)
        while stride > 1:
            half = stride // 2
            new = torch.arange(half, n, stride, device=dev)
            if new.numel():
                record(new, train(out.take(new - half), x[new], leg))
            stride = half
        # Instants left unconverged (a coarse level's far warm start left them more than
        # MAX_ITERATIONS of work) are trained once more from their predecessor, in time order so
        # that the predecessor is already repaired: the paper's own warm start. They are few.
        for k in torch.nonzero(~(loss < THRESHOLD))[:, 0].tolist():
            if k == 0:
                continue
            index = torch.tensor([k], device=dev)
            retry = train(out.take(index - 1), x[k : k + 1], leg)
            if bool(retry.loss[0] < loss[k]):
                record(index, Training(retry.networks, iterations[index] + retry.iterations, retry.loss))
        return Training(out, iterations, loss)
