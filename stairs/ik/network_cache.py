"""Trained IK networks kept between plans: a bounded disk cache and a bounded memory cache."""

from __future__ import annotations

import contextlib
import fcntl
import logging
import os
import pickle
import tempfile
import threading
from collections import OrderedDict
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TypeVar

import torch
from torch import nn

from stairs.ik.cache_limits import CacheLimits

__all__ = ["NetworkCache", "cache_dir"]

N = TypeVar("N", bound=nn.Module)

_log = logging.getLogger(__name__)


def cache_dir() -> Path:
    """Where trained networks are kept: ``$STAIRS_CACHE_DIR``, else ``$XDG_CACHE_HOME/stairs-descent``
    (``~/.cache/stairs-descent`` when that is unset)."""
    if os.environ.get("STAIRS_CACHE_DIR"):
        return Path(os.environ["STAIRS_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "stairs-descent"


def _touch(path: Path) -> None:
    """Mark ``path`` used now: the disk cache evicts the least recently used first."""
    # Evicted by another process meanwhile: it is retrained when next needed.
    with contextlib.suppress(OSError):
        os.utime(path)


@dataclass
class NetworkCache:
    """Networks by key: in memory (least recently used dropped past ``max_in_memory``), then in
    ``directory/ik/<key>.pt`` (least recently used files removed past the file and byte bounds).

    Files are written to a temporary name, flushed and renamed (mode 0644), so concurrent
    workers never read a half-written file; an unreadable file is ignored and retrained.
    Processes that need the same untrained network at once train it once
    (:meth:`get_or_train`).
    """

    directory: Path
    limits: CacheLimits = field(default_factory=CacheLimits)
    _memory: OrderedDict[str, nn.Module] = field(default_factory=OrderedDict)
    _lock: threading.Lock = field(default_factory=threading.Lock)

    @classmethod
    def current(cls) -> NetworkCache:
        """The process's cache for the current ``$STAIRS_CACHE_DIR`` and limits (rebuilt when they change)."""
        directory, limits = cache_dir(), CacheLimits.from_env()
        with _SHARED_LOCK:
            cache = _SHARED.get("cache")
            if cache is None or cache.directory != directory or cache.limits != limits:
                cache = cls(directory, limits)
                _SHARED["cache"] = cache
            return cache

    def path(self, key: str) -> Path:
        return self.directory / "ik" / f"{key}.pt"

    def get(self, key: str, make: Callable[[], nn.Module]) -> nn.Module | None:
        """The network of ``key``: the one in memory, else ``make()`` filled from disk, else None."""
        path = self.path(key)
        with self._lock:
            found = self._memory.get(key)
            if found is not None:
                self._memory.move_to_end(key)
        if found is not None:
            _touch(path)
            return found
        if not path.is_file():
            return None
        net = make()
        try:
            net.load_state_dict(torch.load(path, map_location="cpu", weights_only=True))
        except (OSError, RuntimeError, EOFError, ValueError, KeyError, pickle.UnpicklingError) as err:
            _log.warning("ignoring the unreadable IK network cache %s (%s); retraining", path, err)
            return None
        _touch(path)
        self.remember(key, net)
        return net

    def get_or_train(self, key: str, make: Callable[[], N], train: Callable[[N], object]) -> N:
        """The network of ``key`` from memory or disk, else ``make()`` trained by ``train`` and
        stored (a network of another class under the key is a programming error). The trainer
        holds ``ik/<key>.lock`` (an advisory lock) while it trains, so another process or thread
        asking for the same key waits for it and reads its file instead of training a copy (two
        service workers starting together, two test workers)."""
        found = self._typed(key, make)
        if found is not None:
            return found
        with self._training(key):
            found = self._typed(key, make)  # trained by whoever held the lock before us
            if found is not None:
                return found
            net = make()
            train(net)
            self.put(key, net)
            return net

    def _typed(self, key: str, make: Callable[[], N]) -> N | None:
        blank = make()  # an untrained module: what a file of the key is read into
        found = self.get(key, lambda: blank)
        if found is not None and not isinstance(found, type(blank)):
            raise TypeError(f"the IK network cache holds a {type(found).__name__} under {key}")
        return found

    @contextlib.contextmanager
    def _training(self, key: str) -> Iterator[None]:
        """Hold the key's lock file; where the cache cannot be written, train unlocked."""
        path = self.path(key).with_suffix(".lock")
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            handle = open(path, "a")  # noqa: SIM115  (held across the yield)
        except OSError:
            yield
            return
        with handle:
            fcntl.flock(handle, fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)

    def remember(self, key: str, net: nn.Module) -> None:
        """Keep ``net`` in memory, dropping the least recently used past the bound."""
        with self._lock:
            self._memory[key] = net
            self._memory.move_to_end(key)
            while len(self._memory) > self.limits.max_in_memory:
                self._memory.popitem(last=False)

    def in_memory(self) -> list[str]:
        with self._lock:
            return list(self._memory)

    def put(self, key: str, net: nn.Module) -> None:
        """Store ``net`` in memory and on disk, then evict past the bounds."""
        self.remember(key, net)
        path = self.path(key)
        temporary: str | None = None
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            with tempfile.NamedTemporaryFile(dir=path.parent, suffix=".tmp", delete=False) as f:
                temporary = f.name
                torch.save(net.state_dict(), f)
                f.flush()
                os.fsync(f.fileno())
            os.chmod(temporary, 0o644)  # readable by other users sharing the cache
            os.replace(temporary, path)
            temporary = None
        except (OSError, RuntimeError) as err:
            _log.warning("cannot cache the IK network in %s (%s); it will be retrained next time", path.parent, err)
        finally:
            if temporary is not None:
                Path(temporary).unlink(missing_ok=True)
        self.evict(keep=key)

    def evict(self, keep: str | None = None) -> list[Path]:
        """Remove the least recently used files past the bounds (never ``keep``); the removed ones."""
        files = []
        for p in (self.directory / "ik").glob("*.pt"):
            try:
                stat = p.stat()
            except OSError:
                continue  # removed meanwhile by another worker
            files.append((stat.st_mtime, stat.st_size, p))
        files.sort(key=lambda f: (f[0], f[2].name))
        count, size = len(files), sum(f[1] for f in files)
        removed = []
        for _, nbytes, p in files:
            if count <= self.limits.max_files and size <= self.limits.max_bytes:
                break
            if p.stem == keep:
                continue
            p.unlink(missing_ok=True)
            p.with_suffix(".lock").unlink(missing_ok=True)
            removed.append(p)
            count, size = count - 1, size - nbytes
        return removed


_SHARED: dict[str, NetworkCache] = {}
_SHARED_LOCK = threading.Lock()
