"""What a simulated strategy tells: standing or fallen, and how far physics parted from the plan."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from stairs.planning.feet import FLAT
from stairs.simulation.plan_dynamics import PlanDynamics

__all__ = ["REACHED", "SimulationReport"]

REACHED = 0.1
"""[m] the root ends this close (horizontally) to its planned end: the robot reached the bottom."""

_LAST = 1e-6  # [s] the run ends at the plan's last instant (its steps' round-off)
_SETTLE_S = 0.05  # [s] a foot's first instants flat on a tread: settling, not slip


@dataclass(frozen=True)
class SimulationReport:
    """One strategy played in MuJoCo.

    Attributes:
        strategy: the hip strategy.
        standing: it reached the bottom standing (no fall, root within :data:`REACHED` of its end).
        fall_time: [s] when it fell (root tilted past 30 degrees or 0.25 m low), None if it did not.
        base_error: most distance [m] of the root from its planned place; base_error_end: at the end.
        tilt_error: most angle [rad] between the root's orientation and the planned one.
        foot_slip: most horizontal drift [m] of a foot planned flat on a tread since it landed
            (its first 0.05 s of settling left out).
        saturation: fraction of the control steps where some torque hit its ``effortLimit``.
        force_error: RMS over the run of the feet's total vertical contact force less the
            planned one, over the robot's weight [1].
        planar: the root moved in x, z and pitch only.
        t: (m,) times [s] of the series kept (100 Hz); root, root_ref: (m, 3) simulated and
            planned root positions [m]; configurations: the simulated configurations, in the
            planning model's terms (for the recording).
    """

    strategy: str
    standing: bool
    fall_time: float | None
    base_error: float
    base_error_end: float
    tilt_error: float
    foot_slip: float
    saturation: float
    force_error: float
    planar: bool
    t: np.ndarray = field(repr=False)
    root: np.ndarray = field(repr=False)
    root_ref: np.ndarray = field(repr=False)
    configurations: tuple[np.ndarray, ...] = field(repr=False)

    @classmethod
    def of(
        cls,
        strategy: str,
        series: dict[str, np.ndarray],
        fall_time: float | None,
        saturation: float,
        contact: np.ndarray,
        t_plan: np.ndarray,
        dynamics: PlanDynamics,
        planar: bool,
        configurations: tuple[np.ndarray, ...],
    ) -> SimulationReport:
        """From the simulator's series (``t``, ``root``, ``root_ref``, ``tilt``, ``feet``,
        ``force``, per recorded instant) and the plan's contact states (2, n) at ``t_plan``."""
        t, root, ref = series["t"], series["root"], series["root_ref"]
        error = np.linalg.norm(root - ref, axis=1)
        end = float(np.linalg.norm(root[-1, :2] - ref[-1, :2]))
        standing = fall_time is None and end <= REACHED and t[-1] >= t_plan[-1] - _LAST
        states = contact[:, np.minimum(np.searchsorted(t_plan, t), t_plan.size - 1)]
        slip = 0.0
        for leg in (0, 1):
            flat = states[leg] == FLAT
            start = 0
            for i in range(t.size):
                if not flat[i]:
                    start = i + 1
                    continue
                anchor = np.searchsorted(t, t[start] + _SETTLE_S)
                if i >= anchor:
                    drift = series["feet"][i, leg, :2] - series["feet"][anchor, leg, :2]
                    slip = max(slip, float(np.linalg.norm(drift)))
        planned = np.interp(t, dynamics.t, dynamics.foot_forces[:, :, 2].sum(axis=1))
        simulated = series["force"][:, :, 2].sum(axis=1)
        force_error = float(np.sqrt(np.mean((simulated - planned) ** 2)) / dynamics.weight)
        return cls(
            strategy=strategy, standing=bool(standing), fall_time=fall_time, base_error=float(error.max()),
            base_error_end=float(error[-1]), tilt_error=float(series["tilt"].max()), foot_slip=slip,
            saturation=float(saturation), force_error=force_error, planar=planar, t=t, root=root, root_ref=ref,
            configurations=configurations,
        )  # fmt: skip

    def as_dict(self) -> dict[str, Any]:
        """The figures, as the result document and the CLI write them (SI units)."""
        return {
            "standing": self.standing, "fall_time": self.fall_time, "base_error": self.base_error,
            "base_error_end": self.base_error_end, "tilt_error": self.tilt_error, "foot_slip": self.foot_slip,
            "saturation": self.saturation, "force_error": self.force_error,
            "model": "planar (x, z, pitch)" if self.planar else "3-D (free root)",
        }  # fmt: skip
