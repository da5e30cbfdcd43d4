"""Trained IK networks kept between plans: a bounded disk cache and a bounded memory cache.

Networks are kept as :class:`~stairs.ik.tanh_mlp.TanhMLP` arrays (``.npz``, no pickle), so
neither reading one nor answering with it imports torch; only training does.
"""

from __future__ import annotations

import logging
import threading
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from stairs.disk_cache import DiskStore, cache_dir
from stairs.ik.cache_limits import CacheLimits
from stairs.ik.tanh_mlp import TanhMLP

__all__ = ["NetworkCache", "cache_dir"]

_log = logging.getLogger(__name__)


@dataclass
class NetworkCache:
    """Networks by key: in memory (least recently used dropped past ``max_in_memory``), then in
    ``directory/ik/<key>.npz`` (least recently used files removed past the file and byte bounds).

    An unreadable file is ignored and retrained. Processes that need the same untrained network
    at once train it once (:meth:`get_or_train`).
    """

    directory: Path
    limits: CacheLimits = field(default_factory=CacheLimits)
    _memory: OrderedDict[str, TanhMLP] = field(default_factory=OrderedDict)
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

    @property
    def store(self) -> DiskStore:
        return DiskStore(self.directory / "ik", ".npz", self.limits.max_files, self.limits.max_bytes)

    def path(self, key: str) -> Path:
        return self.store.path(key)

    def get(self, key: str) -> TanhMLP | None:
        """The network of ``key``: the one in memory, else the one on disk, else None."""
        with self._lock:
            found = self._memory.get(key)
            if found is not None:
                self._memory.move_to_end(key)
        store = self.store
        if found is not None:
            store.touch(key)  # used: the disk's least recently used order follows memory hits too
            return found
        data = store.read(key)
        if data is None:
            return None
        try:
            net = TanhMLP.from_bytes(data)
        except ValueError as err:
            _log.warning("ignoring the unreadable IK network cache %s (%s); retraining", store.path(key), err)
            return None
        self.remember(key, net)
        return net

    def get_or_train(self, key: str, train: Callable[[], TanhMLP]) -> TanhMLP:
        """The network of ``key`` from memory or disk, else ``train()``'s, stored. The trainer
        holds the key's lock file while it trains, so another process or thread asking for the
        same key waits for it and reads its file instead of training a copy (two service
        workers starting together, two test workers)."""
        found = self.get(key)
        if found is not None:
            return found
        with self.store.making(key):
            found = self.get(key)  # trained by whoever held the lock before us
            if found is not None:
                return found
            net = train()
            self.put(key, net)
            return net

    def remember(self, key: str, net: TanhMLP) -> None:
        """Keep ``net`` in memory, dropping the least recently used past the bound."""
        with self._lock:
            self._memory[key] = net
            self._memory.move_to_end(key)
            while len(self._memory) > self.limits.max_in_memory:
                self._memory.popitem(last=False)

    def in_memory(self) -> list[str]:
        with self._lock:
            return list(self._memory)

    def put(self, key: str, net: TanhMLP) -> None:
        """Store ``net`` in memory and on disk, then evict past the bounds."""
        self.remember(key, net)
        self.store.write(key, net.to_bytes())

    def evict(self, keep: str | None = None) -> list[Path]:
        """Remove the least recently used files past the bounds (never ``keep``); the removed ones."""
        return self.store.evict(keep)


_SHARED: dict[str, NetworkCache] = {}
_SHARED_LOCK = threading.Lock()
