"""The request's ``robot`` section, and the one place a request's robot is resolved."""

from __future__ import annotations

from typing import Annotated, Any

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    SerializerFunctionWrapHandler,
    model_serializer,
    model_validator,
)

from stairs.exceptions import InvalidParameter, InvalidRobotModel, RequestError
from stairs.planning.hip import choices_text
from stairs.robot.catalogue import PAPER_ROBOT, REAL_ROBOTS, ROBOT_NAMES, URDF_ROBOT
from stairs.robot.parameters import MAX_LENGTH_M, MAX_MASS_KG, BipedParameters
from stairs.robot.robot import Robot, default_balance
from stairs.robot.robot_description import LegChain, RobotDescription
from stairs.robot.urdf_text import MAX_URDF_BYTES

__all__ = ["DEFAULT_URDF_TOE_OFF", "LegSpec", "Links", "Masses", "RobotSpec"]

DEFAULT_URDF_TOE_OFF = 0.5
"""A URDF robot's default ``toe_off`` (lift-off pitch), in [rad]: TALOS's, the middle of the
window measured for the catalogue's robots (docs/robots.md)."""

_DEFAULT_ROBOT = BipedParameters()

Length = Annotated[float, Field(gt=0.0, le=MAX_LENGTH_M, allow_inf_nan=False)]
Mass = Annotated[float, Field(gt=0.0, le=MAX_MASS_KG, allow_inf_nan=False)]
Name = Annotated[str, Field(min_length=1, max_length=128)]


def _known_robot(value: str) -> str:
    if value not in ROBOT_NAMES:
        raise ValueError(f"Input should be {choices_text(list(ROBOT_NAMES))}")
    return value


def _robot_choices(schema: dict[str, Any]) -> None:
    schema["enum"] = list(ROBOT_NAMES)


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Links(_Strict):
    """Link lengths l1..l9 in [m] (Table I): thighs l1, l3; shanks l2, l4; torso l5; soles l6, l8; toes l7, l9."""

    l1: Length = _DEFAULT_ROBOT.l1
    l2: Length = _DEFAULT_ROBOT.l2
    l3: Length = _DEFAULT_ROBOT.l3
    l4: Length = _DEFAULT_ROBOT.l4
    l5: Length = _DEFAULT_ROBOT.l5
    l6: Length = _DEFAULT_ROBOT.l6
    l7: Length = _DEFAULT_ROBOT.l7
    l8: Length = _DEFAULT_ROBOT.l8
    l9: Length = _DEFAULT_ROBOT.l9


class Masses(_Strict):
    """Link masses m1..m9 in [kg] (Table I), numbered like the links."""

    m1: Mass = _DEFAULT_ROBOT.m1
    m2: Mass = _DEFAULT_ROBOT.m2
    m3: Mass = _DEFAULT_ROBOT.m3
    m4: Mass = _DEFAULT_ROBOT.m4
    m5: Mass = _DEFAULT_ROBOT.m5
    m6: Mass = _DEFAULT_ROBOT.m6
    m7: Mass = _DEFAULT_ROBOT.m7
    m8: Mass = _DEFAULT_ROBOT.m8
    m9: Mass = _DEFAULT_ROBOT.m9


class LegSpec(_Strict):
    """One leg of a URDF robot, by the URDF's names: its joints from the pelvis to the foot, which
    of them are the hip, knee and ankle pitch joints, and the sole frame the IK drives."""

    joints: Annotated[list[Name], Field(min_length=3, max_length=12)]
    hip: Name
    knee: Name
    ankle: Name
    sole: Name


class RobotSpec(_Strict):
    """Which robot: the paper's (with optional overrides of any link length or mass), a biped of
    example-robot-data, whose geometry comes from its model, or ``urdf``: a biped given here as
    URDF text with its two legs (docs/robots.md)."""

    name: Annotated[str, AfterValidator(_known_robot), Field(json_schema_extra=_robot_choices)] = PAPER_ROBOT
    links: Links = Field(default_factory=Links)
    masses: Masses = Field(default_factory=Masses)
    urdf: Annotated[str, Field(min_length=1, max_length=MAX_URDF_BYTES)] | None = None
    """URDF text (``name`` = ``urdf``): primitive shapes; meshes are left out, no file is read."""
    legs: Annotated[list[LegSpec], Field(min_length=2, max_length=2)] | None = None
    """Leg 1 (left) and leg 2 (right) of the URDF robot."""
    toe_off: Annotated[float, Field(gt=0.0, lt=1.5, allow_inf_nan=False)] | None = None
    """The URDF robot's default lift-off pitch ``foot.theta_b``, in [rad]."""

    @model_validator(mode="after")
    def _sections_fit_the_robot(self) -> RobotSpec:
        if self.name != PAPER_ROBOT:
            for section in ("links", "masses"):
                if getattr(self, section).model_fields_set:
                    raise ValueError(
                        f"{section} overrides apply to {PAPER_ROBOT} only; {self.name} takes its own from its model"
                    )
        for section in ("urdf", "legs", "toe_off"):
            given = section in self.model_fields_set
            if given and self.name != URDF_ROBOT:
                raise ValueError(f"{section} applies to robot.name {URDF_ROBOT!r} only, not {self.name!r}")
            if not given and self.name == URDF_ROBOT and section != "toe_off":
                raise ValueError(f"robot.name {URDF_ROBOT!r} needs robot.{section}")
        return self

    @model_serializer(mode="wrap")
    def _without_unused_sections(self, handler: SerializerFunctionWrapHandler) -> dict[str, Any]:
        # A real robot's normalised request has no links or masses: they are not its own, and
        # parsing them back would read as overrides; only a URDF robot has urdf and legs.
        data: dict[str, Any] = handler(self)
        if self.name != PAPER_ROBOT:
            data.pop("links", None)
            data.pop("masses", None)
        if self.name != URDF_ROBOT:
            for section in ("urdf", "legs", "toe_off"):
                data.pop(section, None)
        return data

    @property
    def whole_body(self) -> bool:
        """Whether this robot's plan solves a whole-body IK (all but the paper's planar biped)."""
        return self.name != PAPER_ROBOT

    @property
    def toe_joint(self) -> bool:
        """Whether this robot's feet bend at the toe (known without building the robot)."""
        return self.name == PAPER_ROBOT or (self.name in REAL_ROBOTS and REAL_ROBOTS[self.name].toe_joint)

    def default_ik(self) -> str:
        """The robot's default ``ik`` solver (known without building the robot)."""
        from stairs.robot.paper_robot import DEFAULT_PAPER_IK

        return DEFAULT_PAPER_IK if self.name == PAPER_ROBOT else "analytic"

    def default_balance(self) -> str:
        """The robot's default ``balance`` (:func:`~stairs.robot.robot.default_balance`, known
        without building the robot: every robot but the paper's is 3-D)."""
        return default_balance(three_dimensional=self.whole_body)

    def default_toe_off(self) -> float:
        """The robot's default ``foot.theta_b``, in [rad] (known without building the robot)."""
        if self.name in REAL_ROBOTS:
            return REAL_ROBOTS[self.name].toe_off
        return self.toe_off if self.toe_off is not None else DEFAULT_URDF_TOE_OFF

    def default_toe_off_alternatives(self) -> tuple[float, ...]:
        """The robot's default ``foot.theta_b_alternatives`` [rad] (none for the paper's robot
        and a URDF robot)."""
        return REAL_ROBOTS[self.name].toe_off_alternatives if self.name in REAL_ROBOTS else ()

    def default_landing(self) -> float | None:
        """The robot's default ``foot.theta_l`` [rad] (None: it lands at ``foot.theta_b``)."""
        return REAL_ROBOTS[self.name].landing if self.name in REAL_ROBOTS else None

    def default_landing_alternatives(self) -> tuple[float, ...]:
        """The robot's default ``foot.theta_l_alternatives`` [rad] (none but a catalogue robot's)."""
        return REAL_ROBOTS[self.name].landing_alternatives if self.name in REAL_ROBOTS else ()

    def lowers_at_lift_off(self) -> bool:
        """Whether the robot's default ``timing.t_lower`` is ``timing.t2`` (its hip held until
        the rear foot lifts off), else null (the paper's hip, lowering from the step's start)."""
        return self.name in REAL_ROBOTS and REAL_ROBOTS[self.name].lowers_at_lift_off

    def resolve(self) -> Robot:
        """The robot itself, built once per request; errors of the robot layer name their
        request field (``robot.links.l1``, ``robot.urdf``, ``robot.legs.0.knee``)."""
        if self.name == PAPER_ROBOT:
            from stairs.robot.paper_robot import PaperRobot

            try:
                return PaperRobot(BipedParameters(**self.links.model_dump(), **self.masses.model_dump()))
            except InvalidParameter as err:
                group = "links" if err.parameter.startswith("l") else "masses"
                raise RequestError(f"robot.{group}.{err.parameter}", err.reason) from None
        from stairs.robot.real_robot import RealRobot  # loads Pinocchio's parsers: real robots only

        try:
            if self.name != URDF_ROBOT:
                return RealRobot.load(self.name)
            return RealRobot.from_urdf(str(self.urdf), self.description())
        except InvalidRobotModel as err:
            raise RequestError(f"robot.{err.part}", err.reason) from None

    def description(self) -> RobotDescription:
        """A URDF robot's description from ``legs``."""
        if self.legs is None:
            raise RequestError("robot.legs", f"robot.name {URDF_ROBOT!r} needs robot.legs")
        left, right = (LegChain(tuple(leg.joints), leg.hip, leg.knee, leg.ankle, leg.sole) for leg in self.legs)
        return RobotDescription(URDF_ROBOT, "a biped from the request's URDF", (left, right), self.default_toe_off())
