"""Shared fixtures: the default plan (amortised, closed-form and neural IK), planned once per test session."""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import pytest

from stairs.planning.plan_result import Plan
from stairs.planning.planner import PlannerConfig, plan

_CACHE = "STAIRS_CACHE_DIR"
_OLD_CACHE = pytest.StashKey[str | None]()
_TEMPORARY = pytest.StashKey[bool]()


def pytest_configure(config: pytest.Config) -> None:
    """Set in the controlling process, before pytest-xdist starts its workers, so that the
    workers (and the replicas the tests start) inherit it:

    - one cache of trained IK networks for every worker, never the user's: pytest's own cache
      folder (``.pytest_cache``), so that a rerun trains nothing (the keys name everything the
      weights depend on, torch's version included), or a temporary folder where pytest's cache
      is off; within a run each network is trained once (the cache's lock makes the other
      workers wait for it);
    - one thread for torch and OpenMP (Pinocchio's batch calls) per worker: two workers on two
      cores, each spinning two threads, ran the suite slower than one serial run (measured).
    """
    if os.environ.get("PYTEST_XDIST_WORKER"):
        return  # a worker: the controller has set all of it
    config.stash[_OLD_CACHE] = os.environ.get(_CACHE)
    cache = getattr(config, "cache", None)
    if cache is not None:
        os.environ[_CACHE] = str(cache.mkdir("stairs-networks"))
    else:
        os.environ[_CACHE] = tempfile.mkdtemp(prefix="stairs-test-cache-")
        config.stash[_TEMPORARY] = True
    if config.getoption("numprocesses", None):
        for name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
            os.environ[name] = "1"


def pytest_unconfigure(config: pytest.Config) -> None:
    if _OLD_CACHE not in config.stash:
        return
    if config.stash.get(_TEMPORARY, False):
        shutil.rmtree(os.environ[_CACHE], ignore_errors=True)
    old = config.stash[_OLD_CACHE]
    if old is None:
        del os.environ[_CACHE]
    else:
        os.environ[_CACHE] = old


# Fixtures that plan a real robot (its whole-body IK, and its leg seed networks the first time)
# or train the paper's per-instant networks: a test using one is slow, whatever its own time.
_SLOW_FIXTURES = {"neural_plan", "real_plan", "talos", "g1_plan", "box_plan", "box_biped_plan"}


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Mark ``slow`` the tests whose fixtures are (``make test-fast`` leaves them out)."""
    for item in items:
        params = getattr(getattr(item, "callspec", None), "params", {})
        if _SLOW_FIXTURES & set(getattr(item, "fixturenames", ())) or params.get("any_plan") == "neural":
            item.add_marker(pytest.mark.slow)


@pytest.fixture(scope="session")
def default_config() -> PlannerConfig:
    """The paper's plan: the default request but for its balance, ``lipm`` (the one-mass plan of
    Table IV; the default, ``multibody``, moves the hip off the paper's path)."""
    return PlannerConfig(balance="lipm")


@pytest.fixture(scope="session")
def default_plan(default_config: PlannerConfig) -> Plan:
    """The paper's plan (``lipm``): the paper's robot, its IK from the amortised network."""
    return plan(default_config)


@pytest.fixture(scope="session")
def analytic_plan() -> Plan:
    """The paper's plan with the closed-form IK."""
    return plan(PlannerConfig(ik="analytic", balance="lipm"))


@pytest.fixture(scope="session")
def neural_plan() -> Plan:
    """The paper's plan with the paper's neural IK (batched mode)."""
    return plan(PlannerConfig(ik="neural", balance="lipm"))


@pytest.fixture(scope="session", params=["neural-amortised", "analytic", "neural"])
def any_plan(request: pytest.FixtureRequest, default_plan: Plan) -> Plan:
    """The default plan with each IK solver: the planner's properties must hold for all."""
    if request.param == "neural-amortised":
        return default_plan
    return request.getfixturevalue("analytic_plan" if request.param == "analytic" else "neural_plan")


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
