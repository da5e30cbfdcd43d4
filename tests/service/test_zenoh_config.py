"""Session configuration: defaults, flags, and a ZENOH_CONFIG file."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from service.zenoh_config import session_config


def test_defaults_turn_multicast_off_and_flags_apply() -> None:
    config = session_config(mode="router", listen=["tcp/127.0.0.1:7999"], connect=["tcp/127.0.0.1:7998"])
    assert json.loads(config.get_json("scouting/multicast/enabled")) is False
    assert json.loads(config.get_json("mode")) == "router"
    assert json.loads(config.get_json("listen/endpoints")) == ["tcp/127.0.0.1:7999"]
    assert json.loads(config.get_json("connect/endpoints")) == ["tcp/127.0.0.1:7998"]


def test_zenoh_config_file_is_read_first(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "zenoh.json5"
    path.write_text('{ mode: "client", connect: { endpoints: ["tcp/127.0.0.1:7001"] } }')
    monkeypatch.setenv("ZENOH_CONFIG", str(path))
    config = session_config()
    assert json.loads(config.get_json("mode")) == "client"
    assert json.loads(config.get_json("connect/endpoints")) == ["tcp/127.0.0.1:7001"]
    # Flags still override the file.
    assert json.loads(session_config(mode="peer").get_json("mode")) == "peer"
