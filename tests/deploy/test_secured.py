"""The TLS + mutual TLS + access-control configs of deploy/, on 127.0.0.1."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
import zenoh

from stairs.service.client import PlanClient
from tests.service.zenoh_helpers import free_port, replica, wait_for_replicas

DEPLOY = Path(__file__).resolve().parents[2] / "deploy"
SMALL = {"stairs": {"steps": 1}, "rate_hz": 100, "strategies": ["virtual_slope"]}


@pytest.fixture(scope="module")
def certs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("certs")
    subprocess.run([str(DEPLOY / "make-certs.sh"), str(out)], check=True, capture_output=True, timeout=60)
    return out


def _config(name: str, certs: Path, port: int, drop_certificate: bool = False) -> str:
    """A deploy/zenoh config with the certificate folder and the router's address of this test."""
    text = (DEPLOY / "zenoh" / name).read_text().replace("/certs/", f"{certs}/")
    text = text.replace("tls/0.0.0.0:7448", f"tls/127.0.0.1:{port}").replace(
        "tls/router-tls:7448", f"tls/localhost:{port}"
    )
    if drop_certificate:
        text, n = re.subn(r'\s*connect_private_key: "[^"]*",\s*connect_certificate: "[^"]*",', "", text)
        assert n == 1
    return text


@pytest.fixture
def router(certs: Path) -> Iterator[int]:
    port = free_port()
    with zenoh.open(zenoh.Config.from_json5(_config("router-tls.json5", certs, port))):
        yield port


@pytest.mark.slow
def test_client_with_certificate_gets_plans_from_the_service(router: int, certs: Path, tmp_path: Path) -> None:
    service_config = tmp_path / "service.json5"
    service_config.write_text(_config("service-tls.json5", certs, router))
    with (
        replica("--replica", "secure", "--workers", "1", env={"ZENOH_CONFIG": str(service_config)}),
        zenoh.open(zenoh.Config.from_json5(_config("client-tls.json5", certs, router))) as session,
    ):
        assert wait_for_replicas(session, 1) == ["secure"]
        with PlanClient(session) as client:
            answer = client.plan(SMALL)
        assert answer.replica == "secure"
        assert answer.result["final"] is True
        # The container health check runs with the service certificate.
        health = subprocess.run(
            [str(Path(sys.executable).with_name("stairs")), "health", "--any"],
            capture_output=True, text=True, timeout=60, check=False,
            env={**os.environ, "ZENOH_CONFIG": str(service_config)},
        )  # fmt: skip
        assert health.returncode == 0, health.stderr
        assert health.stdout == "healthy: replica secure\n"


@pytest.mark.slow
def test_stairs_request_dials_the_endpoint_of_its_config_file(router: int, certs: Path, tmp_path: Path) -> None:
    # docs/deploy.md: ZENOH_CONFIG=client-tls.json5 stairs request. The request must go to the
    # file's TLS endpoint, never in clear text to the built-in tcp/127.0.0.1:7447.
    service_config = tmp_path / "service.json5"
    service_config.write_text(_config("service-tls.json5", certs, router))
    client_config = tmp_path / "client.json5"
    client_config.write_text(_config("client-tls.json5", certs, router))
    with replica("--replica", "tls-cli", "--workers", "1", env={"ZENOH_CONFIG": str(service_config)}):
        done = subprocess.run(
            [str(Path(sys.executable).with_name("stairs")), "request", "--steps", "1", "--rate", "100",
             "--strategy", "virtual_slope", "--json", str(tmp_path / "plan.json"), "--quiet"],
            capture_output=True, text=True, timeout=120, check=False,
            env={**os.environ, "ZENOH_CONFIG": str(client_config)},
        )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert list(json.loads((tmp_path / "plan.json").read_text())["plans"]) == ["virtual_slope"]


def test_client_without_certificate_cannot_connect(router: int, certs: Path) -> None:
    with pytest.raises(zenoh.ZError, match="Unable to connect"):
        zenoh.open(zenoh.Config.from_json5(_config("client-tls.json5", certs, router, drop_certificate=True)))


def test_only_the_service_certificate_may_serve(router: int, certs: Path) -> None:
    impostor_config = zenoh.Config.from_json5(_config("client-tls.json5", certs, router))
    client_config = zenoh.Config.from_json5(_config("client-tls.json5", certs, router))
    service_config = zenoh.Config.from_json5(_config("service-tls.json5", certs, router))

    def answer(text: bytes) -> Callable[[zenoh.Query], None]:
        def handler(query: zenoh.Query) -> None:
            with query:
                query.reply(query.key_expr, text)

        return handler

    with (
        zenoh.open(impostor_config) as impostor,
        zenoh.open(service_config) as service,
        zenoh.open(client_config) as client,
    ):
        fake = impostor.declare_queryable("stairs/plan", answer(b"impostor"), complete=True)
        fake_token = impostor.liveliness().declare_token("stairs/alive/impostor")
        real = service.declare_queryable("stairs/plan", answer(b"service"), complete=True)
        token = service.liveliness().declare_token("stairs/alive/service")
        assert wait_for_replicas(client, 1) == ["service"]
        replies = list(client.get("stairs/plan", consolidation=zenoh.ConsolidationMode.NONE, timeout=5))
        assert [r.ok.payload.to_bytes() for r in replies] == [b"service"]
        # The router may answer a liveliness query before it has the token the subscriber saw
        # (seen once under load): ask again until the service's token is there, then compare.
        deadline = time.monotonic() + 10.0
        alive: list[str] = []
        while not alive and time.monotonic() < deadline:
            alive = [str(r.ok.key_expr) for r in client.liveliness().get("stairs/alive/*", timeout=5)]
        assert alive == ["stairs/alive/service"]
        # Without the real service, the impostor still reaches no client.
        real.undeclare()
        token.undeclare()
        assert list(client.get("stairs/plan", consolidation=zenoh.ConsolidationMode.NONE, timeout=3)) == []
        fake.undeclare()
        fake_token.undeclare()
