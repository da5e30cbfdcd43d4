"""The image built by deploy/build-image.sh serves plans (opt-in: `make test-image`)."""

from __future__ import annotations

import os
import shutil
import subprocess

import pytest

from service.client import PlanClient
from tests.service.zenoh_helpers import client_session, free_port, router_session, wait_for_replicas

IMAGE = os.environ.get("IMAGE", "localhost/stairs:latest")
BUILDAH = ["buildah", "--storage-driver", "vfs"]

pytestmark = pytest.mark.image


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
                assert wait_for_replicas(session, 1, timeout=180) == ["image"]
                with PlanClient(session) as client:
                    answer = client.plan({"stairs": {"steps": 1}, "rate_hz": 100})
                assert answer.replica == "image"
                assert set(answer.result["plans"]) == {"brachistochrone", "circular", "virtual_slope"}
                health = subprocess.run(
                    [*BUILDAH, "run", "--isolation", "chroot", "--network", "host", container, "--",
                     "stairs", "health", "--connect", f"tcp/127.0.0.1:{port}", "--any"],
                    capture_output=True, text=True, timeout=120, check=False,
                )  # fmt: skip
                assert health.returncode == 0, health.stderr
                assert health.stdout.startswith("healthy: replica image")
            finally:
                server.terminate()
                assert server.wait(120) == 0
    finally:
        subprocess.run([*BUILDAH, "rm", container], capture_output=True, check=False, timeout=120)
