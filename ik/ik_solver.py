"""Base class of the leg inverse-kinematics solvers: the extension point for the neural solver."""

from __future__ import annotations

import abc
from dataclasses import dataclass

import numpy as np

from robot.parameters import LegGeometry

__all__ = ["IKSolution", "IKSolver"]


@dataclass(frozen=True)
class IKSolution:
    """Joint angles of one leg for a batch of ankle targets.

    Attributes:
        hip: (n,) thigh angle theta1 (or theta3) of eq. 26-27, in [rad].
        knee: (n,) knee angle theta2 (or theta4), in [rad]; >= 0 is the human knee branch.
        residual: (n,) distance between the reached and the asked ankle position, in [m].
        iterations: (n,) solver iterations spent per sample (0 for closed form).
    """

    hip: np.ndarray
    knee: np.ndarray
    residual: np.ndarray
    iterations: np.ndarray


class IKSolver(abc.ABC):
    """Solves the 2-link leg (hip as base, ankle as end effector) for ankle targets.

    Targets are relative to the hip, ``(x_A - x_H, z_A - z_H)`` in [m], and the forward
    kinematics is the paper's eq. 26-27. Every solver returns the knee branch of a human leg
    (knee in front of the hip-ankle line, knee angle >= 0) and raises
    :class:`planning.exceptions.TargetOutOfReach` for a target beyond the leg's reach.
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
