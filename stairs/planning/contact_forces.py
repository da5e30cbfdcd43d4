"""The contact force a planned motion asks of the stairs: loaded feet, inside the friction cone."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from stairs.exceptions import ContactLost
from stairs.planning.full_model import GRAVITY, contact_wrench

__all__ = ["FRICTION", "MIN_LOAD", "ContactForces"]

FRICTION = 0.5
"""Friction coefficient assumed [1]: the total contact force's horizontal part stays at most this
times its vertical part (a dry rubber sole on wood or stone holds 0.6-0.8; TALOS's default plan
asks 0.25 at most, measured 2026-12-16). A necessary condition: how double support splits the
force between the feet is not planned."""

MIN_LOAD = 0.5
"""Least vertical contact force, over the robot's weight [1]: the feet stay loaded, the CoM never
accelerating downwards at more than half of g (the balanced plans of the balance grid keep 0.89
or more, docs/robots.md). Below 0 the feet would have to pull on the stairs, and the ZMP, the
moment over a vertical force, means nothing."""


@dataclass(frozen=True)
class ContactForces:
    """The total contact force of a sampled motion, for the full model.

    Attributes:
        load: (n,) vertical force over the robot's weight [1] (1 standing still).
        friction: (n,) horizontal force over vertical force [1] (inf where that is <= 0; the
            result document writes inf as null).
    """

    load: np.ndarray
    friction: np.ndarray

    @classmethod
    def of(cls, model: pin.Model, q: np.ndarray, t: np.ndarray) -> ContactForces:
        """For ``model``'s configurations ``q`` (n, nq) at times ``t`` (n,) [s] (RNEA's base
        wrench, :func:`~stairs.planning.full_model.contact_wrench`)."""
        wrench = contact_wrench(model, q, t)
        vertical = wrench[:, 2]
        horizontal = np.hypot(wrench[:, 0], wrench[:, 1])
        friction = np.full(vertical.shape, np.inf)
        np.divide(horizontal, vertical, out=friction, where=vertical > 0.0)
        return cls(vertical / (pin.computeTotalMass(model) * GRAVITY), friction)

    def lost(
        self, strategy: str, t: np.ndarray, min_load: float = MIN_LOAD, mu: float = FRICTION
    ) -> ContactLost | None:
        """The refusal where the load falls below ``min_load`` (first) or the friction ratio
        passes ``mu`` at some sample of times ``t`` [s], naming the worst one; None where neither."""
        # A non-finite load (a motion whose differences blew up) is the worst of all.
        i = int(np.argmax(~np.isfinite(self.load))) if not np.all(np.isfinite(self.load)) else int(np.argmin(self.load))
        if not self.load[i] >= min_load:
            return ContactLost(strategy, "normal load", float(self.load[i]), min_load, i, float(t[i]))
        j = int(np.argmax(self.friction))
        if self.friction[j] > mu:
            return ContactLost(strategy, "friction", float(self.friction[j]), mu, j, float(t[j]))
        return None
