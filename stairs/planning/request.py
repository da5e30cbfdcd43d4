"""The request schema shared by ``stairs plan --config`` and the service (pydantic)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from stairs.exceptions import RequestError
from stairs.ik import SOLVERS, unknown_solver
from stairs.planning.balance import BALANCE_MODES
from stairs.planning.gait_parameters import RIGID_HEEL_HOLD, FootParameters, Timing
from stairs.planning.hip import STRATEGIES, choices_text
from stairs.planning.planner import LIMITS, PlannerConfig
from stairs.planning.request_json import load_json, short
from stairs.planning.robot_spec import Links, Masses, RobotSpec

__all__ = [
    "MAX_RISE_M",
    "MAX_SECONDS",
    "MAX_TREAD_M",
    "Links",
    "Masses",
    "PlanRequest",
    "RobotSpec",
    "load_json",
    "parse_request",
]

MAX_RISE_M = 1.0
"""Highest stair rise accepted, in [m] (the planner refuses what a leg cannot reach with its reason)."""

MAX_TREAD_M = 2.0
"""Deepest stair tread accepted, in [m]."""

MAX_SECONDS = 60.0
"""Latest instant of the step timing accepted, in [s]."""

MAX_THETA_B_ALTERNATIVES = 4
"""Most lift-off pitches ``foot.theta_b_alternatives`` may list, and touch-down pitches
``foot.theta_l_alternatives``: each refused one costs a plan."""


_DEFAULT_TIMING = Timing()
_DEFAULT_FOOT = FootParameters()

Seconds = Annotated[float, Field(gt=0.0, le=MAX_SECONDS, allow_inf_nan=False)]
Angle = Annotated[float, Field(allow_inf_nan=False)]


def _known(registry: Any, kind: str) -> Any:
    def check(value: str) -> str:
        if value not in registry:
            raise ValueError(f"Input should be {choices_text(list(registry))}")
        return value

    check.__name__ = f"_known_{kind}"
    return check


def _enum(registry: Any) -> Any:
    # Read when the schema is made, so that a strategy registered later is listed too.
    def extra(schema: dict[str, Any]) -> None:
        schema["enum"] = list(registry)

    return extra


_known_strategy = _known(STRATEGIES, "strategy")
BalanceMode = Annotated[
    str, AfterValidator(_known(BALANCE_MODES, "balance")), Field(json_schema_extra=_enum(BALANCE_MODES))
]
"""A name in :data:`~stairs.planning.balance.BALANCE_MODES`."""
StrategyName = Annotated[str, AfterValidator(_known_strategy), Field(json_schema_extra=_enum(STRATEGIES))]
"""A name in :data:`~stairs.planning.hip.STRATEGIES`."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class StairsSpec(_Strict):
    """Rise and tread in [m]; steps is the number of rises from landing to floor."""

    rise: Annotated[float, Field(gt=0.0, le=MAX_RISE_M, allow_inf_nan=False)] = 0.17
    tread: Annotated[float, Field(gt=0.0, le=MAX_TREAD_M, allow_inf_nan=False)] = 0.29
    steps: Annotated[int, Field(ge=LIMITS["steps"][0], le=LIMITS["steps"][1])] = 3


class TimingSpec(_Strict):
    """Step timing in [s] (Table III)."""

    t1: Seconds = _DEFAULT_TIMING.t1
    tp: Seconds = _DEFAULT_TIMING.tp
    t2: Seconds = _DEFAULT_TIMING.t2
    t_stop: Seconds = _DEFAULT_TIMING.t_stop
    t3: Seconds = _DEFAULT_TIMING.t3
    t_lower: Seconds | None = _DEFAULT_TIMING.t_lower


class FootSpec(_Strict):
    """Foot angles in [rad] (Table III); theta_c0 null derives it from the stairs. theta_c0 is the
    swing fit's starting point: kept where the foot clears the stairs by 1 cm, else adapted."""

    theta_a: Angle = _DEFAULT_FOOT.theta_a
    theta_b: Angle = _DEFAULT_FOOT.theta_b
    theta_c0: Angle | None = _DEFAULT_FOOT.theta_c0
    theta_l: Angle | None = _DEFAULT_FOOT.theta_l
    """A rigid foot's pitch at touch-down [rad]; unset, the robot's own landing pitch (whatever
    theta_b is), or theta_b where the robot has none; null lands at theta_b."""
    heel_hold: Annotated[float, Field(ge=0.0, le=MAX_SECONDS, allow_inf_nan=False)] = _DEFAULT_FOOT.heel_hold
    """[s] a rigid foot stays flat this long into double support before it rolls about its toe
    (the robot's default: 0.2 s without a toe joint, 0 with one)."""
    theta_b_alternatives: Annotated[tuple[Angle, ...], Field(max_length=MAX_THETA_B_ALTERNATIVES)] = ()
    """Further lift-off pitches [rad], tried in turn where the plan at theta_b is refused (the
    first that plans is answered, its theta_b in the result's ``foot`` and ``warnings``);
    unset with theta_b unset, the robot's own (TALOS: 0.9, 0.75), else none."""
    theta_l_alternatives: Annotated[tuple[Angle, ...], Field(max_length=MAX_THETA_B_ALTERNATIVES)] = ()
    """Further touch-down pitches [rad] of a rigid foot, tried in turn (after theta_b's) where the
    plan at theta_l is refused, at the request's theta_b; unset with theta_l unset, the robot's
    own (G1: 0), else none."""


class OutputsSpec(_Strict):
    """Which per-sample series the result JSON carries (metrics are always there)."""

    joints: bool = True
    points: bool = True
    targets: bool = True
    zmp: bool = True
    recording: bool = False
    ik: bool = False
    """Per-sample solver iterations and residuals [m] of both legs."""
    configuration: bool = False
    """The robot model's Pinocchio configuration q per sample: for a real robot the model as
    ``example_robot_data.load(name)`` gives it (base position [m], base quaternion, then its
    joints [rad]); for the paper robot its planar model (hip x, z [m], then the joints
    theta1..theta9 in the model's order [rad]), so that anyone can recompute the ZMP."""
    simulation: bool = False
    """Play each strategy in MuJoCo after planning (``stairs simulate``'s default simulator: a
    real robot's free root, its collision geometry, PD plus the plan's inverse dynamics) and
    report it in ``plans.<s>.simulation`` (standing, fall time [s], errors [m, rad], slip [m],
    saturation, force error; docs/simulate.md), the simulated root in the recording."""
    format: Literal["json", "arrow"] = "json"
    """Where the per-sample series go: the JSON document (``json``), or an Apache Arrow IPC
    stream beside it (``arrow``: ``plan.arrow``, the service's reply of encoding
    ``application/vnd.apache.arrow.stream``), the document then holding the rest."""


class PlanRequest(_Strict):
    """A stair-descent request; every field is optional and defaults to the paper's values."""

    id: Annotated[str, Field(min_length=1, max_length=128, pattern=r"^[A-Za-z0-9_.:-]+$")] | None = None
    robot: RobotSpec = Field(default_factory=RobotSpec)
    stairs: StairsSpec = Field(default_factory=StairsSpec)
    strategies: Annotated[list[StrategyName], Field(min_length=1)] = Field(default_factory=lambda: list(STRATEGIES))
    timing: TimingSpec = Field(default_factory=TimingSpec)
    foot: FootSpec = Field(default_factory=FootSpec)
    rate_hz: Annotated[float, Field(ge=LIMITS["rate_hz"][0], le=LIMITS["rate_hz"][1], allow_inf_nan=False)] = 1000.0
    ik: str | None = None
    """The leg IK solver (:data:`~stairs.ik.SOLVERS`); unset, the robot's default:
    ``neural-amortised`` for the paper's robot, ``analytic`` (the closed form) for the others."""
    ik_seed: Annotated[int, Field(ge=0, lt=2**63)] = 0
    balance: BalanceMode | None = None
    """``lipm``: the paper's one-mass plan; ``multibody``: its hip x moved until the full
    model's ZMP is 1 cm inside the feet at every sample, or the request is refused
    (``infeasible`` on ``balance``; stairs/planning/balance.py); ``multibody_3d`` (a 3-D robot):
    the hip swayed over each stance sole as well, the 3-D checks constraints. Unset, the robot's
    default: ``multibody_3d`` for a 3-D robot, ``multibody`` for the paper's planar one
    (``lipm`` reproduces its Table IV); validation fills it in."""
    outputs: OutputsSpec = Field(default_factory=OutputsSpec)

    @field_validator("ik")
    @classmethod
    def _known_solver(cls, value: str | None) -> str | None:
        if value is not None and value not in SOLVERS:
            raise ValueError(unknown_solver(value))
        return value

    @field_validator("strategies")
    @classmethod
    def _each_once(cls, value: list[str]) -> list[str]:
        if len(set(value)) != len(value):
            raise ValueError("lists a strategy twice")  # the planner's own words (PlannerConfig)
        return value

    @model_validator(mode="after")
    def _robot_default_solver(self) -> PlanRequest:
        # As for the foot below: the normalised request names the solver actually used.
        if self.ik is None:
            object.__setattr__(self, "ik", self.robot.default_ik())
        return self

    @property
    def solver(self) -> str:
        """The IK solver's name: ``ik``, which validation fills in with the robot's default."""
        return self.ik or self.robot.default_ik()

    @property
    def balance_mode(self) -> str:
        """The balance planned: ``balance``, which validation fills in with the robot's default."""
        return self.balance or self.robot.default_balance()

    @model_validator(mode="after")
    def _the_robots_balance(self) -> PlanRequest:
        if self.balance is None:
            object.__setattr__(self, "balance", self.robot.default_balance())  # frozen: set once, here
        return self

    @model_validator(mode="after")
    def _a_real_foot_is_rigid(self) -> PlanRequest:
        # Applied here, not in to_config, so that the normalised request (results, the
        # service's hand-over to its workers) carries the angles actually planned.
        if self.robot.toe_joint:
            return self
        if "theta_a" in self.foot.model_fields_set and self.foot.theta_a != 0.0:
            # Not a ValueError: pydantic lets it through with its field, where it would name none.
            raise RequestError(
                "foot.theta_a",
                f"{self.robot.name} has no toe joint, so its foot cannot turn about S: must be 0, "
                f"got {self.foot.theta_a!r}",
            )
        update: dict[str, float | tuple[float, ...] | None] = {"theta_a": 0.0}
        if "theta_b" not in self.foot.model_fields_set:
            update["theta_b"] = self.robot.default_toe_off()
            if "theta_b_alternatives" not in self.foot.model_fields_set:
                update["theta_b_alternatives"] = self.robot.default_toe_off_alternatives()
        if "theta_l" not in self.foot.model_fields_set:
            update["theta_l"] = self.robot.default_landing()
            if "theta_l_alternatives" not in self.foot.model_fields_set:
                update["theta_l_alternatives"] = self.robot.default_landing_alternatives()
        if "heel_hold" not in self.foot.model_fields_set:
            update["heel_hold"] = RIGID_HEEL_HOLD
        object.__setattr__(self, "foot", self.foot.model_copy(update=update))  # frozen: set once, here
        return self

    @model_validator(mode="after")
    def _the_robots_hip_lowering(self) -> PlanRequest:
        # In the normalised request too, as the foot's defaults above.
        if "t_lower" not in self.timing.model_fields_set and self.robot.lowers_at_lift_off():
            object.__setattr__(self, "timing", self.timing.model_copy(update={"t_lower": self.timing.t2}))
        return self

    def to_config(self) -> PlannerConfig:
        """The planner's validated configuration, with the robot resolved once (raises
        RequestError for bad values, naming the request field).

        A real robot plans with its derived planar geometry; without a toe joint its foot is
        rigid: it cannot turn about S, so ``foot.theta_a`` is 0 unless given (and must then be
        0), and ``foot.theta_b`` defaults to the robot's toe-off angle (docs/robots.md); the
        request's validation puts both in.
        """
        robot = self.robot.resolve()
        foot = self.foot.model_dump()
        alternatives = tuple(foot.pop("theta_b_alternatives"))
        landings = tuple(foot.pop("theta_l_alternatives"))
        foot["rigid"] = not robot.toe_joint
        return PlannerConfig(
            robot=robot,
            rise=self.stairs.rise,
            tread=self.stairs.tread,
            steps=self.stairs.steps,
            strategies=tuple(self.strategies),
            timing=Timing(**self.timing.model_dump()),
            foot=FootParameters(**foot),
            rate_hz=self.rate_hz,
            ik=self.ik,
            ik_seed=self.ik_seed,
            balance=self.balance,
            theta_b_alternatives=alternatives,
            theta_l_alternatives=landings,
        )


def parse_request(data: str | bytes | dict[str, Any]) -> PlanRequest:
    """Validate a request from JSON text or a decoded object.

    Raises:
        RequestError: naming the first offending field (dotted path) and why; the message
            lists every problem found.
    """
    if isinstance(data, (str, bytes)):
        data = load_json(data)
    if not isinstance(data, dict):
        raise RequestError(None, f"request must be a JSON object, got {type(data).__name__}")
    try:
        request = PlanRequest.model_validate(data)
    except ValidationError as err:
        problems = []
        for e in err.errors():
            where = ".".join(str(p) for p in e["loc"]) or None
            got = e.get("input")
            shown = "" if isinstance(got, (dict, list)) or got is None else f" (got {short(got)})"
            message = e["msg"].removeprefix("Value error, ")
            problems.append((where, f"{message}{shown}"))
        first, reason = problems[0]
        if len(problems) > 1:
            reason += "; also " + "; ".join(f"{w}: {m}" for w, m in problems[1:])
        raise RequestError(first, reason) from None
    return request
