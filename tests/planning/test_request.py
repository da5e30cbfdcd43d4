"""The request schema: paper defaults, normalisation, one schema for CLI and service."""

from __future__ import annotations

import math

import pytest

from stairs.exceptions import RequestError
from stairs.planning.balance import BALANCE_MODES
from stairs.planning.gait_parameters import RIGID_HEEL_HOLD, FootParameters, Timing
from stairs.planning.hip import STRATEGIES
from stairs.planning.planner_config import PlannerConfig
from stairs.planning.request import PlanRequest, parse_request
from stairs.robot.parameters import BipedParameters


def test_defaults_are_the_papers_tables() -> None:
    config = parse_request({}).to_config()
    assert config.robot.parameters == BipedParameters(
        l1=0.40, l2=0.40, l3=0.40, l4=0.40, l5=0.30, l6=0.12, l7=0.05, l8=0.12, l9=0.05,
        m1=6, m2=4, m3=6, m4=4, m5=30, m6=0.70, m7=0.15, m8=0.70, m9=0.15,
    )  # fmt: skip
    assert config.timing == Timing(t1=1.00, tp=1.25, t2=1.50, t_stop=3.00, t3=3.50)
    assert config.foot == FootParameters(theta_a=math.pi / 3, theta_b=math.pi / 3, theta_c0=math.pi + 0.01)
    assert config.strategies == ("brachistochrone", "circular", "virtual_slope")
    assert (config.rise, config.tread, config.steps, config.rate_hz) == (0.17, 0.29, 3, 1000.0)


@pytest.mark.parametrize(
    ("robot", "solver"), [("paper_toe_foot", "neural-amortised"), ("talos_legs", "analytic"), ("human", "analytic")]
)
def test_the_default_solver_is_the_robots_and_the_normalised_request_names_it(robot: str, solver: str) -> None:
    request = parse_request({"robot": {"name": robot}})
    assert request.ik == solver
    assert request.model_dump(mode="json")["ik"] == solver
    assert parse_request({"robot": {"name": robot}, "ik": "neural"}).ik == "neural"
    config = request.to_config()
    assert config.ik == solver
    assert PlannerConfig(robot=config.robot, foot=config.foot).ik == solver


def test_normalised_request_round_trips() -> None:
    request = parse_request('{"id": "r-1", "stairs": {"rise": 0.16}, "robot": {"masses": {"m5": 20}}}')
    dumped = request.model_dump(mode="json")
    assert dumped["stairs"] == {"rise": 0.16, "tread": 0.29, "steps": 3}
    assert dumped["robot"]["masses"]["m5"] == 20
    assert dumped["robot"]["links"]["l1"] == 0.40
    assert parse_request(dumped) == request


def test_schema_choices_are_the_registries() -> None:
    from stairs.robot.catalogue import ROBOT_NAMES

    schema = PlanRequest.model_json_schema()
    assert schema["properties"]["strategies"]["items"]["enum"] == list(STRATEGIES)
    assert schema["$defs"]["RobotSpec"]["properties"]["name"]["enum"] == list(ROBOT_NAMES)
    assert schema["properties"]["balance"]["anyOf"][0]["enum"] == list(BALANCE_MODES)
    with pytest.raises(RequestError) as err:
        parse_request({"balance": "sideways"})
    assert (err.value.field, err.value.reason) == (
        "balance",
        "Input should be 'lipm', 'multibody' or 'multibody_3d' (got 'sideways')",
    )


def test_theta_c0_null_means_derive() -> None:
    assert parse_request({"foot": {"theta_c0": None}}).to_config().foot.theta_c0 is None


def test_an_unknown_robot_lists_every_known_one() -> None:
    from stairs.exceptions import RequestError
    from stairs.robot.catalogue import ROBOT_NAMES

    with pytest.raises(RequestError) as err:
        parse_request({"robot": {"name": "atlas"}})
    choices = ", ".join(repr(n) for n in ROBOT_NAMES[:-1]) + f" or {ROBOT_NAMES[-1]!r}"
    assert str(err.value) == f"robot.name: Input should be {choices} (got 'atlas')"


def test_a_real_robot_plans_with_a_rigid_foot_and_its_toe_off_angle() -> None:
    from stairs.robot.catalogue import REAL_ROBOTS

    config = parse_request({"robot": {"name": "talos_legs"}}).to_config()
    assert config.foot.rigid
    assert config.foot.theta_a == 0.0
    assert config.foot.theta_b == REAL_ROBOTS["talos_legs"].toe_off
    # An explicit angle is the caller's; the paper's robot keeps its toe-foot.
    assert parse_request({"robot": {"name": "talos_legs"}, "foot": {"theta_b": 0.45}}).to_config().foot.theta_b == 0.45
    assert not parse_request({}).to_config().foot.rigid
    # Its landing pitch and heel hold: the robot's defaults, or the caller's.
    assert (config.foot.theta_l, config.foot.heel_hold) == (REAL_ROBOTS["talos_legs"].landing, RIGID_HEEL_HOLD)
    romeo = parse_request({"robot": {"name": "romeo"}, "foot": {"heel_hold": 0.3}}).to_config().foot
    assert (romeo.theta_l, romeo.heel_hold) == (None, 0.3)  # Romeo lands at its toe-off pitch
    paper = parse_request({}).to_config().foot
    assert (paper.theta_l, paper.heel_hold) == (None, 0.0)


def test_g1s_own_gait_holds_its_hip_until_lift_off_and_tries_a_flat_landing_too() -> None:
    from stairs.robot.catalogue import REAL_ROBOTS

    g1 = REAL_ROBOTS["g1"]
    request = parse_request({"robot": {"name": "g1"}, "timing": {"t2": 1.4}})
    config = request.to_config()
    assert (config.foot.theta_b, config.foot.theta_l) == (g1.toe_off, g1.landing)
    assert config.theta_l_alternatives == g1.landing_alternatives == (0.0,)
    assert config.timing.t_lower == 1.4  # its own t2: held until the rear foot lifts off
    assert request.timing.t_lower == 1.4  # and so in the normalised request the results carry
    # The caller's choices are kept: a landing pitch of its own drops the robot's alternatives,
    # a null t_lower is the paper's hip.
    own = parse_request({"robot": {"name": "g1"}, "foot": {"theta_l": 0.1}, "timing": {"t_lower": None}}).to_config()
    assert (own.foot.theta_l, own.theta_l_alternatives, own.timing.t_lower) == (0.1, (), None)
    talos = parse_request({"robot": {"name": "talos_legs"}}).to_config()
    assert (talos.theta_l_alternatives, talos.timing.t_lower) == ((), None)


@pytest.mark.parametrize(
    ("foot", "field", "message"),
    [
        ({"theta_l": 0.3}, "foot.theta_l", "a toe-foot lands as it lifts off and turns about S from the start: must be None, got 0.3"),
        ({"heel_hold": 0.2}, "foot.heel_hold", "a toe-foot lands as it lifts off and turns about S from the start: must be 0.0, got 0.2"),
        ({"theta_l_alternatives": [0.1]}, "foot.theta_l_alternatives.0", "a toe-foot lands as it lifts off and turns about S from the start: must be None, got 0.1"),
    ],
)  # fmt: skip
def test_the_paper_robots_toe_foot_has_no_landing_pitch_or_heel_hold(foot: dict, field: str, message: str) -> None:
    with pytest.raises(RequestError) as err:
        parse_request({"foot": foot}).to_config()
    assert (err.value.field, err.value.reason) == (field, message)


@pytest.mark.parametrize(
    ("foot", "field", "message"),
    [
        ({"theta_l": 1.6}, "foot.theta_l", "must be in [0, pi/2) rad, got 1.6"),
        ({"heel_hold": -0.1}, "foot.heel_hold", "Input should be greater than or equal to 0 (got -0.1)"),
        ({"heel_hold": 1.45}, "foot.heel_hold",
         "must end 5 samples before lift-off (timing.t2 = 1.5 s) so that the foot has time to roll, got 1.45 s"),
        ({"theta_l_alternatives": [0.0, 1.6]}, "foot.theta_l_alternatives.1", "must be in [0, pi/2) rad, got 1.6"),
        ({"theta_l": 0.2, "theta_l_alternatives": [0.2]}, "foot.theta_l_alternatives.0",
         "repeats a touch-down pitch already tried (0.2 rad)"),
        ({"theta_l": None, "theta_l_alternatives": [0.6]}, "foot.theta_l_alternatives.0",
         "repeats a touch-down pitch already tried (0.6 rad)"),  # null lands at theta_b, TALOS's 0.6
    ],
)  # fmt: skip
def test_a_rigid_foots_landing_pitch_and_heel_hold_are_checked(foot: dict, field: str, message: str) -> None:
    with pytest.raises(RequestError) as err:
        parse_request({"robot": {"name": "talos_legs"}, "foot": foot, "rate_hz": 50}).to_config()
    assert (err.value.field, err.value.reason) == (field, message)


def test_a_real_robots_normalised_request_round_trips_with_the_angles_planned() -> None:
    from stairs.robot.catalogue import REAL_ROBOTS

    # The service hands the normalised request to its workers, and results carry it.
    request = parse_request({"robot": {"name": "human"}})
    doc = request.model_dump(mode="json")
    assert doc["robot"] == {"name": "human"}  # no links or masses: they are not the human's
    human = REAL_ROBOTS["human"]
    assert (doc["foot"]["theta_a"], doc["foot"]["theta_b"]) == (0.0, human.toe_off)
    assert (doc["foot"]["theta_l"], doc["foot"]["heel_hold"]) == (human.landing, RIGID_HEEL_HOLD)
    assert doc["balance"] == "multibody_3d"  # a 3-D robot's default, filled in
    again = parse_request(doc)
    assert again == request
    assert again.to_config() == request.to_config()


def test_a_lift_off_pitch_left_to_the_robot_brings_the_robots_alternatives() -> None:
    from stairs.robot.catalogue import REAL_ROBOTS

    talos = REAL_ROBOTS["talos_legs"]
    assert talos.toe_off_alternatives  # TALOS has some: deep treads need a steeper lift-off
    left = parse_request({"robot": {"name": "talos_legs"}})
    assert left.foot.theta_b_alternatives == talos.toe_off_alternatives
    assert left.to_config().theta_b_alternatives == talos.toe_off_alternatives
    # A lift-off pitch the request chooses is planned as asked, alternatives only where given.
    chosen = parse_request({"robot": {"name": "talos_legs"}, "foot": {"theta_b": 0.6}})
    assert chosen.to_config().theta_b_alternatives == ()
    both = parse_request({"robot": {"name": "talos_legs"}, "foot": {"theta_b": 0.6, "theta_b_alternatives": [0.8]}})
    assert both.to_config().theta_b_alternatives == (0.8,)
    assert parse_request({}).to_config().theta_b_alternatives == ()  # the paper robot: Table III as it is
    # The normalised request carries them, so that a worker plans the same (and a replay does).
    again = parse_request(left.model_dump(mode="json"))
    assert again.to_config().theta_b_alternatives == talos.toe_off_alternatives


@pytest.mark.parametrize(
    ("foot", "field", "message"),
    [
        ({"theta_b_alternatives": [0.8, 1.7]}, "foot.theta_b_alternatives.1", "must be in [0, pi/2) rad, got 1.7"),
        ({"theta_b_alternatives": [0.5] * 5}, "foot.theta_b_alternatives", "Tuple should have at most 4 items"),
        ({"theta_b": 0.6, "theta_b_alternatives": [0.6]}, "foot.theta_b_alternatives.0",
         "repeats a lift-off pitch already tried (0.6 rad)"),
        ({"theta_b_alternatives": [0.8, 0.8]}, "foot.theta_b_alternatives.1", "repeats a lift-off pitch already tried"),
    ],
)  # fmt: skip
def test_a_bad_lift_off_alternative_is_a_schema_error_naming_it(foot: dict, field: str, message: str) -> None:
    with pytest.raises(RequestError) as err:
        parse_request({"robot": {"name": "talos_legs"}, "foot": foot}).to_config()
    assert err.value.code == "schema"
    assert err.value.field == field
    assert message in err.value.reason
