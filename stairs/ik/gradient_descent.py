"""Plain gradient descent of the per-instant networks on the FK loss (Table II)."""

from __future__ import annotations

from dataclasses import dataclass

import torch

from stairs.ik.instant_networks import InstantNetworks
from stairs.robot.parameters import LegGeometry

__all__ = ["LEARNING_RATE", "MAX_ITERATIONS", "THRESHOLD", "Training", "train"]

# After a halving, the step grows back by this factor per falling step, up to LEARNING_RATE.
_RECOVERY = 1.05

LEARNING_RATE = 1e-4
"""Gradient-descent step of Table II, on the loss in [cm^2] (so in [1/cm^2] per weight unit)."""

MAX_ITERATIONS = 5000
"""Most weight updates per instant (Table II)."""

THRESHOLD = 1e-6
"""Training of an instant stops once its loss is under this, in [cm^2]: ankle error < 1e-5 m."""


@dataclass(frozen=True)
class Training:
    """Outcome of training a batch of networks.

    Attributes:
        networks: the trained networks.
        iterations: (n,) weight updates each network took.
        loss: (n,) final loss in [cm^2] (under THRESHOLD when converged).
    """

    networks: InstantNetworks
    iterations: torch.Tensor
    loss: torch.Tensor

    @property
    def converged(self) -> torch.Tensor:
        """(n,) whether each network reached the threshold."""
        return self.loss < THRESHOLD


def train(networks: InstantNetworks, x: torch.Tensor, leg: LegGeometry) -> Training:
    """Train every network on its own target ``x[k]`` (n, 2) in [m], all at once.

    Each network follows its own gradient descent ``W <- W - a dE/dW`` and stops on its own
    (threshold or iteration cap); finished networks leave the working set, so the cost follows
    the networks still training. One guard, not in the paper: a network whose loss rose on its
    last step halves its own step ``a``, which then grows back by 5 % per falling step up to the
    paper's rate. Warm-started networks sit at the edge of stability (a * largest Hessian
    eigenvalue close to 2) and, without the guard, fall into a period-2 oscillation that never
    converges (docs/ik.md has the measurements).
    """
    n = networks.size
    device = x.device
    if n == 0:
        empty = torch.zeros(0, dtype=torch.float64, device=device)
        return Training(networks.clone(), torch.zeros(0, dtype=torch.int64, device=device), empty)
    out = networks.clone()
    iterations = torch.zeros(n, dtype=torch.int64, device=device)
    final = torch.empty(n, dtype=torch.float64, device=device)
    index = torch.arange(n, device=device)
    work = networks
    rate = torch.full((n,), LEARNING_RATE, dtype=torch.float64, device=device)
    previous = torch.full((n,), torch.inf, dtype=torch.float64, device=device)
    for k in range(MAX_ITERATIONS + 1):
        loss, grad = work.loss_and_gradient(x, leg)
        active = (loss >= THRESHOLD) & torch.isfinite(loss) & (k < MAX_ITERATIONS)
        if not bool(active.all()):
            done = ~active
            finished = index[done]
            out.put(finished, work.take(done))
            final[finished] = loss[done]
            iterations[finished] = k
            if bool(done.all()):
                break
            index, work, x = index[active], work.take(active), x[active]
            loss, rate, previous = loss[active], rate[active], previous[active]
            grad = grad[active]
        rate = torch.where(loss > previous, 0.5 * rate, torch.clamp(rate * _RECOVERY, max=LEARNING_RATE))
        previous = loss
        work = work.step(grad, rate)
    return Training(out, iterations, final)
