"""Write the hash-pinned requirement that installs uv itself, taken from uv.lock.

``make install`` needs uv before it can read the lock, so pip installs it first from this file;
writing the file from the lock's own ``uv`` entry (version and every file's sha256) means the
bootstrap and the lock can never name different uv releases.

Usage: python deploy/write_uv_requirements.py uv.lock deploy/uv.txt
"""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path


def uv_requirement(lock: dict) -> str:
    """The requirements-file text pinning the lock's uv by version and by hash."""
    (entry,) = (p for p in lock["package"] if p["name"] == "uv")
    files = [entry["sdist"], *entry.get("wheels", [])] if "sdist" in entry else list(entry.get("wheels", []))
    hashes = sorted(f["hash"] for f in files)
    lines = [f"uv=={entry['version']}"] + [f"--hash={h}" for h in hashes]
    header = "# Written by `make lock` (deploy/write_uv_requirements.py) from uv.lock: do not edit.\n"
    return header + " \\\n    ".join(lines) + "\n"


def main(argv: list[str]) -> int:
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    lock = tomllib.loads(Path(argv[1]).read_text())
    Path(argv[2]).write_text(uv_requirement(lock))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
