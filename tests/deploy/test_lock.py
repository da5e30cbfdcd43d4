"""The environment is exactly the lock: every locked package at its locked version, nothing else;
the bootstrap of uv and the dev tools' pins agree with it."""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib
from importlib import metadata
from pathlib import Path

import pytest
from packaging.markers import Marker
from packaging.utils import canonicalize_name

pytestmark = pytest.mark.lock

ROOT = Path(__file__).resolve().parents[2]
UV = str(Path(sys.executable).with_name("uv"))
SEEDS = {"pip", "setuptools", "wheel"}  # what `python -m venv` puts in every environment


def _locked() -> dict[str, str]:
    """Name -> version of every package the lock resolves for this interpreter and platform, as
    `make install` syncs them (the test extra and the dev group)."""
    export = subprocess.run(
        [UV, "export", "--frozen", "--no-hashes", "--extra", "test", "--all-groups", "--no-emit-project", "--no-header"],
        capture_output=True, text=True, check=True, cwd=ROOT, timeout=60,
    ).stdout  # fmt: skip
    out = {}
    for line in export.splitlines():
        match = re.match(r"^([A-Za-z0-9_.\-]+)==([^ ;]+)(?: ; (.*))?$", line)
        if match and (match.group(3) is None or Marker(match.group(3)).evaluate()):
            out[canonicalize_name(match.group(1))] = match.group(2)
    return out


def test_every_installed_package_is_the_locked_one_and_nothing_else() -> None:
    locked = _locked()
    assert len(locked) > 50  # the whole tree, not an empty export
    installed = {canonicalize_name(d.metadata["Name"]): d.version for d in metadata.distributions()}
    installed.pop("stairs-descent")  # the project itself, installed editable from this tree
    differing = {
        name: (installed.get(name), version) for name, version in locked.items() if installed.get(name) != version
    }
    assert differing == {}
    assert set(installed) - set(locked) - SEEDS == set()


def test_uvs_bootstrap_file_is_written_from_the_lock() -> None:
    sys.path.insert(0, str(ROOT / "deploy"))
    try:
        from write_uv_requirements import uv_requirement
    finally:
        sys.path.pop(0)
    lock = tomllib.loads((ROOT / "uv.lock").read_text())
    assert (ROOT / "deploy" / "uv.txt").read_text() == uv_requirement(lock)
    (entry,) = (p for p in lock["package"] if p["name"] == "uv")
    assert metadata.version("uv") == entry["version"]


def test_the_dev_tools_are_pinned_exactly_and_the_lock_matches_pyproject() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    for requirement in project["dependency-groups"]["dev"]:
        assert re.fullmatch(r"[a-z0-9\-]+==[0-9.]+", requirement), requirement
    # The lock was made from this pyproject.toml (what `uv sync --locked` refuses otherwise).
    check = subprocess.run([UV, "lock", "--check", "--offline"], capture_output=True, text=True, cwd=ROOT, timeout=60,
                           check=False)  # fmt: skip
    assert check.returncode == 0, check.stderr
