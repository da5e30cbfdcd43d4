"""The paper's per-instant IK networks (Table II), many at once as one set of tensors."""

from __future__ import annotations

import math
from dataclasses import dataclass

import torch

from stairs.robot.parameters import LegGeometry

__all__ = ["HIDDEN", "HUMAN_POSE", "LOSS_UNIT", "SIZE", "InstantNetworks"]

HIDDEN = 10
"""Hidden sigmoid units of one network (Table II)."""

HUMAN_POSE = (0.5 * math.pi - 0.25, 0.5)
"""Initial output (thigh, knee) in [rad]: the leg hanging slightly forward, knee bent, so the
first instant starts on the human knee branch."""

LOSS_UNIT = 100.0
"""The FK loss is measured in [cm^2] (the paper's units): target and reached ankle are scaled
by this factor from [m]. It fixes the meaning of the paper's threshold and learning rate."""


# Layout of one network's 52 parameters in its row of ``InstantNetworks.params``.
_W1, _B1, _W2, _B2 = slice(0, 20), slice(20, 30), slice(30, 50), slice(50, 52)
SIZE = 52
"""Parameters of one network: 2x10 + 10 + 10x2 + 2."""

# Link-angle gradients to joint-angle gradients: the hip turns both links, the knee the shank.
_TO_JOINTS = torch.tensor([[1.0, 0.0], [1.0, 1.0]], dtype=torch.float64)


@dataclass(frozen=True)
class InstantNetworks:
    """``n`` independent 2-10-2 sigmoid networks, network ``k`` answering instant ``k``.

    Every network maps its ankle target (hip-relative, in [m]) to (thigh, knee) angles in
    [rad]. Each network's weights are one row of ``params``, so one tensor operation trains all
    of them (and per-operation overhead, which dominates at this size, is paid once); the
    networks share nothing.

    Attributes:
        params: (n, 52) rows of [w1 (10x2), b1 (10), w2 (2x10), b2 (2) in [rad]].
    """

    params: torch.Tensor

    @classmethod
    def initial(cls, n: int, generator: torch.Generator, device: torch.device) -> InstantNetworks:
        """Fresh networks: hidden layer uniform in +-1/sqrt(fan_in) (torch's default), output
        weights zero and output biases the human pose, so every network starts there."""
        params = torch.zeros(n, SIZE, dtype=torch.float64)
        bound = 1.0 / math.sqrt(2.0)
        params[:, :30] = (torch.rand(n, 30, generator=generator, dtype=torch.float64) * 2.0 - 1.0) * bound
        params[:, _B2] = torch.tensor(HUMAN_POSE, dtype=torch.float64)
        return cls(params.to(device))

    @property
    def size(self) -> int:
        """Number of networks."""
        return int(self.params.shape[0])

    def take(self, index: torch.Tensor) -> InstantNetworks:
        """A copy of the networks at ``index`` (indices or a boolean mask)."""
        return InstantNetworks(self.params[index])

    def put(self, index: torch.Tensor, other: InstantNetworks) -> None:
        """Write ``other`` into the networks at ``index`` (in place: ``params`` is a buffer)."""
        self.params[index] = other.params

    def clone(self) -> InstantNetworks:
        """An independent copy."""
        return InstantNetworks(self.params.clone())

    def _forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        n = self.size
        w1 = self.params[:, _W1].view(n, HIDDEN, 2)
        w2 = self.params[:, _W2].view(n, 2, HIDDEN)
        # Broadcast products beat bmm for 2x10 matrices: per-operation overhead dominates.
        h = torch.sigmoid((w1 * x[:, None, :]).sum(dim=2) + self.params[:, _B1])
        return h, (w2 * h[:, None, :]).sum(dim=2) + self.params[:, _B2]

    def angles(self, x: torch.Tensor) -> torch.Tensor:
        """(n, 2) network outputs (thigh, knee) in [rad] for (n, 2) inputs in [m]."""
        return self._forward(x)[1]

    def loss_and_gradient(self, x: torch.Tensor, leg: LegGeometry) -> tuple[torch.Tensor, torch.Tensor]:
        """The paper's loss E (eq. 28) per network in [cm^2], and its gradient by backpropagation.

        ``E = (x_A - x_net)^2 + (z_A - z_net)^2`` with the ankle from eq. 26-27 of the network's
        angles; the input ``x`` (n, 2) in [m] is also the target. Gradients are written out
        (not autograd) because this runs thousands of times per plan; tests check them against
        autograd and finite differences.

        Returns:
            (n,) loss and (n, 52) gradient, laid out as ``params``.
        """
        n = self.size
        h, theta = self._forward(x)
        links = torch.tensor([leg.thigh, leg.shank], dtype=x.dtype, device=x.device) * LOSS_UNIT
        absolute = torch.cumsum(theta, dim=1)  # thigh and shank angles from the horizontal
        c, s = torch.cos(absolute), torch.sin(absolute)
        ex = (c * links).sum(dim=1) - LOSS_UNIT * x[:, 0]
        ez = -(s * links).sum(dim=1) - LOSS_UNIT * x[:, 1]
        loss = ex * ex + ez * ez
        # dE/d(absolute angle of link j) = -2 l_j (s_j ex + c_j ez); the hip moves both links.
        per_link = -2.0 * links * (s * ex[:, None] + c * ez[:, None])
        g = per_link @ _TO_JOINTS.to(per_link)
        w2 = self.params[:, _W2].view(n, 2, HIDDEN)
        dz = (g[:, :, None] * w2).sum(dim=1) * h * (1.0 - h)
        grad = torch.cat(
            [
                (dz[:, :, None] * x[:, None, :]).reshape(n, 20),
                dz,
                (g[:, :, None] * h[:, None, :]).reshape(n, 20),
                g,
            ],
            dim=1,
        )
        return loss, grad

    def step(self, grad: torch.Tensor, rate: torch.Tensor) -> InstantNetworks:
        """Networks after one gradient-descent step ``W - rate * dE/dW``; ``rate`` is (n,)."""
        return InstantNetworks(self.params - rate[:, None] * grad)
