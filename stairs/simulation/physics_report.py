"""A strategy's 3-D checks together: the dynamics, each check's verdict, the figures the result reports."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from stairs.planning.contact_forces import FRICTION
from stairs.planning.stairs import Stairs
from stairs.robot.robot import Robot
from stairs.simulation import CHECK_RATE_HZ
from stairs.simulation.checks import CHECKS, CONSTRAINTS, Verdict
from stairs.simulation.checks.contact_wrench import HELP_TOLERANCE
from stairs.simulation.plan_dynamics import PlanDynamics

__all__ = ["CHECK_RATE_HZ", "PhysicsReport"]


@dataclass(frozen=True)
class PhysicsReport:
    """The 3-D checks of one strategy.

    Attributes:
        dynamics: what they were computed from.
        verdicts: one per check of :data:`~stairs.simulation.checks.CHECKS`, in its order.
        rate_hz: the most samples a second the forces and torques were solved at [Hz].
    """

    dynamics: PlanDynamics
    verdicts: tuple[Verdict, ...]
    rate_hz: float

    @classmethod
    def of(
        cls, robot: Robot, q: np.ndarray, t: np.ndarray, contact: np.ndarray, stairs: Stairs,
        rate_hz: float = CHECK_RATE_HZ,
    ) -> PhysicsReport:  # fmt: skip
        """Check the motion ``q`` (n, nq) at ``t`` (n,) [s], its feet's contact states (2, n), on ``stairs``."""
        dynamics = PlanDynamics.of(robot, q, t, contact, stairs, FRICTION, rate_hz)
        return cls(dynamics, tuple(check(dynamics) for check in CHECKS), rate_hz)

    @property
    def max_torque_ratio(self) -> float:
        """The largest |torque| over ``effortLimit`` of any joint at any sample checked [1]."""
        return float(self.dynamics.torque_ratio.max(initial=0.0))

    def warnings(self, strategy: str, constraints: bool = True) -> list[str]:
        """One warning per failed check (without ``constraints``: of those that only warn)."""
        return [
            v.warning(strategy) for v in self.verdicts if not v.passed and (constraints or v.check not in CONSTRAINTS)
        ]

    @property
    def broken(self) -> Verdict | None:
        """The first failed check of :data:`~stairs.simulation.checks.CONSTRAINTS`, or None."""
        return next((v for v in self.verdicts if not v.passed and v.check in CONSTRAINTS), None)

    def as_dict(self) -> dict[str, Any]:
        """``checks`` (each verdict), ``limits`` (per joint, the largest torque and speed over
        their limits) and the 3-D support: the least margin of the multibody ZMP inside the
        touching points' hull [m] and when, the most outside help and when, the fraction of
        samples that need none."""
        d = self.dynamics
        torque, speed = d.torque_ratio.max(axis=0), d.speed_ratio.max(axis=0)
        return {
            "checks": {v.check: v.as_dict() for v in self.verdicts},
            "limits": {
                "torque_ratio": dict(zip(d.joints, map(float, torque), strict=True)),
                "speed_ratio": dict(zip(d.joints, map(float, speed), strict=True)),
            },
            "support_3d": {
                "min_margin": float(d.support_margin.min(initial=np.inf)),
                "min_margin_t": float(d.t[int(np.argmin(d.support_margin))]) if d.t.size else 0.0,
                "max_outside_help": float(d.help_ratio.max(initial=0.0)),
                "t": float(d.t[int(np.argmax(d.help_ratio))]) if d.t.size else 0.0,
                "feasible_fraction": float(np.mean(d.help_ratio <= HELP_TOLERANCE)) if d.t.size else 1.0,
            },
            "rate_hz": self.rate_hz,
        }
