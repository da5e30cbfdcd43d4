"""Link lengths and masses of the paper's 9-link planar toe-foot biped (Table I)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from stairs.exceptions import InvalidParameter

__all__ = ["MAX_LENGTH_M", "MAX_MASS_KG", "BipedParameters", "LegGeometry"]

MAX_LENGTH_M = 2.0
"""Longest link accepted, in [m]: twice a tall human's leg; beyond it lengths are not a biped's."""

MAX_MASS_KG = 500.0
"""Heaviest link accepted, in [kg]."""


@dataclass(frozen=True)
class LegGeometry:
    """One leg of the planar biped, as the planner sees it.

    Attributes:
        thigh: hip to knee, in [m].
        shank: knee to ankle, in [m].
        sole: ankle A to sole joint S, in [m].
        toe: sole joint S to toe tip T, in [m].
    """

    thigh: float
    shank: float
    sole: float
    toe: float

    @property
    def foot(self) -> float:
        """Ankle to toe tip with the foot flat, in [m]."""
        return self.sole + self.toe

    @property
    def reach(self) -> float:
        """Hip to ankle distance with the knee straight, in [m]."""
        return self.thigh + self.shank

    def reach_at_knee(self, knee: float) -> float:
        """Hip to ankle distance with the knee bent by ``knee``, in [m] (``knee`` in [rad])."""
        return math.sqrt(self.thigh**2 + self.shank**2 + 2.0 * self.thigh * self.shank * math.cos(knee))


@dataclass(frozen=True)
class BipedParameters:
    """Lengths in [m] and masses in [kg], numbered as in the paper's Table I.

    Links: 1 HK and 2 KA (leg 1 thigh, shank), 3 HK' and 4 K'A' (leg 2), 5 UH (torso),
    6 AS and 7 ST (leg 1 foot), 8 A'S' and 9 S'T' (leg 2 foot).
    """

    l1: float = 0.40
    l2: float = 0.40
    l3: float = 0.40
    l4: float = 0.40
    l5: float = 0.30
    l6: float = 0.12
    l7: float = 0.05
    l8: float = 0.12
    l9: float = 0.05
    m1: float = 6.0
    m2: float = 4.0
    m3: float = 6.0
    m4: float = 4.0
    m5: float = 30.0
    m6: float = 0.70
    m7: float = 0.15
    m8: float = 0.70
    m9: float = 0.15

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            top, unit = (MAX_LENGTH_M, "m") if f.name.startswith("l") else (MAX_MASS_KG, "kg")
            if not math.isfinite(value) or not 0.0 < value <= top:
                raise InvalidParameter(f.name, value, f"must be in (0, {top:g}] {unit}, got {value!r}")

    def leg(self, index: int) -> LegGeometry:
        """Geometry of leg 1 (links 1, 2, 6, 7) or leg 2 (links 3, 4, 8, 9)."""
        if index == 1:
            return LegGeometry(self.l1, self.l2, self.l6, self.l7)
        if index == 2:
            return LegGeometry(self.l3, self.l4, self.l8, self.l9)
        raise ValueError(f"leg index must be 1 or 2, got {index}")

    @property
    def total_mass(self) -> float:
        """Sum of the nine link masses, in [kg]."""
        return sum(getattr(self, f"m{i}") for i in range(1, 10))
