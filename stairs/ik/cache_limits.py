"""Bounds of the trained-network cache, readable without importing torch (the service lists them)."""

from __future__ import annotations

import logging
import os
from dataclasses import dataclass
from typing import ClassVar

__all__ = ["CacheLimits"]

_log = logging.getLogger(__name__)


def _env_int(name: str, default: int) -> int:
    text = os.environ.get(name, "")
    try:
        value = int(text) if text else default
    except ValueError:
        _log.warning("ignoring %s=%r: not an integer; using %d", name, text, default)
        return default
    return max(0, value)


@dataclass(frozen=True)
class CacheLimits:
    """Bounds of the network cache; each new leg geometry or seed trains (seconds of CPU) and
    stores one network, so without bounds requests could fill the disk.

    Attributes:
        max_files: most network files on disk; the least recently used go first.
        max_bytes: most bytes of network files on disk.
        max_in_memory: most networks kept loaded per process.
    """

    max_files: int = 64
    max_bytes: int = 16 * 1024 * 1024
    max_in_memory: int = 8

    ENV: ClassVar[dict[str, str]] = {"max_files": "STAIRS_CACHE_MAX_FILES", "max_bytes": "STAIRS_CACHE_MAX_BYTES",
           "max_in_memory": "STAIRS_CACHE_MAX_IN_MEMORY"}  # fmt: skip
    """The environment variables that set each limit (the service sets them for its workers)."""

    @classmethod
    def from_env(cls) -> CacheLimits:
        default = cls()
        return cls(**{k: _env_int(v, getattr(default, k)) for k, v in cls.ENV.items()})
