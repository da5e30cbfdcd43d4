"""Where a replica listens, and how `stairs health` reaches it, as real processes on 127.0.0.1."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

from tests.service.zenoh_helpers import (
    STAIRS,
    client_session,
    free_port,
    listening_sockets,
    replica,
    router_session,
    wait_for_replicas,
)

pytestmark = pytest.mark.slow  # every test here plans whole descents or starts processes

DEPLOY = Path(__file__).resolve().parents[2] / "deploy" / "zenoh"
LOOPBACK = "0100007F"  # 127.0.0.1 as /proc/net/tcp writes it


@pytest.fixture
def run_dir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """Replica records of this test only (the replicas inherit the environment)."""
    monkeypatch.setenv("STAIRS_RUN_DIR", str(tmp_path / "run"))
    return tmp_path / "run"


@pytest.mark.parametrize("mode", [None, "peer", "router"])
def test_a_connecting_replica_listens_nowhere(mode: str | None, run_dir: Path) -> None:
    port = free_port()
    flags = ["--connect", f"tcp/127.0.0.1:{port}", "--replica", "quiet", "--workers", "1"]
    flags += ["--mode", mode] if mode else []
    with router_session(port), client_session(port) as s, replica(*flags) as r:
        assert wait_for_replicas(s, 1) == ["quiet"]
        assert listening_sockets(r.process.pid) == set()
        assert any("listening on nowhere" in line for line in r.lines)


def test_a_replica_listens_only_where_told(run_dir: Path) -> None:
    port = free_port()
    with replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "here", "--workers", "1") as r:
        assert listening_sockets(r.process.pid) == {("tcp", LOOPBACK, port)}


def _health(env: dict[str, str] | None = None, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [STAIRS, "health", *args], capture_output=True, text=True, timeout=60, check=False,
        env={**os.environ, **(env or {})},
    )  # fmt: skip


def test_the_images_baked_config_gives_way_to_flags_and_health_follows_the_replica(run_dir: Path) -> None:
    # The image sets ZENOH_CONFIG to a client of tcp/router:7447, a host that does not exist here.
    baked = {"ZENOH_CONFIG": str(DEPLOY / "service.json5")}
    port = free_port()
    with replica("--listen", f"tcp/127.0.0.1:{port}", "--replica", "standalone", "--workers", "1", env=baked):
        health = _health(baked)
        assert (health.returncode, health.stdout) == (0, "healthy: replica standalone\n"), health.stderr
    router = free_port()
    with (
        router_session(router),
        replica("--connect", f"tcp/127.0.0.1:{router}", "--replica", "joined", "--workers", "1", env=baked),
    ):
        health = _health(baked)
        assert (health.returncode, health.stdout) == (0, "healthy: replica joined\n"), health.stderr
    # Gone: its record is removed, and no replica is unhealthy, not healthy.
    assert list(run_dir.glob("*.json")) == []
    health = _health(baked)
    assert health.returncode == 1
    assert health.stderr == "stairs: error: no replica with prefix stairs runs on this host\n"
