"""Base class of the leg inverse-kinematics solvers: the extension point for the neural solver."""

from __future__ import annotations

import abc
import math
from dataclasses import dataclass

import numpy as np

from stairs.exceptions import TargetOutOfReach
from stairs.robot.parameters import LegGeometry

__all__ = ["HIP_BRANCH", "IKSolution", "IKSolver"]

HIP_BRANCH = (-math.pi, math.pi)
"""[rad] the half-open range [lo, hi) every solver's thigh angle lies in: one branch, on which
a walking leg (thigh never pointing up) moves without crossing an end."""

# Targets this far beyond full extension are rounding, not a request out of reach.
_REACH_TOLERANCE = 1e-12


@dataclass(frozen=True)
class IKSolution:
    """Joint angles of one leg for a batch of ankle targets.

    Attributes:
        hip: (n,) thigh angle theta1 (or theta3) of eq. 26-27, in [rad].
        knee: (n,) knee angle theta2 (or theta4), in [rad]; >= 0 is the human knee branch.
        residual: (n,) distance between the reached and the asked ankle position, in [m].
        iterations: (n,) solver iterations spent per sample (0 for closed form).
        converged: (n,) whether the solver met its own stopping criterion at each sample.
    """

    hip: np.ndarray
    knee: np.ndarray
    residual: np.ndarray
    iterations: np.ndarray
    converged: np.ndarray


class IKSolver(abc.ABC):
    """Solves the 2-link leg (hip as base, ankle as end effector) for ankle targets.

    Targets are relative to the hip, ``(x_A - x_H, z_A - z_H)`` in [m], and the forward
    kinematics is the paper's eq. 26-27. Every solver returns the knee branch of a human leg
    (knee in front of the hip-ankle line, knee angle >= 0), the thigh angle in
    :data:`HIP_BRANCH` (so a joint series never jumps by a turn while the leg moves) and raises
    :class:`stairs.exceptions.TargetOutOfReach` for a target beyond the leg's reach.
    """

    name: str = ""

    @abc.abstractmethod
    def solve(self, targets: np.ndarray, leg: LegGeometry, leg_index: int) -> IKSolution:
        """Joint angles for (n, 2) hip-relative ankle targets of leg ``leg_index`` (1 or 2)."""

    @staticmethod
    def forward(hip: np.ndarray, knee: np.ndarray, leg: LegGeometry) -> np.ndarray:
        """Eq. 26-27: hip-relative ankle positions (n, 2) in [m] from the angles in [rad]."""
        shank = hip + knee
        x = leg.thigh * np.cos(hip) + leg.shank * np.cos(shank)
        z = -(leg.thigh * np.sin(hip) + leg.shank * np.sin(shank))
        return np.stack([x, z], axis=-1)

    @staticmethod
    def as_targets(targets: np.ndarray) -> np.ndarray:
        """``targets`` as an (n, 2) float array; any other shape is a programming error."""
        out = np.asarray(targets, dtype=float)
        if out.ndim != 2 or out.shape[1] != 2:
            raise ValueError(f"targets must have shape (n, 2), got {out.shape}")
        return out

    @staticmethod
    def empty() -> IKSolution:
        """The solution for no targets."""
        none = np.zeros(0)
        return IKSolution(none, none, none, np.zeros(0, dtype=np.int64), np.zeros(0, dtype=bool))

    @staticmethod
    def check_reach(targets: np.ndarray, leg: LegGeometry, leg_index: int) -> np.ndarray:
        """Hip-to-target distances (n,) in [m]; raises TargetOutOfReach at the first bad one."""
        distance = np.hypot(targets[:, 0], targets[:, 1])
        shortest = abs(leg.thigh - leg.shank)
        bad = (
            (distance > leg.reach + _REACH_TOLERANCE)
            | (distance < shortest - _REACH_TOLERANCE)
            | ~np.isfinite(distance)
        )
        if np.any(bad):
            index = int(np.argmax(bad))
            raise TargetOutOfReach(leg_index, index, float(distance[index]), leg.reach, shortest=shortest)
        return distance

    @staticmethod
    def wrap(angle: np.ndarray) -> np.ndarray:
        """Angles in [rad] brought into [-pi, pi) (:data:`HIP_BRANCH`)."""
        wrapped = (angle + np.pi) % (2.0 * np.pi) - np.pi
        # Rounding can give +pi for an angle just below -pi: the range is half-open.
        return np.where(wrapped >= np.pi, wrapped - 2.0 * np.pi, wrapped)
