"""The output writers: one path for the CLI and the service, every file rendered before any is written."""

from __future__ import annotations

import json

import pytest

from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.planning.result_document import encode_document, result_document
from stairs.service.writers import WRITERS, JsonWriter, PlotsWriter, RerunWriter, render

REQUEST = parse_request({"stairs": {"steps": 1}, "rate_hz": 100, "strategies": ["circular"], "id": "w-1"})


@pytest.fixture(scope="module")
def small_plan():  # type: ignore[no-untyped-def]
    return plan(REQUEST.to_config())


@pytest.mark.slow
def test_every_writer_renders_and_json_comes_last_with_the_others_times(small_plan) -> None:  # type: ignore[no-untyped-def]
    outputs, timing = render([JsonWriter(final=True), PlotsWriter(), RerunWriter()], REQUEST, small_plan)
    assert set(outputs) == {"json", "plots", "recording"}
    document = json.loads(outputs["json"][""])
    assert document["final"] is True
    # The document holds the stages measured before it, the other writers' included, not its own.
    assert {"recording", "plots"} <= set(document["timing"])
    assert "json" not in document["timing"]
    assert set(timing) == set(document["timing"]) | {"json"}
    expected = result_document(REQUEST, small_plan, document["timing"])
    assert document["plans"] == json.loads(encode_document(expected))["plans"]
    assert sorted(outputs["plots"]) == ["joints.png", "motion_snapshots.png", "swing_ankle.png", "swing_leg.png"]
    assert all(png.startswith(b"\x89PNG\r\n") for png in outputs["plots"].values())
    assert outputs["recording"][""][:4] == b"RRF2"  # a complete .rrd stream


def test_the_registry_names_each_writer_once() -> None:
    assert list(WRITERS) == ["json", "arrow", "recording", "plots"]
    assert len({cls.default_path for cls in WRITERS.values()}) == len(WRITERS)
    assert all(name == cls.name for name, cls in WRITERS.items())


def test_the_json_encoder_writes_what_the_standard_library_would(small_plan) -> None:  # type: ignore[no-untyped-def]
    import numpy as np

    def plain(value: object) -> object:
        if isinstance(value, np.ndarray):
            return value.tolist()
        if isinstance(value, dict):
            return {k: plain(v) for k, v in value.items()}
        if isinstance(value, list):
            return [plain(v) for v in value]
        return value

    request = parse_request({**REQUEST.model_dump(mode="json"), "outputs": {"ik": True}})
    document = result_document(request, small_plan)
    assert json.loads(encode_document(document)) == json.loads(json.dumps(plain(document)))
