"""The planner's validated configuration: what to plan, checked when it is built."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from stairs.exceptions import RequestError
from stairs.ik import SOLVERS, unknown_solver
from stairs.planning.balance import BALANCE_MODES, BALANCED_MODES
from stairs.planning.gait_parameters import FootParameters, Timing
from stairs.planning.hip import STRATEGIES
from stairs.planning.rest_pose import BALANCED_FOOT_MARGIN
from stairs.planning.stairs import Stairs
from stairs.planning.time_grid import sample_count
from stairs.robot.catalogue import REAL_ROBOTS
from stairs.robot.paper_robot import PaperRobot
from stairs.robot.robot import Robot

__all__ = ["LIMITS", "MAX_SAMPLES", "MIN_PHASE_SAMPLES", "PlannerConfig"]

LIMITS = {"rate_hz": (10.0, 2000.0), "steps": (1, 20)}
"""Accepted ranges: sampling rate in [Hz] and number of stair steps (inclusive)."""

MIN_PHASE_SAMPLES = 5
"""Every phase of a step (t1, tp - t1, t2 - tp, t_stop - t2, t3 - t_stop) spans at least this
many samples, so that the derivatives of the metrics are defined."""

MAX_SAMPLES = 2_000_000
"""Most samples over all strategies of one plan (about 1.5 GB of points and joints)."""


@dataclass(frozen=True)
class PlannerConfig:
    """Everything the planner needs, validated when built.

    Built by hand it holds what it is given and the paper's defaults otherwise: a real robot's
    own foot pitches, heel hold, hip lowering and pitch alternatives (``stairs robots``) are
    the request's defaults, which :meth:`~stairs.planning.request.PlanRequest.to_config` fills
    in (``parse_request({"robot": {"name": "g1"}}).to_config()``).

    Attributes:
        robot: the robot, resolved once (the paper's biped by default).
        rise: stair rise in [m]. tread: stair tread in [m]. steps: number of rises.
        strategies: hip strategies to plan, in order.
        timing: step timing (Table III).
        foot: foot angles (Table III).
        rate_hz: sampling rate in [Hz].
        ik: name of the inverse-kinematics solver; None (the default) takes the robot's
            (:attr:`~stairs.robot.robot.Robot.default_ik`), and is replaced by it when built.
        ik_seed: seed of the neural solvers (same seed, same answers).
        balance: ``lipm`` (the paper's one-mass plan), ``multibody`` (its hip moved until the
            full model's ZMP is 1 cm inside the feet) or ``multibody_3d`` (a 3-D robot's hip
            swayed sideways too, the 3-D checks constraints); None takes the robot's default
            (:attr:`~stairs.robot.robot.Robot.default_balance`).
        theta_b_alternatives: further lift-off pitches ``foot.theta_b`` [rad] that :func:`plan`
            tries in turn where the plan at ``foot.theta_b`` is refused (a request fills in the
            robot's own where it leaves theta_b to the robot).
        theta_l_alternatives: further touch-down pitches ``foot.theta_l`` [rad] of a rigid foot,
            tried in turn after those, at ``foot.theta_b`` (a request fills in the robot's own
            where it leaves theta_l to the robot).
    """

    robot: Robot = field(default_factory=PaperRobot)
    rise: float = 0.17
    tread: float = 0.29
    steps: int = 3
    strategies: tuple[str, ...] = tuple(STRATEGIES)
    timing: Timing = field(default_factory=Timing)
    foot: FootParameters = field(default_factory=FootParameters)
    rate_hz: float = 1000.0
    ik: str | None = None
    ik_seed: int = 0
    balance: str | None = None
    theta_b_alternatives: tuple[float, ...] = ()
    theta_l_alternatives: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.robot, Robot):
            raise RequestError("robot", f"must be a Robot (PaperRobot, RealRobot), got {type(self.robot).__name__}")
        lo, hi = LIMITS["rate_hz"]
        if not math.isfinite(self.rate_hz) or not lo <= self.rate_hz <= hi:
            raise RequestError("rate_hz", f"must be within [{lo:g}, {hi:g}] Hz, got {self.rate_hz!r}")
        lo_s, hi_s = LIMITS["steps"]
        if not lo_s <= self.steps <= hi_s:
            raise RequestError("stairs.steps", f"must be within [{lo_s}, {hi_s}], got {self.steps}")
        if not self.strategies:
            raise RequestError("strategies", f"must name at least one of: {', '.join(STRATEGIES)}")
        for i, name in enumerate(self.strategies):
            if name not in STRATEGIES:
                raise RequestError(
                    f"strategies.{i}", f"unknown strategy {name!r}; valid choices: {', '.join(STRATEGIES)}"
                )
        if len(set(self.strategies)) != len(self.strategies):
            raise RequestError("strategies", "lists a strategy twice")
        if self.ik is None:
            object.__setattr__(self, "ik", self.robot.default_ik)  # frozen: set once, here
        if self.balance is None:
            object.__setattr__(self, "balance", self.robot.default_balance)
        if self.balance not in BALANCE_MODES:
            raise RequestError("balance", f"unknown mode {self.balance!r}; valid choices: {', '.join(BALANCE_MODES)}")
        if self.ik not in SOLVERS:
            raise RequestError("ik", unknown_solver(str(self.ik)))
        if not self.robot.toe_joint and not self.foot.rigid:
            # A catalogue robot's defaults are a request's; a URDF robot has none of its own.
            advice = (
                f"; parse_request({{'robot': {{'name': {self.robot.name!r}}}}}).to_config() fills in the robot's own "
                "foot, timing and alternatives"
                if self.robot.name in REAL_ROBOTS
                else ""
            )
            raise RequestError(
                "foot", f"{self.robot.name} has no toe joint: its foot must be rigid (FootParameters.rigid){advice}"
            )
        roll = self.timing.t2 - self.foot.heel_hold  # [s] the rigid foot's roll about its toe
        if self.foot.heel_hold > 0.0 and roll * self.rate_hz < MIN_PHASE_SAMPLES:
            raise RequestError(
                "foot.heel_hold",
                f"must end {MIN_PHASE_SAMPLES} samples before lift-off (timing.t2 = {self.timing.t2:g} s) so that the "
                f"foot has time to roll, got {self.foot.heel_hold:g} s",
            )
        for name, pitches, what in (("theta_b", self.theta_b_alternatives, "lift-off"),
                                    ("theta_l", self.theta_l_alternatives, "touch-down")):  # fmt: skip
            for i, pitch in enumerate(pitches):
                try:
                    self.foot.with_pitch(name, pitch)
                except RequestError as err:
                    raise RequestError(f"foot.{name}_alternatives.{i}", err.reason) from None
                # theta_l None lands at theta_b: that is the pitch already planned.
                current = self.foot.landing().theta_b if name == "theta_l" else self.foot.theta_b
                if pitch in (current, *pitches[:i]):
                    # Each alternative costs a plan: one planned already would be planned again.
                    raise RequestError(
                        f"foot.{name}_alternatives.{i}", f"repeats a {what} pitch already tried ({pitch!r} rad)"
                    )
        if not 0 <= self.ik_seed < 2**63:
            raise RequestError("ik_seed", f"must be within [0, 2^63), got {self.ik_seed}")
        t = self.timing
        phases = {"t1": t.t1, "tp": t.tp - t.t1, "t2": t.t2 - t.tp, "t_stop": t.t_stop - t.t2, "t3": t.t3 - t.t_stop}
        for name, span in phases.items():
            if span * self.rate_hz < MIN_PHASE_SAMPLES:
                raise RequestError(
                    f"timing.{name}",
                    f"the phase ending at timing.{name} lasts {span:g} s, under {MIN_PHASE_SAMPLES} samples at "
                    f"{self.rate_hz:g} Hz; lengthen it or raise rate_hz",
                )
        samples = sample_count(self.steps, t, self.rate_hz) * len(self.strategies)
        if samples > MAX_SAMPLES:
            raise RequestError(
                "timing.t3",
                f"the plan would hold {samples:.0f} samples over all strategies, over the limit of {MAX_SAMPLES}; "
                "shorten the steps, lower rate_hz or plan fewer strategies",
            )

    @property
    def rest_over_foot(self) -> float | None:
        """How far [m] the hip at rest stays inside the stance foot beyond what the paper's rule
        asks (:func:`~stairs.planning.rest_pose.rest_pose`): set for the ``multibody`` balance."""
        return BALANCED_FOOT_MARGIN if self.balance in BALANCED_MODES else None

    def stairs(self) -> Stairs:
        """The stairs, sized for the longer foot."""
        p = self.robot.parameters
        return Stairs(self.rise, self.tread, self.steps, max(p.leg(1).foot, p.leg(2).foot), self.robot.heel)
