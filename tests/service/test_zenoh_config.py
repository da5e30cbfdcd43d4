"""Session configuration: flags over a ZENOH_CONFIG file over the built-in defaults."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from stairs.service.zenoh_config import DEFAULT_ENDPOINT, Topology, client_topology, serve_topology, session_config

DEPLOY = Path(__file__).resolve().parents[2] / "deploy" / "zenoh"


def _listen(topology: Topology) -> object:
    return json.loads(topology.config().get_json("listen/endpoints"))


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
    assert json.loads(session_config(mode="peer").get_json("mode")) == "peer"


@pytest.mark.parametrize(
    ("mode", "listen", "connect", "expected_mode"),
    [
        (None, [], ["tcp/127.0.0.1:7001"], "client"),
        ("peer", [], ["tcp/127.0.0.1:7001"], "peer"),
        ("router", [], ["tcp/127.0.0.1:7001"], "router"),
    ],
)
def test_a_connecting_replica_listens_nowhere_unless_told(
    mode: str | None, listen: list[str], connect: list[str], expected_mode: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Without an explicit empty list zenoh's peer and router listen on every interface.
    monkeypatch.delenv("ZENOH_CONFIG", raising=False)
    topology = serve_topology(mode, listen, connect)
    assert (topology.mode, topology.listen, topology.connect) == (expected_mode, (), tuple(connect))
    assert _listen(topology) == []


def test_serve_defaults_and_listen_flags(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ZENOH_CONFIG", raising=False)
    default = serve_topology(None, [], [])
    assert (default.mode, default.listen, default.source) == ("router", (DEFAULT_ENDPOINT,), "defaults")
    both = serve_topology(None, ["tcp/127.0.0.1:7002"], ["tcp/127.0.0.1:7001"])
    assert (both.mode, both.listen, both.connect) == ("peer", ("tcp/127.0.0.1:7002",), ("tcp/127.0.0.1:7001",))
    assert serve_topology("client", [], []).connect == (DEFAULT_ENDPOINT,)
    with pytest.raises(ValueError, match="a client does not listen"):
        serve_topology("client", ["tcp/127.0.0.1:7002"], [])


def test_flags_replace_the_files_endpoints_and_the_file_the_defaults(monkeypatch: pytest.MonkeyPatch) -> None:
    # The image's baked config: a client of tcp/router:7447.
    monkeypatch.setenv("ZENOH_CONFIG", str(DEPLOY / "service.json5"))
    from_file = serve_topology(None, [], [])
    assert (from_file.mode, from_file.listen, from_file.connect, from_file.source) == (
        "client", (), ("tcp/router:7447",), "file"
    )  # fmt: skip
    standalone = serve_topology(None, ["tcp/127.0.0.1:7003"], [])
    assert (standalone.mode, standalone.listen, standalone.connect) == ("router", ("tcp/127.0.0.1:7003",), ())
    config = standalone.config()
    assert json.loads(config.get_json("connect/endpoints")) == []
    assert json.loads(config.get_json("transport/shared_memory/enabled")) is False  # the rest of the file stays


def test_clients_take_the_files_endpoint(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ZENOH_CONFIG", str(DEPLOY / "client-tls.json5"))
    topology = client_topology([])
    assert (topology.mode, topology.connect, topology.source) == ("client", ("tls/router-tls:7448",), "file")
    tls = json.loads(topology.config().get_json("transport/link/tls/enable_mtls"))
    assert tls is True
    assert client_topology(["tcp/127.0.0.1:7004"]).connect == ("tcp/127.0.0.1:7004",)
    monkeypatch.delenv("ZENOH_CONFIG")
    assert client_topology([]).connect == (DEFAULT_ENDPOINT,)


def test_a_peer_file_without_listen_endpoints_listens_nowhere(tmp_path: Path) -> None:
    path = tmp_path / "peer.json5"
    path.write_text('{ mode: "peer", connect: { endpoints: ["tcp/127.0.0.1:7001"] } }')
    topology = serve_topology(None, [], [], config_file=str(path))
    assert (topology.mode, topology.listen) == ("peer", ())
    assert _listen(topology) == []
