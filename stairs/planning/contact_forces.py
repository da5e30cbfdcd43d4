"""The contact force a planned motion asks of the stairs: loaded feet, inside the friction cone."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from stairs.exceptions import ContactLost
from stairs.planning.contact_cone import cone_slack, contact_points
from stairs.planning.feet import AIRBORNE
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
        planar: (n, 3) the sagittal wrench: f_x, f_z [N] and n_y [N m] about the world origin.
    """

    load: np.ndarray
    friction: np.ndarray
    planar: np.ndarray

    @classmethod
    def of(cls, model: pin.Model, q: np.ndarray, t: np.ndarray) -> ContactForces:
        """For ``model``'s configurations ``q`` (n, nq) at times ``t`` (n,) [s] (RNEA's base
        wrench, :func:`~stairs.planning.full_model.contact_wrench`)."""
        wrench = contact_wrench(model, q, t)
        vertical = wrench[:, 2]
        horizontal = np.hypot(wrench[:, 0], wrench[:, 1])
        friction = np.full(vertical.shape, np.inf)
        np.divide(horizontal, vertical, out=friction, where=vertical > 0.0)
        return cls(vertical / (pin.computeTotalMass(model) * GRAVITY), friction, wrench[:, [0, 2, 4]])

    def lost(
        self, strategy: str, t: np.ndarray, min_load: float = MIN_LOAD, mu: float = FRICTION
    ) -> ContactLost | None:
        """The refusal where the load falls below ``min_load`` (first) or the friction ratio
        passes ``mu`` at some sample of times ``t`` [s], naming the worst one; None where neither."""
        # A non-finite load (a motion whose differences blew up) is the worst of all.
        i = int(np.argmin(np.where(np.isfinite(self.load), self.load, -np.inf)))
        if not self.load[i] >= min_load:
            return ContactLost(strategy, "normal load", float(self.load[i]), min_load, i, float(t[i]))
        j = int(np.argmax(self.friction))
        if self.friction[j] > mu:
            return ContactLost(strategy, "friction", float(self.friction[j]), mu, j, float(t[j]))
        return None

    def unheld(
        self, strategy: str, t: np.ndarray, points: dict[str, np.ndarray], contact: np.ndarray, heel: float,
        mu: float = FRICTION,
    ) -> ContactLost | None:  # fmt: skip
        """The refusal where, with both feet down, no forces at their contacts (``points``,
        ``contact`` states, ``heel`` [m]: :func:`~stairs.planning.contact_cone.contact_points`)
        inside friction cones of ``mu`` sum to the sagittal wrench; None where some do at
        every such sample. The support polygon's test takes the ZMP on the lower sole's plane,
        exact for coplanar feet; on two treads this is the exact one. (One foot down: that
        test and :meth:`lost`'s friction are exact already.)"""
        both = np.all(contact != AIRBORNE, axis=0)
        if not np.any(both):
            return None
        rows = np.flatnonzero(both)
        sub = {name: value[rows] for name, value in points.items()}
        found, used = contact_points(sub, contact[:, rows], heel, 0.0)
        slack = cone_slack(self.planar[rows], found, used, mu)
        k = int(np.argmin(slack))
        if slack[k] < -1e-9:  # on a face, to rounding, is inside (the exact test's tolerance)
            i = int(rows[k])
            return ContactLost(strategy, "contact wrench cone", float(slack[k]), 0.0, i, float(t[i]))
        return None
