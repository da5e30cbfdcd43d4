"""The dispatcher's worker processes: a crash fails no job that was not on the crashed worker."""

from __future__ import annotations

import os
import threading
import time
from concurrent.futures import Future
from pathlib import Path
from typing import Any

import pytest

from stairs.service.dispatcher import Dispatcher, Job, WorkerDied
from tests.service.zenoh_helpers import patient


def echo(data: dict[str, Any], retry_budget_s: float) -> Any:
    """A job's work in a worker: sleep, die, or die once (a marker file says it died already)."""
    time.sleep(data.get("sleep", 0.0))
    if data.get("die"):
        os._exit(1)
    marker = data.get("die_once")
    if marker is not None and not os.path.exists(marker):
        open(marker, "w").close()
        os._exit(1)
    return data["n"], os.getpid(), retry_budget_s


def nothing() -> None:
    """Warm-up of the test workers (no planner to import)."""


class _Collector:
    def __init__(self, count: int) -> None:
        self.outcomes: dict[int, Any] = {}
        self.done = threading.Event()
        self.count = count

    def __call__(self, job: Job, future: Future) -> None:
        assert job.data is not None
        error = future.exception()
        self.outcomes[job.data["n"]] = error if error is not None else future.result()
        if len(self.outcomes) == self.count:
            self.done.set()


def _run(jobs: list[dict[str, Any]], workers: int) -> tuple[dict[int, Any], dict[str, int]]:
    collect = _Collector(len(jobs))
    dispatcher = Dispatcher(workers, collect, task=echo, warm=nothing)
    dispatcher.start()
    try:
        for data in jobs:
            dispatcher.submit(Job(str(data["n"]), [], data, retry_budget_s=data["n"] + 0.5))
        assert collect.done.wait(patient(120)), f"only {sorted(collect.outcomes)} of {len(jobs)} jobs finished"
        return collect.outcomes, dispatcher.stats()
    finally:
        dispatcher.close()


@pytest.mark.slow
def test_a_crash_fails_only_its_own_job_after_one_retry() -> None:
    # Job 0 kills its worker every time; jobs 1-5 run beside it and queue behind it.
    jobs = [{"n": 0, "die": True}] + [{"n": n, "sleep": 0.2} for n in range(1, 6)]
    outcomes, stats = _run(jobs, workers=2)
    assert isinstance(outcomes[0], WorkerDied)
    assert str(outcomes[0]) == "the worker process planning it died 2 times"
    assert sorted(n for n, v in outcomes.items() if not isinstance(v, Exception)) == [1, 2, 3, 4, 5]
    assert all(outcomes[n][0] == n for n in range(1, 6))
    assert all(outcomes[n][2] == n + 0.5 for n in range(1, 6))  # each job's own retry budget reached its worker
    assert stats == {"queued": 0, "running": 0, "worker_restarts": 2}


@pytest.mark.slow
def test_a_job_whose_worker_died_once_is_planned_again(tmp_path: Path) -> None:
    marker = str(tmp_path / "died")
    outcomes, stats = _run([{"n": 7, "die_once": marker}, {"n": 8, "sleep": 0.5}], workers=1)
    assert outcomes[7][0] == 7
    assert outcomes[8][0] == 8
    assert stats["worker_restarts"] == 1


def test_close_finishes_what_was_queued() -> None:
    collect = _Collector(4)
    dispatcher = Dispatcher(1, collect, task=echo, warm=nothing)
    dispatcher.start()
    for n in range(4):
        dispatcher.submit(Job(str(n), [], {"n": n, "sleep": 0.1}))
    dispatcher.close()
    assert sorted(collect.outcomes) == [0, 1, 2, 3]
    with pytest.raises(RuntimeError, match="closed"):
        dispatcher.submit(Job("late", [], {"n": 9}))
