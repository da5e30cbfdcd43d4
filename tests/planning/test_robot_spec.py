"""The request's robot section: one resolution per request, robot errors named by request field."""

from __future__ import annotations

import json

import pytest

from stairs.exceptions import RequestError
from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.robot.catalogue import REAL_ROBOTS
from stairs.robot.paper_robot import PaperRobot
from stairs.robot.real_robot import RealRobot
from stairs.robot.urdf_text import UrdfText


def _refused(data: dict[str, object]) -> RequestError:
    with pytest.raises(RequestError) as err:
        parse_request(data).to_config()
    assert err.value.code == "schema"
    return err.value


@pytest.mark.slow
def test_the_robot_is_resolved_once_per_request(
    box_biped_robot: dict[str, object], monkeypatch: pytest.MonkeyPatch
) -> None:
    calls: list[int] = []
    parse = UrdfText.parse.__func__  # type: ignore[attr-defined]

    def counting(cls: type[UrdfText], text: str) -> UrdfText:
        calls.append(len(text))
        return parse(cls, text)

    monkeypatch.setattr(UrdfText, "parse", classmethod(counting))
    config = parse_request({"robot": box_biped_robot, "stairs": {"steps": 1}, "rate_hz": 100}).to_config()
    result = plan(config)
    assert calls == [len(str(box_biped_robot["urdf"]))]
    assert result.robot is config.robot
    assert isinstance(config.robot, RealRobot)


def test_each_robot_kind_resolves_to_its_class(box_biped_robot: dict[str, object]) -> None:
    assert isinstance(parse_request({}).to_config().robot, PaperRobot)
    assert parse_request({"robot": {"name": "talos_legs"}}).to_config().robot is RealRobot.load("talos_legs")
    robot = parse_request({"robot": box_biped_robot}).to_config().robot
    assert (robot.name, robot.toe_joint, robot.toe_off) == ("urdf", False, 0.5)


def test_the_default_balance_known_before_the_robot_is_built_is_the_built_robots(
    box_biped_robot: dict[str, object],
) -> None:
    specs = [{}, box_biped_robot, *({"name": name} for name in REAL_ROBOTS)]
    for spec in specs:
        request = parse_request({"robot": spec})
        robot = request.robot.resolve()
        assert request.balance == robot.default_balance == request.to_config().balance
        assert robot.default_balance == ("multibody_3d" if robot.three_dimensional else "multibody")


def test_a_urdf_robots_foot_defaults_follow_its_toe_off(box_biped_robot: dict[str, object]) -> None:
    request = parse_request({"robot": {**box_biped_robot, "toe_off": 0.45}})
    assert (request.foot.theta_a, request.foot.theta_b) == (0.0, 0.45)
    assert request.to_config().foot.rigid
    # The normalised request (what results and workers carry) parses back to itself.
    again = parse_request(request.model_dump(mode="json"))
    assert again == request


@pytest.mark.parametrize(
    ("robot", "field", "reason"),
    [
        ({"name": "urdf"}, "robot", "robot.name 'urdf' needs robot.urdf"),
        (
            {"name": "talos_legs", "urdf": "<robot/>"},
            "robot",
            "urdf applies to robot.name 'urdf' only, not 'talos_legs'",
        ),
        (
            {"name": "paper_toe_foot", "toe_off": 0.4},
            "robot",
            "toe_off applies to robot.name 'urdf' only, not 'paper_toe_foot'",
        ),
    ],
)
def test_sections_that_do_not_fit_the_robot_are_refused(robot: dict[str, object], field: str, reason: str) -> None:
    err = _refused({"robot": robot})
    assert (err.field, err.reason.split(" (got")[0]) == (field, reason)


def test_robot_layer_errors_name_the_request_field(box_biped_robot: dict[str, object]) -> None:
    legs = json.loads(json.dumps(box_biped_robot["legs"]))
    legs[1]["knee"] = "right_knees"
    err = _refused({"robot": {**box_biped_robot, "legs": legs}})
    assert err.field == "robot.legs.1.knee"
    assert err.reason.startswith("'right_knees' is not one of the leg's joints; valid choices: right_hip_yaw,")
    err = _refused({"robot": {**box_biped_robot, "urdf": "<robot name='r'><link name='a'>"}})
    assert (err.field, err.reason) == ("robot.urdf", "is not well-formed XML: no element found: line 1, column 31")
    err = _refused({"robot": {"links": {"l1": 3.0}}})
    assert err.field == "robot.links.l1"


def test_a_urdf_too_long_for_a_request_is_a_schema_error(box_biped_robot: dict[str, object]) -> None:
    err = _refused({"robot": {**box_biped_robot, "urdf": "x" * (256 * 1024 + 1)}})
    assert err.field == "robot.urdf"
    assert err.reason.startswith("String should have at most 262144 characters")


@pytest.mark.slow
def test_a_urdf_robot_plans_and_says_what_was_left_out(box_biped_robot: dict[str, object]) -> None:
    text = str(box_biped_robot["urdf"]).replace(
        '<cylinder radius="0.03" length="0.36"/>', '<mesh filename="package://box/shank.stl"/>'
    )
    request = parse_request({"robot": {**box_biped_robot, "urdf": text}, "stairs": {"steps": 1}, "rate_hz": 100})
    result = plan(request.to_config())
    note = next(w for w in result.warnings if w.startswith("robot.urdf:"))
    assert note == "robot.urdf: mesh geometry left out of 2 links (a request reads no file): left_shank, right_shank"
