"""``outputs.simulation``: each strategy's MuJoCo report in the result, its root in the recording."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.planning.result_document import result_document
from stairs.service.recording import build_recording
from stairs.simulation.simulate_plan import simulate_plan
from tests.service.test_recording import _by_path, _column

pytest.importorskip("mujoco")


@pytest.mark.slow
def test_a_simulated_plan_reports_each_strategy_and_records_its_root() -> None:
    request = parse_request({
        "rate_hz": 200, "strategies": ["circular", "virtual_slope"], "stairs": {"steps": 1}, "balance": "multibody",
        "outputs": {"simulation": True},
    })  # fmt: skip
    result = simulate_plan(plan(request.to_config()))
    document = result_document(request, result)
    for name, sp in result.plans.items():
        assert sp.simulation is not None
        assert document["plans"][name]["simulation"] == sp.simulation.as_dict()
        assert document["plans"][name]["simulation"]["standing"] is True
    by_path = _by_path(build_recording(result))
    for name, sp in result.plans.items():
        roots = np.array(_column(by_path[f"/{name}/sim/root"], "Points3D:positions"))
        np.testing.assert_allclose(roots.reshape(-1, 3), sp.simulation.root, atol=1e-6)
        texts = [t for c in by_path[f"/{name}/events"] for t in c.to_record_batch().column("TextLog:text").to_pylist()]
        flat = [x for t in texts for x in (t if isinstance(t, list) else [t])]
        assert "MuJoCo: reached the bottom standing" in flat
        assert len(flat) == len(sp.events) + 1
