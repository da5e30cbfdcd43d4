"""Fitted swings kept on disk, beside the IK networks: a fresh process plans known stairs without
solving their swings again (1.1-2.4 s of the default plan in a fresh process, by the hour,
measured).

A fit is keyed by everything that determines it: the swing's end points, the leg, the foot, the
timing, the stairs and the treads it touches, plus the source of the modules that compute it
and the versions of numpy and CasADi, so that a changed planner never reads an old answer.
Files are ``<cache>/swing-fits/<key>.json``, bounded like the network cache (least recently
used first, past :data:`MAX_FILES` files or :data:`MAX_BYTES`).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import importlib.util
import json
import logging
from importlib import metadata
from pathlib import Path
from typing import Any

from stairs.disk_cache import DiskStore, cache_dir

__all__ = ["MAX_BYTES", "MAX_FILES", "FitCache"]

_log = logging.getLogger(__name__)

MAX_FILES = 4096
"""Most fits kept (a fit's file is about 300 bytes; a stair of a new shape adds one to three)."""

MAX_BYTES = 4 * 1024 * 1024
"""Most bytes of fits kept."""

# The modules whose code decides a fit (the solver, the path it shapes, the clearance it keeps,
# the stairs, the foot, timing and leg parameters, this key): any change to one is a new key.
_SOURCES = (
    "stairs.planning.swing_fit",
    "stairs.planning.swing",
    "stairs.planning.planar_clearance",
    "stairs.planning.stairs",
    "stairs.planning.gait_parameters",
    "stairs.planning.time_law",
    "stairs.robot.parameters",
    "stairs.planning.fit_cache",
)


@functools.cache
def _code_version() -> str:
    digest = hashlib.sha256()
    for module in _SOURCES:
        spec = importlib.util.find_spec(module)
        if spec is None or spec.origin is None:
            raise ImportError(f"the swing fit's module {module} has no source file")
        digest.update(Path(spec.origin).read_bytes())
    for package in ("numpy", "casadi"):
        digest.update(f"{package}={metadata.version(package)}".encode())
    return digest.hexdigest()[:16]


@dataclasses.dataclass(frozen=True)
class FitCache:
    """The fits of the current ``$STAIRS_CACHE_DIR`` (:func:`stairs.disk_cache.cache_dir`)."""

    store: DiskStore = dataclasses.field(
        default_factory=lambda: DiskStore(cache_dir() / "swing-fits", ".json", MAX_FILES, MAX_BYTES)
    )

    @staticmethod
    def key(*inputs: Any) -> str:
        """A hash of the inputs (frozen dataclasses, tuples and numbers) and of the code."""
        text = json.dumps([_plain(x) for x in inputs], sort_keys=True)
        return hashlib.sha256(f"{_code_version()}:{text}".encode()).hexdigest()[:32]

    def get(self, key: str) -> dict[str, Any] | None:
        """The fit stored under ``key`` as the fields it was put with, or None."""
        data = self.store.read(key)
        if data is None:
            return None
        try:
            fields = json.loads(data)
        except ValueError as err:
            _log.warning("ignoring the unreadable swing fit %s (%s); fitting again", self.store.path(key), err)
            return None
        return fields if isinstance(fields, dict) else None

    def put(self, key: str, fields: dict[str, Any]) -> None:
        self.store.write(key, json.dumps(fields).encode())


def _plain(value: Any) -> Any:
    """A JSON-able form of a key's part that tells its type (two dataclasses of equal fields do not meet)."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
        return {"type": type(value).__name__, **fields}
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    if isinstance(value, float):
        return repr(value)  # exact: 17 significant digits where needed
    return value
