"""The on-disk store behind the IK networks and swing fits: bounds, left-overs, read-only caches."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from stairs.disk_cache import DiskStore


def _aged(path: Path, seconds: float) -> None:
    """Mark ``path`` last touched ``seconds`` [s] ago."""
    then = time.time() - seconds
    os.utime(path, (then, then))


def test_the_least_recently_used_go_first_and_the_kept_key_never(tmp_path: Path) -> None:
    store = DiskStore(tmp_path, ".bin", max_files=3, max_bytes=10_000)
    for k, key in enumerate("abc"):
        store.write(key, b"x" * 10)
        _aged(store.path(key), 100 - k)  # a oldest, c newest
    assert store.read("a") == b"x" * 10  # a used now: b is the oldest
    store.write("d", b"y" * 10)
    assert sorted(p.stem for p in tmp_path.glob("*.bin")) == ["a", "c", "d"]
    # Down to one file: the kept key stays even though it is not the newest.
    _aged(store.path("a"), 1000)
    one = DiskStore(tmp_path, ".bin", max_files=1, max_bytes=10_000)
    assert sorted(p.stem for p in one.evict(keep="a")) == ["c", "d"]
    assert [p.stem for p in tmp_path.glob("*.bin")] == ["a"]


def test_the_byte_bound_holds(tmp_path: Path) -> None:
    store = DiskStore(tmp_path, ".bin", max_files=100, max_bytes=25)
    for k in range(5):
        store.write(f"k{k}", b"z" * 10)
        _aged(store.path(f"k{k}"), 100 - k)
    assert sorted(p.stem for p in tmp_path.glob("*.bin")) == ["k3", "k4"]


def test_left_over_temporary_and_lock_files_are_swept_after_an_hour(tmp_path: Path) -> None:
    store = DiskStore(tmp_path, ".bin", max_files=10, max_bytes=10_000)
    store.write("kept", b"1")
    with store.making("kept"):
        pass
    with store.making("orphan"):  # its value was never written (a trainer killed mid-way)
        pass
    old_tmp, new_tmp = tmp_path / "old.tmp", tmp_path / "new.tmp"
    old_tmp.write_bytes(b"half")
    new_tmp.write_bytes(b"being written")
    for p in (old_tmp, tmp_path / "orphan.lock", tmp_path / "kept.lock"):
        _aged(p, 2 * 3600)
    store.evict()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kept.bin", "kept.lock", "new.tmp"]


def test_a_cache_this_process_may_not_change_is_read_and_left(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Shared read-only (another user's, a mounted image layer): reads work, eviction and
    writes give up without raising, nothing is lost."""
    store = DiskStore(tmp_path, ".bin", max_files=1, max_bytes=10_000)
    store.write("a", b"1")
    (tmp_path / "b.bin").write_bytes(b"2")
    _aged(tmp_path / "b.bin", 100)
    (tmp_path / "old.tmp").write_bytes(b"half")
    _aged(tmp_path / "old.tmp", 2 * 3600)

    def refuse(self: Path, missing_ok: bool = False) -> None:
        raise PermissionError(13, "Permission denied", str(self))

    monkeypatch.setattr(Path, "unlink", refuse)
    assert store.evict(keep="a") == []
    store.write("c", b"3")  # the value is written (the folder allows it) but nothing is removed
    assert [store.read(k) for k in "abc"] == [b"1", b"2", b"3"]
    assert (tmp_path / "old.tmp").exists()
