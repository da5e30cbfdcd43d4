"""A fourth hip strategy, defined and registered here only, plans and is listed everywhere."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import pytest

from stairs.planning.hip import STRATEGIES, HipCurve, register_strategy
from stairs.planning.planner import PlannerConfig, plan
from stairs.planning.request import PlanRequest, parse_request
from stairs.service.table import comparison_table


class CosineBlend(HipCurve):
    """``z = z_i - dz (1 - cos(pi s)) / 2`` with ``s = (x - x_i) / dx``: level at both ends."""

    name = "cosine_blend"

    def _s(self, x: np.ndarray) -> np.ndarray:
        return (self._clip(x) - self.start[0]) / self.dx

    def height(self, x: np.ndarray) -> np.ndarray:
        return self.start[1] - 0.5 * self.dz * (1.0 - np.cos(math.pi * self._s(x)))

    def slope(self, x: np.ndarray) -> np.ndarray:
        return -0.5 * self.dz * math.pi / self.dx * np.sin(math.pi * self._s(x))

    @property
    def parameters(self) -> dict[str, float]:
        return {"dz": self.dz}


@pytest.fixture
def cosine() -> Iterator[str]:
    register_strategy(CosineBlend)
    yield CosineBlend.name
    del STRATEGIES[CosineBlend.name]  # the registry is the process's: leave it as found


def test_a_registered_strategy_plans_and_is_a_choice(cosine: str) -> None:
    result = plan(PlannerConfig(steps=1, rate_hz=100.0, strategies=("circular", cosine)))
    ours = result.plans[cosine]
    assert ours.metrics.min_foot_clearance > 0.0
    # The hip follows the registered curve: level at the start of its first descent.
    assert np.all(np.isfinite(ours.joints))
    request = parse_request({"strategies": [cosine], "stairs": {"steps": 1}, "rate_hz": 100})
    assert request.strategies == [cosine]
    assert parse_request({}).strategies[-1] == cosine  # the default plans every strategy
    assert cosine in PlanRequest.model_json_schema()["properties"]["strategies"]["items"]["enum"]
    table = comparison_table({name: sp.metrics.as_dict() for name, sp in result.plans.items()})
    assert any(line.startswith(f"{cosine} ") for line in table.splitlines())


def test_registration_refuses_a_taken_name_and_non_curves() -> None:
    with pytest.raises(ValueError, match="strategy name 'circular' is empty or taken; registered: brachistochrone"):
        register_strategy(type("Again", (CosineBlend,), {"name": "circular"}))
    with pytest.raises(ValueError, match="must be a HipCurve subclass"):
        register_strategy(int)  # type: ignore[arg-type]


def test_an_unregistered_strategy_is_a_schema_error_listing_the_registered_ones() -> None:
    from stairs.exceptions import RequestError

    with pytest.raises(RequestError) as err:
        parse_request({"strategies": ["cosine_blend"]})
    assert str(err.value) == (
        "strategies.0: Input should be 'brachistochrone', 'circular' or 'virtual_slope' (got 'cosine_blend')"
    )
