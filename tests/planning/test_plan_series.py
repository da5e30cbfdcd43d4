"""The plan's series as columns: the Arrow result and the JSON document hold the same numbers."""

from __future__ import annotations

import json

import numpy as np
import pyarrow as pa
import pytest

from stairs.planning.plan_result import Plan
from stairs.planning.plan_series import SERIES_UNITS, read_series, series_columns, series_from_document
from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.service.writers import ArrowWriter, JsonWriter, render

ASK = {"stairs": {"steps": 1}, "rate_hz": 200, "outputs": {"ik": True, "configuration": True}}


@pytest.fixture(scope="module")
def box_plan(box_biped_robot: dict[str, object]) -> tuple[dict[str, object], Plan]:
    # A real robot: its configuration (n, nq) is a series too.
    data = {**ASK, "robot": box_biped_robot}
    return data, plan(parse_request(data).to_config())


def _render(data: dict[str, object], result: Plan, fmt: str) -> dict[str, dict[str, bytes]]:
    request = parse_request({**data, "outputs": {**data["outputs"], "format": fmt}})  # type: ignore[dict-item]
    writers = [JsonWriter(), ArrowWriter()] if fmt == "arrow" else [JsonWriter()]
    return render(writers, request, result)[0]


@pytest.mark.slow
def test_arrow_and_json_hold_the_same_series_bit_for_bit(box_plan: tuple[dict[str, object], Plan]) -> None:
    data, result = box_plan
    arrow = read_series(_render(data, result, "arrow")["arrow"][""])
    document = json.loads(_render(data, result, "json")["json"][""])
    from_json = series_from_document(document)
    assert list(arrow) == list(result.plans) == list(from_json)
    request = parse_request(data)
    for name, sp in result.plans.items():
        expected = series_columns(sp, request.outputs)
        assert set(arrow[name]) == set(from_json[name]) == set(expected)
        assert arrow[name]["configuration"].shape == (sp.t.size, result.robot.full_model.nq)
        for column, values in expected.items():
            np.testing.assert_array_equal(arrow[name][column], values, err_msg=column)
            np.testing.assert_array_equal(from_json[name][column], values, err_msg=column)
        assert arrow[name]["ik.iterations.leg1"].dtype == np.int32


def test_the_arrow_stream_is_plain_arrow_with_units_and_one_batch_per_strategy(default_plan: Plan) -> None:
    data = {"outputs": {"format": "arrow"}}
    outputs = render([JsonWriter(), ArrowWriter()], parse_request(data), default_plan)[0]
    # Read with pyarrow alone, as any Arrow reader would.
    reader = pa.ipc.open_stream(outputs["arrow"][""])
    batches = list(reader)
    assert [b.num_rows for b in batches] == [sp.t.size for sp in default_plan.plans.values()]
    assert [b.column("strategy")[0].as_py() for b in batches] == list(default_plan.plans)
    units = json.loads(reader.schema.metadata[b"stairs.units"])
    assert set(units) == set(reader.schema.names) - {"strategy"}
    assert (units["t"], units["joints.theta1"], units["points.A1.x"]) == ("s", "rad", "m")
    assert (units["zmp.multibody_x"], units["zmp.plane_z"]) == ("m", "m")
    assert set(units.values()) <= set(SERIES_UNITS.values())
    # The document leaves the series out and says where they are; metrics stay.
    document = json.loads(outputs["json"][""])
    assert document["series"] == {"format": "arrow"}
    for name, body in document["plans"].items():
        assert not {"t", "joints", "points", "targets", "zmp_x", "zmp", "support_x"} & set(body)
        assert body["metrics"] == default_plan.plans[name].metrics.as_dict()
