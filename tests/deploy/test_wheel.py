"""The wheel installs beside Robot Framework, which also ships a top-level ``robot`` package."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import sysconfig
from importlib import metadata
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow  # every test here plans whole descents or starts processes

ROOT = Path(__file__).resolve().parents[2]
# uv (locked with the dev tools) builds and installs: pip's isolated build and install took 10-25 s.
UV = str(Path(sys.executable).with_name("uv"))


def _run(*command: str | Path, cwd: Path) -> subprocess.CompletedProcess[str]:
    # The CLI sends no analytics with CI set; nothing here may see the source tree.
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    done = subprocess.run([str(c) for c in command], capture_output=True, text=True, timeout=600, check=False,
                          cwd=cwd, env={**env, "CI": "1"})  # fmt: skip
    assert done.returncode == 0, done.stdout + done.stderr
    return done


def test_the_wheel_plans_beside_robot_framework(tmp_path: Path) -> None:
    _run(UV, "build", "--wheel", "--quiet", "--out-dir", tmp_path / "dist", ROOT, cwd=tmp_path)
    (wheel,) = (tmp_path / "dist").glob("stairs_descent-*.whl")
    venv = tmp_path / "venv"
    _run(UV, "venv", "--quiet", "--python", sys.executable, venv, cwd=tmp_path)
    python = venv / "bin" / "python"
    # The locked Robot Framework (the dev tools' one), as its own distribution in this venv.
    framework = f"robotframework=={metadata.version('robotframework')}"
    _run(UV, "pip", "install", "--quiet", "--python", python, "--no-deps", framework, wheel, cwd=tmp_path)
    # The dependencies (Pinocchio, torch, ...) come from this environment, read-only, with its
    # .pth files (Pinocchio's wheel is found through one); the wheel's own `stairs` comes first.
    site = Path(subprocess.run([python, "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"],
                               capture_output=True, text=True, check=True).stdout.strip())  # fmt: skip
    (site / "dependencies.pth").write_text(f"import site; site.addsitedir({sysconfig.get_path('purelib')!r})\n")
    probe = (
        "import robot, robot.model, stairs, stairs.robot.model; "
        "print(robot.__file__); print(hasattr(robot.model, 'TestSuite')); print(stairs.__file__)"
    )
    robot_file, is_robot_framework, stairs_file = _run(python, "-c", probe, cwd=tmp_path).stdout.split()
    assert Path(robot_file).parent == site / "robot"
    assert is_robot_framework == "True"
    assert Path(stairs_file).parent == site / "stairs"
    plan = [venv / "bin" / "stairs", "plan", "--steps", "1", "--rate", "50", "--strategy", "circular"]
    assert _run(*plan, "--json", tmp_path / "a.json", "--quiet", cwd=tmp_path).stdout == ""
    assert (tmp_path / "a.json").stat().st_size > 0
    # Removing Robot Framework leaves every file of ours.
    _run(UV, "pip", "uninstall", "--quiet", "--python", python, "robotframework", cwd=tmp_path)
    _run(*plan, "--json", tmp_path / "b.json", "--quiet", cwd=tmp_path)
    before, after = (json.loads((tmp_path / n).read_text()) for n in ("a.json", "b.json"))
    assert after["plans"] == before["plans"]  # the same plan (the stage timings differ)
