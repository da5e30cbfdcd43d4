"""The image built by deploy/build-image.sh serves plans (opt-in: `make test-image`)."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest

from service.client import PlanClient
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


def test_built_image_answers_a_plan_through_a_router() -> None:
    if shutil.which("buildah") is None:
        pytest.fail("buildah is not installed: run deploy/build-image.sh first")
    container = subprocess.run(
        [*BUILDAH, "from", IMAGE], capture_output=True, text=True, check=True, timeout=600
    ).stdout.strip()
    port = free_port()
    try:
        with router_session(port), client_session(port) as session:
            # The image's own command, only pointed at this test's router on loopback.
            server = subprocess.Popen(
                [*BUILDAH, "run", "--isolation", "chroot", "--network", "host", container, "--",
                 "/usr/bin/tini", "--", "stairs", "serve", "--connect", f"tcp/127.0.0.1:{port}", "--mode", "client",
                 "--replica", "image", "--workers", "1"],
            )  # fmt: skip
            try:
                with PlanClient(session, discovery_timeout=1.0) as client:
                    # Ready when its token shows; a server that exits fails the test at once.
                    deadline = time.monotonic() + 180
                    while client.replicas() != ["image"]:
                        assert server.poll() is None, f"the image's stairs serve exited with {server.returncode}"
                        assert time.monotonic() < deadline, "the image's replica did not come up in 180 s"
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
                health = subprocess.run(
                    [*BUILDAH, "run", "--isolation", "chroot", "--network", "host", container, "--",
                     "stairs", "health", "--connect", f"tcp/127.0.0.1:{port}", "--any"],
                    capture_output=True, text=True, timeout=120, check=False,
                )  # fmt: skip
                assert health.returncode == 0, health.stderr
                assert health.stdout.startswith("healthy: replica image")
            finally:
                # SIGTERM to the image's init, as a container engine sends it: tini forwards it
                # to stairs serve, which drains and exits 0. (buildah run itself would answer a
                # SIGTERM by killing the container.)
                init = _descendant(server.pid, b"/usr/bin/tini")
                if init is None:
                    server.kill()
                else:
                    os.kill(init, signal.SIGTERM)
                assert server.wait(120) == 0
    finally:
        subprocess.run([*BUILDAH, "rm", container], capture_output=True, check=False, timeout=120)
