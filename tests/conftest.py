"""Shared fixtures: the default plan (amortised, closed-form and neural IK), planned once per test session."""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import pytest

from stairs.planning.plan_result import Plan
from stairs.planning.planner import PlannerConfig, plan


@pytest.fixture(scope="session")
def default_config() -> PlannerConfig:
    return PlannerConfig()


@pytest.fixture(scope="session")
def default_plan(default_config: PlannerConfig) -> Plan:
    """The default request's plan: the paper's robot, its IK from the amortised network."""
    return plan(default_config)


@pytest.fixture(scope="session")
def analytic_plan() -> Plan:
    """The default plan with the closed-form IK."""
    return plan(PlannerConfig(ik="analytic"))


@pytest.fixture(scope="session")
def neural_plan() -> Plan:
    """The default plan with the paper's neural IK (batched mode)."""
    return plan(PlannerConfig(ik="neural"))


@pytest.fixture(scope="session", params=["neural-amortised", "analytic", "neural"])
def any_plan(request: pytest.FixtureRequest, default_plan: Plan) -> Plan:
    """The default plan with each IK solver: the planner's properties must hold for all."""
    if request.param == "neural-amortised":
        return default_plan
    return request.getfixturevalue("analytic_plan" if request.param == "analytic" else "neural_plan")


@pytest.fixture(scope="session", autouse=True)
def _ik_cache(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """Trained amortised IK networks go to a per-session folder, never to the user's cache."""
    path = tmp_path_factory.mktemp("ik-cache")
    old = os.environ.get("STAIRS_CACHE_DIR")
    os.environ["STAIRS_CACHE_DIR"] = str(path)
    yield path
    if old is None:
        del os.environ["STAIRS_CACHE_DIR"]
    else:
        os.environ["STAIRS_CACHE_DIR"] = old


EXAMPLES = Path(__file__).resolve().parents[1] / "docs" / "examples"


@pytest.fixture(scope="session")
def box_biped_robot() -> dict[str, object]:
    """The request's ``robot`` section for the shipped box biped (docs/examples)."""
    import json

    return {
        "name": "urdf",
        "urdf": (EXAMPLES / "box_biped.urdf").read_text(),
        "legs": json.loads((EXAMPLES / "box_biped_legs.json").read_text()),
    }


@pytest.fixture(scope="session")
def box_biped_plan(box_biped_robot: dict[str, object]) -> Plan:
    """Two steps of the default stairs at 200 Hz with the box biped, from its request."""
    from stairs.planning.request import parse_request

    return plan(parse_request({"robot": box_biped_robot, "stairs": {"steps": 2}, "rate_hz": 200.0}).to_config())
