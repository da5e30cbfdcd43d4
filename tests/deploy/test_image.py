"""The image built by deploy/build-image.sh serves plans (opt-in: `make test-image`)."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
import zenoh

from stairs.service.client import PlanClient
from tests.service.zenoh_helpers import client_session, free_port, router_session

IMAGE = os.environ.get("IMAGE", "localhost/stairs:latest")
BUILDAH = ["buildah", "--storage-driver", "vfs"]

pytestmark = pytest.mark.image


def _descendant(pid: int, marker: bytes) -> int | None:
    """First process below ``pid`` whose command line starts with ``marker``."""
    todo = [pid]
    while todo:
        parent = todo.pop()
        for task in Path(f"/proc/{parent}/task").iterdir():
            for child in (task / "children").read_text().split():
                if Path(f"/proc/{child}/cmdline").read_bytes().startswith(marker):
                    return int(child)
                todo.append(int(child))
    return None


def _run_in(container: str, *command: str) -> list[str]:
    return [*BUILDAH, "run", "--isolation", "chroot", "--network", "host", container, "--", *command]


def _stop(server: subprocess.Popen) -> int:
    """SIGTERM to the image's init, as a container engine sends it: tini forwards it to stairs
    serve, which drains and exits 0. (buildah run itself would answer a SIGTERM by killing the
    container.)"""
    init = _descendant(server.pid, b"/usr/bin/tini")
    if init is None:
        server.kill()
    else:
        os.kill(init, signal.SIGTERM)
    return server.wait(120)


def _wait_for(client: PlanClient, server: subprocess.Popen, name: str) -> None:
    # Ready when its token shows; a server that exits fails the test at once.
    deadline = time.monotonic() + 180
    while client.replicas() != [name]:
        assert server.poll() is None, f"the image's stairs serve exited with {server.returncode}"
        assert time.monotonic() < deadline, "the image's replica did not come up in 180 s"


@pytest.fixture
def container() -> Iterator[str]:
    if shutil.which("buildah") is None:
        pytest.fail("buildah is not installed: run deploy/build-image.sh first")
    name = subprocess.run(
        [*BUILDAH, "from", IMAGE], capture_output=True, text=True, check=True, timeout=600
    ).stdout.strip()
    yield name
    subprocess.run([*BUILDAH, "rm", name], capture_output=True, check=False, timeout=120)


def test_built_image_answers_a_plan_through_a_router(container: str) -> None:
    port = free_port()
    with router_session(port), client_session(port) as session:
        # As docs/deploy.md runs it on another host: --connect only (a client: it listens nowhere).
        server = subprocess.Popen(
            _run_in(container, "/usr/bin/tini", "--", "stairs", "serve", "--connect", f"tcp/127.0.0.1:{port}",
                    "--replica", "image", "--workers", "1"),
        )  # fmt: skip
        try:
            with PlanClient(session, discovery_timeout=1.0) as client:
                _wait_for(client, server, "image")
                answer = client.plan({"stairs": {"steps": 1}, "rate_hz": 100})
                # A real robot too: example-robot-data and its meshes are in the image.
                talos = client.plan(
                    {"robot": {"name": "talos_legs"}, "stairs": {"steps": 1}, "rate_hz": 100,
                     "strategies": ["circular"], "outputs": {"recording": True}}
                )  # fmt: skip
            assert answer.replica == "image"
            assert set(answer.result["plans"]) == {"brachistochrone", "circular", "virtual_slope"}
            assert talos.result["robot"]["name"] == "talos_legs"
            assert talos.recording is not None
            assert len(talos.recording) > 1_000_000  # TALOS's meshes, read from the package
            # The image's own health check, as it stands in the Dockerfile: no flags. The baked
            # config points at tcp/router:7447; the check must ask the replica the way it started.
            health = subprocess.run(
                _run_in(container, "stairs", "health"), capture_output=True, text=True, timeout=120, check=False
            )
            assert health.returncode == 0, health.stderr
            assert health.stdout == "healthy: replica image\n"
        finally:
            assert _stop(server) == 0


def test_the_image_serves_standalone_with_listen(container: str) -> None:
    # --listen wins over the baked client config: a router of its own on loopback.
    port = free_port()
    server = subprocess.Popen(
        _run_in(container, "/usr/bin/tini", "--", "stairs", "serve", "--listen", f"tcp/127.0.0.1:{port}",
                "--replica", "alone", "--workers", "1"),
    )  # fmt: skip
    try:
        deadline = time.monotonic() + 180
        while True:
            assert server.poll() is None, f"the image's stairs serve exited with {server.returncode}"
            assert time.monotonic() < deadline, "the image's replica did not listen in 180 s"
            try:
                with client_session(port) as session, PlanClient(session, discovery_timeout=1.0) as client:
                    _wait_for(client, server, "alone")
                    answer = client.plan({"stairs": {"steps": 1}, "rate_hz": 100, "strategies": ["circular"]})
                    break
            except zenoh.ZError:
                time.sleep(1.0)  # not listening yet: nothing to wait on but the port
        assert answer.replica == "alone"
    finally:
        assert _stop(server) == 0
