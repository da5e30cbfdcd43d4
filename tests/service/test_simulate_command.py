"""``stairs simulate``: a verdict per strategy, its exit status, a result file taken at its word only if it matches."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from stairs.service.cli import main
from stairs.service.simulate_command import EXIT_FELL

pytest.importorskip("mujoco")

pytestmark = pytest.mark.slow  # each plans and plays a descent

REQUEST = {"rate_hz": 200, "strategies": ["brachistochrone"], "stairs": {"steps": 1}}


def _write(path: Path, data: object) -> Path:
    path.write_text(json.dumps(data))
    return path


def test_a_balanced_plan_stands_and_its_report_says_so(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    config = _write(tmp_path / "request.json", {**REQUEST, "balance": "multibody"})
    report, plot = tmp_path / "sim.json", tmp_path / "sim.png"
    assert main(["simulate", "--config", str(config), "--report", str(report), "--plot", str(plot)]) == 0
    document = json.loads(report.read_text())
    verdict = document["strategies"]["brachistochrone"]
    assert verdict["standing"] is True
    assert verdict["fall_time"] is None
    assert verdict["model"] == "planar (x, z, pitch)"
    assert document["simulator"]["timestep"] == 0.0005
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "brachistochrone  True" in capsys.readouterr().out


def test_a_plan_that_falls_exits_with_its_own_status(tmp_path: Path) -> None:
    config = _write(tmp_path / "request.json", {**REQUEST, "balance": "lipm"})
    assert main(["simulate", "--config", str(config), "--quiet"]) == EXIT_FELL


def test_a_result_file_is_planned_again_and_refused_if_its_configuration_differs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    config = _write(tmp_path / "request.json", {**REQUEST, "balance": "multibody", "outputs": {"configuration": True}})
    result = tmp_path / "plan.json"
    assert main(["plan", "--config", str(config), "--json", str(result), "--quiet"]) == 0
    assert main(["simulate", "--result", str(result), "--quiet"]) == 0
    document = json.loads(result.read_text())
    document["plans"]["brachistochrone"]["configuration"][10][3] += 0.01
    tampered = _write(tmp_path / "tampered.json", document)
    assert main(["simulate", "--result", str(tampered), "--quiet"]) == 2
    assert capsys.readouterr().err == (
        "stairs: error: result: brachistochrone: the file's configuration differs from what its request plans now "
        "(another version?)\n"
    )
    assert main(["simulate", "--result", str(config), "--quiet"]) == 2
    assert "holds no request" in capsys.readouterr().err
