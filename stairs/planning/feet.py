"""Both feet over the whole descent: ankle paths, foot link angles and contact states."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from stairs.exceptions import InfeasiblePlan
from stairs.planning.gait import Step
from stairs.planning.gait_parameters import FootParameters, Timing
from stairs.planning.stairs import Stairs
from stairs.planning.swing import SwingPath, foot_points, lift_off, swing_angles
from stairs.planning.swing_fit import SwingShape, fit_swing
from stairs.planning.time_law import smoothstep
from stairs.robot.parameters import LegGeometry

__all__ = [
    "AIRBORNE",
    "CYCLOID",
    "FLAT",
    "SOLE_PIVOT",
    "TOE_PIVOT",
    "FeetTrajectory",
    "PhaseEvent",
    "cycloid_instant",
    "retimed_cycloid",
]

# Contact states of a foot, used for the support polygon.
FLAT, SOLE_PIVOT, TOE_PIVOT, AIRBORNE = 0, 1, 2, 3

CYCLOID = "swing: cycloid"
"""The event of a swing's Bezier bridge giving way to its cycloid (named once: a refit moves it)."""


def cycloid_instant(path: SwingPath, timing: Timing) -> float:
    """[s] from the step's start at which ``path``'s bridge gives way to its cycloid: its
    blend phase, through the swing's time law (the quintic smoothstep over [t2, t3])."""
    phases = np.linspace(0.0, 1.0, 2001)  # on which the time law is inverted
    return timing.t2 + (timing.t3 - timing.t2) * float(np.interp(path.blend, smoothstep(phases), phases))


def retimed_cycloid(
    events: tuple[PhaseEvent, ...], step: Step, old: SwingPath, new: SwingPath, timing: Timing
) -> tuple[PhaseEvent, ...]:
    """``events`` with step ``step``'s swing ``old`` replaced by ``new``: its cycloid's instant
    moved to the new shape's, every other event as it is."""
    t0 = (step.index - 1) * timing.t3
    before = t0 + cycloid_instant(old, timing)
    moved = [
        PhaseEvent(t0 + cycloid_instant(new, timing), e.leg, e.name)
        if e.name == CYCLOID and e.leg == step.swing_leg and abs(e.time - before) < 1e-9
        else e
        for e in events
    ]
    return tuple(sorted(moved, key=lambda e: (e.time, e.leg)))


@dataclass(frozen=True)
class PhaseEvent:
    """A phase change of one leg: ``time`` in [s], ``leg`` 1 or 2, ``name`` of the new phase."""

    time: float
    leg: int
    name: str


@dataclass(frozen=True)
class FeetTrajectory:
    """Planned feet, independent of the hip strategy.

    Attributes:
        ankle: (2, n, 2) ankle targets [x, z] of leg 1 and leg 2, in [m].
        sole: (2, n) absolute angle of link AS (theta6 / theta8), in [rad].
        toe: (2, n) absolute angle of link ST (theta7 / theta9), in [rad].
        contact: (2, n) contact state (FLAT, SOLE_PIVOT, TOE_PIVOT, AIRBORNE).
        swings: the swing path of each step, in step order.
        events: phase changes in time order.
        shapes: each swing's free parameters and clearance, as solved for the stairs
            (:func:`~stairs.planning.swing_fit.fit_swing`).
    """

    ankle: np.ndarray
    sole: np.ndarray
    toe: np.ndarray
    contact: np.ndarray
    swings: tuple[SwingPath, ...]
    events: tuple[PhaseEvent, ...]
    shapes: tuple[SwingShape, ...] = ()

    def at(self, index: np.ndarray) -> FeetTrajectory:
        """The same feet at the samples ``index`` only (the swings and events as they are)."""
        return replace(
            self, ankle=self.ankle[:, index], sole=self.sole[:, index], toe=self.toe[:, index],
            contact=self.contact[:, index],
        )  # fmt: skip

    def points(self, legs: tuple[LegGeometry, LegGeometry]) -> dict[str, np.ndarray]:
        """Each foot's A, S and T (n, 2) [m] on its targets (``A1`` ... ``T2``, as the planar
        model names them): where the feet are whatever the hip does."""
        points: dict[str, np.ndarray] = {}
        for k, leg in enumerate(legs):
            ankle, sole, toe = np.moveaxis(foot_points(self.ankle[k], self.sole[k], self.toe[k], leg), 1, 0)
            points |= {f"A{k + 1}": ankle, f"S{k + 1}": sole, f"T{k + 1}": toe}
        return points

    @classmethod
    def plan(
        cls,
        t: np.ndarray,
        steps: list[Step],
        stairs: Stairs,
        legs: tuple[LegGeometry, LegGeometry],
        foot: FootParameters,
        timing: Timing,
    ) -> FeetTrajectory:
        """Sample both feet at times ``t`` [s] for the step sequence ``steps``."""
        n = t.size
        ankle = np.empty((2, n, 2))
        sole = np.zeros((2, n))
        toe = np.zeros((2, n))
        contact = np.full((2, n), FLAT)
        # Feet start flat on the landing; each one stays where it was last put down.
        ankle[:] = stairs.ankle(0)
        period = timing.t3
        index = np.minimum((t // period).astype(int), len(steps))
        tau = t - index * period
        swing_s = smoothstep((tau - timing.t2) / (timing.t3 - timing.t2))
        # The same lift-off (and, reversed in time, landing) for every step of a leg: sample it
        # once per leg over the whole time grid and pick the rows each step needs.
        lifts = [lift_off(tau, leg, foot, timing) for leg in legs]
        lands = [lift_off(timing.t2 - tau, leg, foot.landing(), timing) for leg in legs]
        if foot.rigid:
            # A rigid foot pivots on its toe tip as soon as it leaves flat.
            contact_lift = np.where(tau > foot.heel_hold, TOE_PIVOT, FLAT)
            contact_land = np.where(timing.t2 - tau > foot.heel_hold, TOE_PIVOT, FLAT)
        else:
            contact_lift = np.where(tau < timing.t1, SOLE_PIVOT, TOE_PIVOT)
            contact_land = np.where(timing.t2 - tau < timing.t1, SOLE_PIVOT, TOE_PIVOT)
        # The foot turns from its lift-off link angles to its landing ones through the swing.
        sole_swing, toe_swing = swing_angles(swing_s, foot)
        # Steps are contiguous in time: rows [begin, split) lift off, [split, end) swing.
        begins = np.searchsorted(index, np.arange(len(steps) + 1), side="left")
        ends = np.searchsorted(index, np.arange(len(steps) + 1), side="right")
        splits = [
            b + int(np.searchsorted(tau[b:e], timing.t2, side="right")) for b, e in zip(begins, ends, strict=True)
        ]
        swings = []
        shapes: list[SwingShape] = []
        events: list[PhaseEvent] = []
        for k, step in enumerate(steps):
            w = step.swing_leg - 1
            origin, target = stairs.ankle(step.swing_from), stairs.ankle(step.swing_to)
            try:
                shape = fit_swing(origin, target, legs[w], foot, timing, stairs, (step.swing_from, step.swing_to))
            except InfeasiblePlan as err:
                where = f"the swing of leg {step.swing_leg} from tread {step.swing_from} to {step.swing_to}"
                raise InfeasiblePlan(err.field, f"{where}: {err.reason}") from None
            path = SwingPath.between(origin, target, legs[w], replace(foot, theta_c0=shape.theta_c0), timing,
                                     radius=shape.radius)  # fmt: skip
            swings.append(path)
            shapes.append(shape)
            lift = slice(begins[k], splits[k])
            ankle[w, lift] = origin + lifts[w][0][lift]
            sole[w, lift] = lifts[w][1][lift]
            toe[w, lift] = lifts[w][2][lift]
            contact[w, lift] = contact_lift[lift]
            fly = slice(splits[k], ends[k])
            ankle[w, fly] = path.ankle(swing_s[fly])
            sole[w, fly] = sole_swing[fly]
            toe[w, fly] = toe_swing[fly]
            contact[w, fly] = AIRBORNE
            # From the next step on, until the foot moves again, it stands on its target; the
            # landing double support takes the next step's first t2 seconds.
            later = slice(ends[k], None)
            ankle[w, later] = target
            sole[w, later] = 0.0
            toe[w, later] = 0.0
            contact[w, later] = FLAT
            land = slice(begins[k + 1], splits[k + 1])
            ankle[w, land] = target + lands[w][0][land]
            sole[w, land] = lands[w][1][land]
            toe[w, land] = lands[w][2][land]
            contact[w, land] = contact_land[land]
            t0 = (step.index - 1) * period
            if foot.rigid:
                turns = [
                    PhaseEvent(t0 + foot.heel_hold, step.swing_leg, "lift-off: foot rotation about T"),
                    PhaseEvent(t0 + period, step.swing_leg, "landing: foot rotation about T"),
                ]
            else:
                turns = [
                    PhaseEvent(t0, step.swing_leg, "lift-off: sole rotation about S"),
                    PhaseEvent(t0 + timing.t1, step.swing_leg, "lift-off: toe rotation about T"),
                    PhaseEvent(t0 + period, step.swing_leg, "landing: toe rotation about T"),
                    PhaseEvent(t0 + period + timing.t2 - timing.t1, step.swing_leg, "landing: sole rotation about S"),
                ]
            events += [
                *turns,
                PhaseEvent(t0 + timing.t2, step.swing_leg, "swing: Bezier bridge"),
                PhaseEvent(t0 + cycloid_instant(path, timing), step.swing_leg, CYCLOID),
                PhaseEvent(t0 + period + timing.t2 - foot.heel_hold, step.swing_leg, "stance: foot flat"),
            ]
        events.sort(key=lambda e: (e.time, e.leg))
        return cls(ankle, sole, toe, contact, tuple(swings), tuple(events), tuple(shapes))
