"""Files kept between processes: one folder of the user's cache per kind, bounded, safe to share.

The trained IK networks (:mod:`stairs.ik.network_cache`) and the fitted swings
(:mod:`stairs.planning.fit_cache`) each keep one file per key in a folder of
:func:`cache_dir`, evicting the least recently used past a count and a size.
"""

from __future__ import annotations

import contextlib
import fcntl
import functools
import logging
import os
import tempfile
import time
from collections.abc import Iterator
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

__all__ = ["DiskStore", "cache_dir", "installed_version"]

_log = logging.getLogger(__name__)

_STALE_S = 3600.0  # [s] a temporary or lock file this old is left over, not in use


@functools.cache
def installed_version(package: str) -> str:
    """The installed version of ``package``, which a cached file's key may depend on: read once
    per process (each read parses the package's metadata, 2.5 ms, and a plan makes a key per leg
    and balance step)."""
    return metadata.version(package)


def cache_dir() -> Path:
    """Where files are kept: ``$STAIRS_CACHE_DIR``, else ``$XDG_CACHE_HOME/stairs-descent``
    (``~/.cache/stairs-descent`` when that is unset)."""
    if os.environ.get("STAIRS_CACHE_DIR"):
        return Path(os.environ["STAIRS_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "stairs-descent"


def _touch(path: Path) -> None:
    """Mark ``path`` used now: the least recently used go first."""
    # Evicted by another process meanwhile: it is made again when next needed.
    with contextlib.suppress(OSError):
        os.utime(path)


@dataclass(frozen=True)
class DiskStore:
    """Bytes by key in ``directory/<key><suffix>``, at most ``max_files`` files and ``max_bytes``.

    Files are written to a temporary name, flushed and renamed (mode 0644), so concurrent
    readers never see a half-written file. :meth:`making` holds a key's lock file while its
    value is made, so that processes needing the same key at once make it once.
    """

    directory: Path
    suffix: str
    max_files: int
    max_bytes: int

    def path(self, key: str) -> Path:
        return self.directory / f"{key}{self.suffix}"

    def read(self, key: str) -> bytes | None:
        """The file of ``key`` (marked used), or None where there is none."""
        path = self.path(key)
        try:
            data = path.read_bytes()
        except OSError:
            return None
        _touch(path)
        return data

    def touch(self, key: str) -> None:
        """Mark ``key``'s file used now (a value found in memory was used too)."""
        _touch(self.path(key))

    def write(self, key: str, data: bytes) -> None:
        """Store ``data`` under ``key``, then evict past the bounds; where the folder cannot be
        written, warn and go on (the value is made again next time)."""
        path = self.path(key)
        temporary: str | None = None
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            with tempfile.NamedTemporaryFile(dir=path.parent, suffix=".tmp", delete=False) as f:
                temporary = f.name
                f.write(data)
                f.flush()
                os.fsync(f.fileno())
            os.chmod(temporary, 0o644)  # readable by other users sharing the cache
            os.replace(temporary, path)
            temporary = None
        except OSError as err:
            _log.warning("cannot keep %s in %s (%s); it will be made again next time", key, path.parent, err)
        finally:
            if temporary is not None:
                Path(temporary).unlink(missing_ok=True)
        self.evict(keep=key)

    def evict(self, keep: str | None = None) -> list[Path]:
        """Remove the least recently used files past the bounds (never ``keep``), and the
        temporary and lock files left an hour ago or more (by a writer killed mid-write, by keys
        evicted since); the value files removed. A file this process may not remove (a cache
        shared read-only) is left."""
        files = []
        for p in self.directory.glob(f"*{self.suffix}"):
            try:
                stat = p.stat()
            except OSError:
                continue  # removed meanwhile by another process
            files.append((stat.st_mtime, stat.st_size, p))
        files.sort(key=lambda f: (f[0], f[2].name))
        count, size = len(files), sum(f[1] for f in files)
        removed = []
        for _, nbytes, p in files:
            if count <= self.max_files and size <= self.max_bytes:
                break
            if p.name == f"{keep}{self.suffix}":
                continue
            with contextlib.suppress(OSError):
                p.unlink(missing_ok=True)
                removed.append(p)
            count, size = count - 1, size - nbytes
        self._sweep(time.time() - _STALE_S)
        return removed

    def _sweep(self, before: float) -> None:
        """Remove temporary files and lock files (whose value is gone) last touched before
        ``before`` [s since the epoch]: no writer or trainer holds one that long."""
        for pattern in ("*.tmp", "*.lock"):
            for p in self.directory.glob(pattern):
                with contextlib.suppress(OSError):
                    if p.stat().st_mtime >= before:
                        continue
                    if p.suffix == ".lock" and self.path(p.stem).exists():
                        continue
                    p.unlink()

    def _lock_path(self, key: str) -> Path:
        return self.directory / f"{key}.lock"

    @contextlib.contextmanager
    def making(self, key: str) -> Iterator[None]:
        """Hold ``key``'s lock file (an advisory lock) while its value is made: another process
        or thread asking for the same key waits, then finds the file. Where the folder cannot
        be written, nothing is held."""
        path = self._lock_path(key)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            handle = open(path, "a")  # noqa: SIM115  (held across the yield)
        except OSError:
            yield
            return
        with handle:
            fcntl.flock(handle, fcntl.LOCK_EX)
            _touch(path)  # in use: not a left-over for :meth:`evict` to sweep
            try:
                yield
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)
