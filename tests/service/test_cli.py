"""The `stairs` command line, in-process and as the installed console script."""

from __future__ import annotations

import json
import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from stairs.planning.planner import PlannerConfig, plan
from stairs.planning.request import parse_request
from stairs.robot import POINTS
from stairs.robot.catalogue import REAL_ROBOTS
from stairs.service.cli import main

FAST = ["--steps", "1", "--rate", "100"]


@pytest.mark.slow
def test_plan_with_format_arrow_writes_the_series_beside_the_json(tmp_path: Path) -> None:
    from stairs.planning.plan_series import read_series

    assert main(["plan", *FAST, "--format", "arrow", "--out", str(tmp_path), "--quiet"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["plan.arrow", "plan.json", "plan.rrd", "plots"]
    doc = json.loads((tmp_path / "plan.json").read_text())
    assert doc["request"]["outputs"]["format"] == "arrow"
    assert "t" not in doc["plans"]["circular"]
    series = read_series((tmp_path / "plan.arrow").read_bytes())
    ref = plan(PlannerConfig(steps=1, rate_hz=100.0))
    for name, sp in ref.plans.items():
        np.testing.assert_array_equal(series[name]["joints.theta3"], sp.joints[:, 2])
        np.testing.assert_array_equal(series[name]["points.T2.z"], sp.points["T2"][:, 1])
    # --arrow alone asks for the format and names the file; no --out, nothing else written.
    assert main(["plan", *FAST, "--arrow", str(tmp_path / "only" / "s.arrow"), "--quiet"]) == 0
    assert [p.name for p in (tmp_path / "only").iterdir()] == ["s.arrow"]


@pytest.mark.slow
def test_plan_writes_json_recording_and_plots(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plan", *FAST, "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    title, header = printed.splitlines()[:2]
    assert title == "paper_toe_foot, balance multibody: balanced for the full body (the default)"
    assert header.startswith("strategy")
    for name in ("brachistochrone", "circular", "virtual_slope"):
        assert f"\n{name} " in printed
    assert "(2000)" in printed  # the paper's jerk figure beside ours
    doc = json.loads((tmp_path / "plan.json").read_text())
    assert set(doc) >= {"request", "robot", "stairs", "plans", "timing", "warnings"}
    # The document holds every stage measured before it was serialised; the printout adds json.
    assert set(doc["timing"]) >= {"curves", "sampling", "ik", "kinematics", "recording"}
    assert "json " in printed.split("timing: ")[1]
    assert doc["request"]["stairs"] == {"rise": 0.17, "tread": 0.29, "steps": 1}
    bra = doc["plans"]["brachistochrone"]
    n = len(bra["t"])
    assert n == round((2 * 3.5 + 1.5) * 100) + 1
    assert set(bra["joints"]) == {f"theta{i}" for i in range(1, 10)}
    assert set(bra["points"]) == set(POINTS)
    assert all(len(bra["points"][p]) == n for p in POINTS)
    assert set(bra["metrics"]) == {
        "initial_hip_height", "max_hip_height", "max_abs_joint_acc", "max_abs_joint_jerk", "max_abs_hip_z_acc",
        "max_abs_hip_z_jerk", "max_abs_stance_joint_acc", "max_abs_stance_joint_jerk", "min_foot_clearance",
        "max_ik_error", "zmp_margin", "zmp_margin_multibody", "max_com_hip_distance", "min_normal_load",
        "max_friction_ratio", "max_torque_ratio",
    }  # fmt: skip
    assert bra["metrics"]["max_torque_ratio"] is None  # the planar paper robot keeps its 2-D checks
    np.testing.assert_allclose(np.array(bra["points"]["A1"]), np.array(bra["targets"]["A1"]), atol=1e-12)
    profile = np.array(doc["stairs"]["profile"])
    assert profile[0, 1] == 0.0
    assert profile[-1, 1] == pytest.approx(-0.17)
    assert (tmp_path / "plan.rrd").stat().st_size > 0
    assert sorted(p.name for p in (tmp_path / "plots").iterdir()) == [
        "joints.png", "motion_snapshots.png", "swing_ankle.png", "swing_leg.png",
    ]  # fmt: skip


def test_json_equals_the_in_process_plan(tmp_path: Path) -> None:
    out = tmp_path / "r.json"
    assert main(["plan", *FAST, "--strategy", "circular", "--json", str(out), "--quiet"]) == 0
    doc = json.loads(out.read_text())
    assert list(doc["plans"]) == ["circular"]
    ref = plan(PlannerConfig(steps=1, rate_hz=100.0, strategies=("circular",))).plans["circular"]
    np.testing.assert_array_equal(np.array(doc["plans"]["circular"]["joints"]["theta2"]), ref.joints[:, 1])
    assert doc["plans"]["circular"]["metrics"] == ref.metrics.as_dict()


def test_config_file_with_flag_override(tmp_path: Path) -> None:
    config = tmp_path / "req.json"
    config.write_text(
        json.dumps({"stairs": {"rise": 0.16, "steps": 2}, "strategies": ["virtual_slope"], "rate_hz": 50})
    )
    out = tmp_path / "r.json"
    assert (
        main(["plan", "--config", str(config), "--steps", "1", "--theta-c0", "derive", "--json", str(out), "--quiet"])
        == 0
    )
    doc = json.loads(out.read_text())
    assert doc["request"]["stairs"] == {"rise": 0.16, "tread": 0.29, "steps": 1}
    assert doc["request"]["foot"]["theta_c0"] is None
    assert doc["request"]["rate_hz"] == 50


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--rise", "-0.1"], "stairs: error: stairs.rise: Input should be greater than 0 (got -0.1)\n"),
        (
            ["--strategy", "spline"],
            "stairs: error: strategies.0: Input should be 'brachistochrone', 'circular' or 'virtual_slope' "
            "(got 'spline')\n",
        ),
        (["--theta-c0", "big"], "stairs: error: foot.theta_c0: must be a number in rad or 'derive', got 'big'\n"),
        (
            ["--config", "/nonexistent/req.json"],
            "stairs: error: config: cannot read /nonexistent/req.json: No such file or directory\n",
        ),
        (["--rise", "0.45", "--tread", "0.5", "--theta-c0", "derive"], None),
    ],
)
def test_errors_exit_2_or_3_with_message_and_write_nothing(
    argv: list[str], message: str | None, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # 2: bad input; 3: a well-formed request that cannot be planned (the rise too high).
    assert main(["plan", *argv, "--out", str(tmp_path / "out")]) == (2 if message is not None else 3)
    err = capsys.readouterr().err
    if message is not None:
        assert err == message
    else:
        assert err.startswith("stairs: error: stairs.rise: 0.4500 m is too high for this robot")
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_console_script_is_installed(tmp_path: Path) -> None:
    exe = shutil.which("stairs")
    if exe is None:
        candidate = Path(__file__).resolve().parents[2] / ".venv" / "bin" / "stairs"
        assert candidate.exists(), "the stairs console script is not installed"
        exe = str(candidate)
    run = subprocess.run([exe, "plan", "--rise", "nan"], capture_output=True, text=True, timeout=120, check=False)
    assert run.returncode == 2
    assert run.stderr == "stairs: error: stairs.rise: Input should be a finite number (got nan)\n"
    ok = subprocess.run(
        [exe, "plan", *FAST, "--strategy", "brachistochrone"], capture_output=True, text=True, timeout=120, check=False
    )
    assert ok.returncode == 0, ok.stderr
    lines = ok.stdout.splitlines()
    assert lines[0] == "paper_toe_foot, balance multibody: balanced for the full body (the default)"
    assert math.isfinite(float(lines[3].split()[1]))


def test_unreachable_service_and_busy_port_are_errors_not_tracebacks(capsys: pytest.CaptureFixture[str]) -> None:
    import socket

    assert main(["request", "--connect", "tcp/127.0.0.1:1", "--steps", "1"]) == 4
    assert capsys.readouterr().err.startswith("stairs: error: zenoh: cannot reach the service: Unable to connect")
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        assert main(["serve", "--listen", f"tcp/127.0.0.1:{port}", "--workers", "1"]) == 4
    err = capsys.readouterr().err
    assert err.startswith(
        f"stairs: error: zenoh: cannot serve on zenoh: Can not create a new TCP listener bound to tcp/127.0.0.1:{port}"
    )


@pytest.mark.slow
@pytest.mark.parametrize(("solver", "accuracy"), [("neural", 1e-5), ("neural-amortised", 1e-9)])
def test_plan_with_a_neural_solver_reports_its_iterations_and_residuals(
    tmp_path: Path, solver: str, accuracy: float
) -> None:
    out = tmp_path / "plan.json"
    config = tmp_path / "request.json"
    config.write_text(json.dumps({"outputs": {"ik": True}}))
    args = ["plan", *FAST, "--strategy", "circular", "--ik", solver, "--ik-seed", "3", "--config", str(config)]
    assert main([*args, "--json", str(out), "--quiet"]) == 0
    doc = json.loads(out.read_text())
    assert doc["request"]["ik"] == solver
    assert doc["request"]["ik_seed"] == 3
    plan_doc = doc["plans"]["circular"]
    ik = plan_doc["ik"]
    assert ik["solver"] == solver
    assert ik["seed"] == 3
    residual = np.array([ik["residual"]["leg1"], ik["residual"]["leg2"]])
    iterations = np.array([ik["iterations"]["leg1"], ik["iterations"]["leg2"]])
    assert residual.shape == iterations.shape == (2, len(plan_doc["t"]))
    assert 0.0 < residual.max() == ik["max_residual"] < accuracy
    assert iterations.max() == ik["max_iterations"] > 0
    # The metric is measured independently (Pinocchio's ankles against the targets).
    points, targets = plan_doc["points"], plan_doc["targets"]
    error = max(np.linalg.norm(np.array(points[a]) - np.array(targets[a]), axis=1).max() for a in ("A1", "A2"))
    assert plan_doc["metrics"]["max_ik_error"] == pytest.approx(error, abs=1e-15)
    assert error == pytest.approx(residual.max(), abs=1e-12)


def test_robots_lists_every_robot_with_its_derived_geometry(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robots"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split(" | ")[0].lstrip("| ") for line in lines[2:]] == [
        "paper_toe_foot (Table I)", "talos_legs", "romeo", "g1", "human",
    ]  # fmt: skip
    talos = lines[3].split(" | ")
    assert talos[2:4] == ["0.380", "0.325"]  # thigh and shank of TALOS, from its URDF
    # The defaults a request gets, as validation fills them in.
    header = [cell.strip() for cell in lines[0].strip("| ").split(" | ")]
    for line, name in zip(lines[2:], ("paper_toe_foot", *REAL_ROBOTS), strict=True):
        cells = dict(zip(header, (c.strip() for c in line.strip("| ").split(" | ")), strict=True))
        request = parse_request({"robot": {"name": name}})
        assert (cells["default ik"], cells["default balance"]) == (request.ik, request.balance)


@pytest.mark.slow
def test_a_real_robot_the_gait_does_not_fit_is_an_error_not_a_traceback(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "plan.json"
    assert main(["plan", *FAST, "--robot", "g1", "--strategy", "circular", "--json", str(out)]) == 3
    err = capsys.readouterr().err
    assert err.startswith(
        "stairs: error: stairs.rise: 0.1700 m x 0.2900 m: no hip rest pose keeps the stance ankle within its limits"
    )
    assert "(IPOPT: Infeasible_Problem_Detected; the pose nearest to it breaks " in err
    assert not out.exists()


@pytest.mark.slow
def test_a_real_robot_plans_from_the_cli_with_its_meshes_and_plots(tmp_path: Path) -> None:
    assert main(["plan", *FAST, "--strategy", "circular", "--plots", str(tmp_path / "paper")]) == 0
    out, rrd, figures = tmp_path / "plan.json", tmp_path / "plan.rrd", tmp_path / "figures"
    args = ["plan", *FAST, "--robot", "talos_legs", "--strategy", "circular", "--json", str(out), "--rrd", str(rrd)]
    assert main([*args, "--plots", str(figures)]) == 0
    assert sorted(p.name for p in figures.iterdir()) == sorted(p.name for p in (tmp_path / "paper").iterdir())
    doc = json.loads(out.read_text())
    assert doc["robot"]["name"] == "talos_legs"
    talos = REAL_ROBOTS["talos_legs"]
    assert (doc["request"]["foot"]["theta_b"], doc["request"]["foot"]["theta_l"]) == (talos.toe_off, talos.landing)
    assert doc["request"]["balance"] == "multibody_3d"  # a 3-D robot's default
    assert doc["plans"]["circular"]["foot_distance"]["leg1"]["min_distance"] > 0.0
    assert rrd.stat().st_size > 1_000_000  # TALOS's meshes are in it


@pytest.mark.slow
def test_a_robot_from_a_urdf_file_plans_from_the_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from tests.conftest import EXAMPLES

    urdf, legs = EXAMPLES / "box_biped.urdf", EXAMPLES / "box_biped_legs.json"
    out = tmp_path / "plan.json"
    args = ["plan", *FAST, "--strategy", "circular", "--urdf", str(urdf), "--legs", str(legs), "--json", str(out)]
    assert main([*args, "--quiet"]) == 0
    doc = json.loads(out.read_text())
    assert doc["request"]["robot"]["urdf"] == urdf.read_text()  # the CLI read the file, the request holds its text
    assert doc["robot"]["name"] == "urdf"
    assert doc["robot"]["geometry"]["foot_front"] == pytest.approx(0.16)
    assert doc["plans"]["circular"]["foot_distance"]["leg1"]["min_distance"] > 0.0
    assert main(["plan", *FAST, "--urdf", str(urdf), "--out", str(tmp_path / "none")]) == 2
    assert capsys.readouterr().err == "stairs: error: robot: robot.name 'urdf' needs robot.legs\n"
    assert not (tmp_path / "none").exists()


def test_version_and_the_request_schema(capsys: pytest.CaptureFixture[str]) -> None:
    from importlib import metadata

    from stairs.planning.request import PlanRequest

    with pytest.raises(SystemExit) as done:
        main(["--version"])
    assert done.value.code == 0
    assert capsys.readouterr().out == f"stairs {metadata.version('stairs-descent')}\n"
    assert main(["schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert set(schema["properties"]) == set(PlanRequest.model_fields)
    assert schema["properties"]["rate_hz"]["maximum"] == 2000.0
    assert schema["additionalProperties"] is False
    robot = schema["$defs"]["RobotSpec"]["properties"]
    assert robot["name"]["enum"] == ["paper_toe_foot", "talos_legs", "romeo", "g1", "human", "urdf"]
    assert {"urdf", "legs", "toe_off"} <= set(robot)


def test_exit_codes_are_documented() -> None:
    from stairs.service.cli import EXIT_CODES

    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    for status in EXIT_CODES:
        assert f"| {status} |" in readme


@pytest.mark.parametrize(
    ("flags", "field"),
    [(["--workers", "0"], "workers"), (["--queue", "-1"], "queue"), (["--recent-s", "-1"], "recent-s"),
     (["--recent-s", "nan"], "recent-s"), (["--recent-s", "inf"], "recent-s")],
)  # fmt: skip
def test_serve_refuses_pool_and_store_sizes_that_make_no_replica(
    flags: list[str], field: str, capsys: pytest.CaptureFixture[str]
) -> None:
    # Refused before any session or worker exists: nothing listens, nothing is spawned.
    assert main(["serve", "--listen", "tcp/127.0.0.1:1", *flags]) == 2
    assert field in capsys.readouterr().err
