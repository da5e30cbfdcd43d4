"""Shared fixtures: one default plan, planned once per test session."""

from __future__ import annotations

import pytest

from planning.plan import Plan
from planning.planner import PlannerConfig, plan


@pytest.fixture(scope="session")
def default_config() -> PlannerConfig:
    return PlannerConfig()


@pytest.fixture(scope="session")
def default_plan(default_config: PlannerConfig) -> Plan:
    return plan(default_config)
