"""Every kind of bad input gets an error that names the field and the reason."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stairs.exceptions import InfeasiblePlan, RequestError, StairsError
from stairs.planning.planner import plan
from stairs.planning.request import parse_request


def _fail(data: Any) -> StairsError:
    with pytest.raises(StairsError) as err:
        plan(parse_request(data).to_config())
    return err.value


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"stairs": {"rise": -0.1}}, "stairs.rise: Input should be greater than 0 (got -0.1)"),
        ({"stairs": {"rise": 0}}, "stairs.rise: Input should be greater than 0 (got 0)"),
        ({"stairs": {"tread": 0.0}}, "stairs.tread: Input should be greater than 0 (got 0.0)"),
        ({"stairs": {"rise": float("nan")}}, "stairs.rise: Input should be a finite number (got nan)"),
        ({"stairs": {"tread": float("inf")}}, "stairs.tread: Input should be a finite number (got inf)"),
        (
            {"strategies": ["brachistochrone", "spline"]},
            "strategies.1: Input should be 'brachistochrone', 'circular' or 'virtual_slope' (got 'spline')",
        ),
        ({"strategies": []}, "strategies: List should have at least 1 item after validation, not 0"),
        ({"rate_hz": 1e6}, "rate_hz: Input should be less than or equal to 2000 (got 1000000.0)"),
        ({"rate_hz": 1}, "rate_hz: Input should be greater than or equal to 10 (got 1)"),
        ({"stairs": {"steps": 0}}, "stairs.steps: Input should be greater than or equal to 1 (got 0)"),
        ({"stairs": {"steps": 21}}, "stairs.steps: Input should be less than or equal to 20 (got 21)"),
        (
            {"ik": "jacobian"},
            "ik: unknown solver 'jacobian'; valid choices: analytic, neural, neural-amortised, neural-paper "
            "(got 'jacobian')",
        ),
        ({"ik_seed": -1}, "ik_seed: Input should be greater than or equal to 0 (got -1)"),
        (
            {"robot": {"name": "atlas"}},
            "robot.name: Input should be 'paper_toe_foot', 'talos_legs', 'romeo', 'g1', 'human' or 'urdf' (got 'atlas')",
        ),
        (
            {"robot": {"name": "g1", "links": {"l1": 0.5}}},
            "robot: links overrides apply to paper_toe_foot only; g1 takes its own from its model",
        ),
        (
            {"robot": {"name": "talos_legs"}, "foot": {"theta_a": 0.3}},
            "foot.theta_a: talos_legs has no toe joint, so its foot cannot turn about S: must be 0, got 0.3",
        ),
        (
            {"robot": {"name": "human"}, "stairs": {"rise": 0.15, "tread": 0.26}},
            "stairs.tread: 0.2600 m is shorter than the foot (0.2074 m) and its heel (0.0639 m) plus the toe "
            "setback (0.01 m): the foot does not fit on a tread",
        ),
        ({"robot": {"links": {"l2": -1}}}, "robot.links.l2: Input should be greater than 0 (got -1)"),
        ({"stairs": {"height": 0.2}}, "stairs.height: Extra inputs are not permitted (got 0.2)"),
        (
            {"timing": {"t2": 0.9}},
            "timing.t2: must be later than timing.tp (1.25 s), got 0.9 s: the instants must be strictly "
            "increasing, t1 < tp < t2 < t_stop < t3",
        ),
        (
            {"timing": {"t_stop": 3.5}},
            "timing.t3: must be later than timing.t_stop (3.5 s), got 3.5 s: the instants must be strictly "
            "increasing, t1 < tp < t2 < t_stop < t3",
        ),
        (
            {"timing": {"t_lower": 3.0}},
            "timing.t_lower: must be a time within (0, timing.t_stop = 3.0 s), or null for the paper's hip that "
            "lowers from the step's start, got 3.0",
        ),
        (
            {"foot": {"theta_c0": 3.0}},
            "foot.theta_c0: must be in [pi, 2 pi) rad so that the cycloid starts at or after its top, got 3.0; "
            "use null to derive it from the stairs",
        ),
        ({"foot": {"theta_a": 2.0}}, "foot.theta_a: must be in [0, pi/2) rad, got 2.0"),
        (
            {"stairs": {"tread": 0.15}},
            "stairs.tread: 0.1500 m is shorter than the foot (0.1700 m) plus the toe setback (0.01 m): the foot "
            "does not fit on a tread",
        ),
    ],
)
def test_malformed_requests(data: dict[str, Any], message: str) -> None:
    err = _fail(data)
    assert isinstance(err, RequestError)
    assert str(err) == message


def test_not_json_and_not_an_object() -> None:
    with pytest.raises(RequestError, match=r"^request is not valid JSON: Expecting value"):
        parse_request("rise = 1")
    with pytest.raises(RequestError, match=r"^request must be a JSON object, got list$"):
        parse_request("[1, 2]")


def test_rise_the_leg_cannot_reach() -> None:
    err = _fail({"stairs": {"rise": 0.45, "tread": 0.5}, "foot": {"theta_c0": None}})
    assert isinstance(err, InfeasiblePlan)
    assert err.field == "stairs.rise"
    assert "too high for this robot" in err.reason
    assert "below the squat limit 0.4000 m" in err.reason


@pytest.mark.slow
def test_steep_stairs_plan_the_brachistochrone_that_ends_before_its_bottom() -> None:
    # dx/dz = 1.47 < pi/2: the paper's arc (horizontal at its end) does not exist; the cycloid
    # from its cusp does.
    data = {"stairs": {"rise": 0.19, "tread": 0.28}, "strategies": ["brachistochrone"], "rate_hz": 100}
    sp = plan(parse_request(data).to_config()).plans["brachistochrone"]
    curve = next(c for c in sp.curves if c)
    assert curve["theta_H"] == 0.0
    assert 0.0 < curve["theta_end"] < math.pi


@pytest.mark.slow
def test_a_rise_the_arc_cannot_descend_is_refused_with_the_numbers() -> None:
    err = _fail({"stairs": {"rise": 0.30}, "strategies": ["circular"]})
    assert err.field == "stairs"
    assert err.reason.startswith("circular: the hip descends 0.3000 m over 0.2900 m")


@pytest.mark.slow
def test_stairs_where_no_swing_clears_the_nosing() -> None:
    # A 0.20 m tread under a 0.24 m rise (outside the building-code envelope): no theta_c0 and
    # cycloid radius keep the paper's foot (0.17 m, toe down at theta_b) 1 cm from the nosing it
    # leaves and the riser below it; the refusal gives the best shape and what it leaves.
    err = _fail({"stairs": {"rise": 0.24, "tread": 0.20}, "strategies": ["circular"], "rate_hz": 100})
    assert err.field == "stairs"
    assert err.reason.startswith(
        "the swing of leg 1 from tread 0 to 1: no swing of theta_c0 in [pi, 2 pi) and cycloid radius up to 0.9600 m "
        "keeps the foot 0.01 m from the stairs: the best found, theta_c0 = "
    )
    left = re.fullmatch(r".* rad and radius (\d\.\d{4}) m, leaves (-?\d\.\d{4}) m", err.reason)
    assert left is not None, err.reason
    assert float(left[1]) <= 0.96
    assert float(left[2]) < 0.01


def test_duplicate_strategy() -> None:
    err = _fail({"strategies": ["circular", "circular"]})
    assert str(err) == "strategies: lists a strategy twice"


def test_phases_too_short_for_the_rate_and_plans_too_big() -> None:
    tiny = {"timing": {"t1": 1e-3, "tp": 1.5e-3, "t2": 2e-3, "t_stop": 3e-3, "t3": 4e-3}, "rate_hz": 50}
    err = _fail(tiny)
    assert str(err) == (
        "timing.t1: the phase ending at timing.t1 lasts 0.001 s, under 5 samples at 50 Hz; lengthen it or raise rate_hz"
    )
    err = _fail({"timing": {"t3": 60.0}, "stairs": {"steps": 20}, "rate_hz": 2000})
    assert err.field == "timing.t3"
    assert "over the limit of 2000000" in err.reason


def test_ankle_too_close_to_the_hip_is_named_as_such() -> None:
    import numpy as np

    from stairs.exceptions import TargetOutOfReach
    from stairs.ik import AnalyticIK
    from stairs.robot.parameters import LegGeometry

    leg = LegGeometry(0.5, 0.3, 0.12, 0.05)
    with pytest.raises(TargetOutOfReach) as err:
        AnalyticIK().solve(np.array([[0.0, -0.1]]), leg, 1)
    assert str(err.value) == (
        "stairs: leg 1 cannot reach its ankle target at sample 0: hip to ankle 0.1000 m < 0.2000 m, "
        "the closest a fully bent knee brings it"
    )


def test_config_sections_that_are_not_objects(tmp_path: Path) -> None:
    import json

    from stairs.service.cli import main

    config = tmp_path / "bad.json"
    for value in (5, "ab", [["rise", 0.16]]):
        config.write_text(json.dumps({"stairs": value}))
        assert main(["plan", "--config", str(config), "--quiet"]) == 2
        assert main(["plan", "--config", str(config), "--steps", "1", "--quiet"]) == 2


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('{"stairs": {"steps": ' + "9" * 5000 + "}}", "stairs.steps: Input should be a finite number (got inf)"),
        ('{"ik_seed": -' + "9" * 4400 + "}", "ik_seed: Input should be a finite number (got -inf)"),
        ('{"robot": {"links": {"l1": 1e200}}}', "robot.links.l1: Input should be less than or equal to 2 (got 1e+200)"),
        ('{"robot": {"masses": {"m5": 1e6}}}', "robot.masses.m5: Input should be less than or equal to 500 (got 1000000.0)"),
        ('{"stairs": {"rise": 3.0}}', "stairs.rise: Input should be less than or equal to 1 (got 3.0)"),
        ('{"stairs": {"tread": 1e300}}', "stairs.tread: Input should be less than or equal to 2 (got 1e+300)"),
        ('{"timing": {"t3": 1e9}}', "timing.t3: Input should be less than or equal to 60 (got 1000000000.0)"),
        ('{"id": "' + "a" * 200 + '"}', "id: String should have at most 128 characters (got '" + "a" * 76 + "...)"),
        ('{"strategies": ["circular", "circular", "circular", "circular"]}', "strategies: lists a strategy twice"),
        ("[" * 100_000 + "]" * 100_000, "request is nested too deeply to be read"),
    ],
)  # fmt: skip
def test_numbers_out_of_any_physical_range_are_schema_errors(text: str, message: str) -> None:
    # Python's own int and float limits (4300 digits, overflow) must never surface as a crash.
    with pytest.raises(RequestError) as err:
        parse_request(text)
    assert str(err.value) == message


def test_link_lengths_are_bounded_in_the_parameters_too() -> None:
    # The robot layer names its own parameter; the request layer maps it to the request's path.
    from stairs.exceptions import InvalidParameter
    from stairs.planning.request import PlanRequest
    from stairs.robot.parameters import BipedParameters

    with pytest.raises(InvalidParameter) as low:
        BipedParameters(l1=1e200)
    assert (str(low.value), low.value.parameter, low.value.value) == (
        "l1: must be in (0, 2] m, got 1e+200",
        "l1",
        1e200,
    )
    request = PlanRequest.model_construct(robot=PlanRequest().robot.model_copy(
        update={"masses": PlanRequest().robot.masses.model_copy(update={"m3": -1.0})}))  # fmt: skip
    with pytest.raises(RequestError) as high:
        request.to_config()
    assert str(high.value) == "robot.masses.m3: must be in (0, 500] kg, got -1.0"


_JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=20),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4),
    max_leaves=20,
)
_KEYS = ["id", "robot", "stairs", "strategies", "timing", "foot", "rate_hz", "ik", "ik_seed", "outputs",
         "name", "links", "masses", "rise", "tread", "steps", "l1", "m5", "t1", "t3", "theta_a", "theta_c0"]  # fmt: skip
_REQUEST = st.recursive(_JSON, lambda inner: st.dictionaries(st.sampled_from(_KEYS), inner, max_size=5), max_leaves=25)


@pytest.mark.slow
@given(_REQUEST)
@settings(max_examples=300, deadline=None)
def test_any_json_is_a_request_or_a_request_error(data: Any) -> None:
    # The schema's keys with values of any shape: a valid request, or an error naming the field.
    import json

    try:
        request = parse_request(json.dumps(data))
    except RequestError as err:
        reason = err.reason
        assert reason
        return
    request.to_config()  # a valid request builds its configuration, or raises RequestError


@given(st.binary(max_size=200))
@settings(max_examples=300, deadline=None)
def test_any_bytes_are_a_request_or_a_request_error(raw: bytes) -> None:
    try:
        parse_request(raw)
    except RequestError as err:
        reason = err.reason
        assert reason
