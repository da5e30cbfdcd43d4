"""Recordings read back with rerun: entities, static stairs, series equal to the plan."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from planning.plan import Plan
from planning.planner import PlannerConfig, plan
from service.recording import build_recording


@pytest.fixture(scope="module")
def small_plan() -> Plan:
    return plan(PlannerConfig(steps=1, rate_hz=200.0))


@pytest.fixture(scope="module")
def rrd(small_plan: Plan, tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("rrd") / "plan.rrd"
    path.write_bytes(build_recording(small_plan, "req-42"))
    return path


def test_entities_and_recording_id(rrd: Path, small_plan: Plan) -> None:
    reader = RrdReader(rrd)
    (entry,) = reader.recordings()
    assert entry.recording_id == "req-42"
    paths = set(reader.store().schema().entity_paths())
    assert "/stairs" in paths
    for name in small_plan.plans:
        assert {f"/{name}/robot", f"/{name}/hip/height"} | {f"/{name}/joints/theta{i}" for i in range(1, 5)} <= paths


def test_stairs_are_static_and_series_equal_the_plan(rrd: Path, small_plan: Plan) -> None:
    chunks = RrdReader(rrd).store().stream().to_chunks()
    by_path: dict[str, list] = {}
    for chunk in chunks:
        by_path.setdefault(str(chunk.entity_path), []).append(chunk)
    assert all(c.is_static for c in by_path["/stairs"])
    for name, sp in small_plan.plans.items():
        for i in range(4):
            (chunk,) = by_path[f"/{name}/joints/theta{i + 1}"]
            batch = chunk.to_record_batch()
            values = np.concatenate(batch.column("Scalars:scalars").to_pylist())
            np.testing.assert_array_equal(values, sp.joints[:, i])
            times = batch.column("t").to_numpy().astype("timedelta64[ns]").astype(np.int64) * 1e-9
            np.testing.assert_allclose(times, sp.t, atol=1e-9)


def test_rerun_verifies_the_file(rrd: Path) -> None:
    exe = shutil.which("rerun") or str(Path(sys.executable).with_name("rerun"))
    run = subprocess.run(
        [exe, "rrd", "verify", str(rrd)], capture_output=True, text=True, timeout=120, check=False,
        env={**os.environ, "CI": "1"},
    )  # fmt: skip
    assert run.returncode == 0, run.stderr
