"""Planning jobs on a fixed set of worker processes, one pool per worker, a queue in front."""

from __future__ import annotations

import multiprocessing
import os
import threading
from collections import deque
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any

from stairs.service.worker import plan_request, start_worker, warm_up

__all__ = ["Dispatcher", "Job", "WorkerDied"]


class WorkerDied(Exception):
    """The worker process planning a job died again after the job's one retry."""


@dataclass(eq=False)
class Job:
    """One request being planned, and every query waiting for its answer.

    Attributes:
        key: fingerprint of the request's payload (identical retries join the same job), or
            None for one that is never joined (an oversized payload, refused for its size).
        queries: the zenoh queries to answer, in arrival order.
        data: the validated, normalised request (None until validated).
        retry_budget_s: how long [s] its refused plans may take for one more of its alternatives
            (:meth:`~stairs.service.limits.ServiceLimits.retry_budget`, set with ``data``).
        crashes: how many times a worker died while planning it.
    """

    key: str | None
    queries: list[Any]
    data: dict[str, Any] | None = None
    retry_budget_s: float = 0.0
    crashes: int = 0


class Dispatcher:
    """Runs jobs on ``workers`` single-process pools (spawned, never forked).

    A job waits in this dispatcher's queue until a worker is free, so a worker that dies
    fails only the job it was planning: that job is retried once on a fresh process (the
    worker's pool is replaced), and the jobs still queued are untouched. A job whose worker
    dies twice finishes with :class:`WorkerDied`.

    Args:
        workers: worker processes.
        finish: called as ``finish(job, future)`` once per job, from the dispatcher's thread;
            ``future`` holds the worker's answer or its exception.
        retries: how many times a job whose worker died is planned again.
        task: what a worker runs for a job: ``task(request, retry_budget_s)`` (a module-level function: it is pickled).
        warm: what each new worker runs once before its first job.
    """

    def __init__(
        self,
        workers: int,
        finish: Callable[[Job, Future], None],
        retries: int = 1,
        task: Callable[[dict[str, Any], float], Any] = plan_request,
        warm: Callable[[], None] = warm_up,
    ) -> None:
        self._finish = finish
        self._task = task
        self._warm = warm
        self._retries = retries
        self._pools: list[ProcessPoolExecutor | None] = [None] * workers
        self._running: list[Job | None] = [None] * workers
        self._queue: deque[Job] = deque()
        self._done: deque[tuple[int, Job, Future]] = deque()
        self._cond = threading.Condition()
        self._closed = False
        self._restarts = 0
        self._thread = threading.Thread(target=self._loop, name="stairs-dispatcher", daemon=True)

    def _new_pool(self) -> ProcessPoolExecutor:
        context = multiprocessing.get_context("spawn")  # never fork a process holding zenoh state
        pool = ProcessPoolExecutor(max_workers=1, mp_context=context, initializer=start_worker, initargs=(os.getpid(),))
        pool.submit(self._warm).result()  # started and warm now, not on its first request
        return pool

    def start(self) -> None:
        """Start and warm every worker (in parallel), then begin dispatching."""
        pools: list[ProcessPoolExecutor | None] = [None] * len(self._pools)

        def make(i: int) -> None:
            pools[i] = self._new_pool()

        starters = [threading.Thread(target=make, args=(i,)) for i in range(len(pools))]
        for t in starters:
            t.start()
        for t in starters:
            t.join()
        if any(p is None for p in pools):
            for p in pools:
                if p is not None:
                    p.shutdown(wait=False, cancel_futures=True)
            raise RuntimeError("a planning worker failed to start")
        self._pools = pools
        self._thread.start()

    def submit(self, job: Job) -> None:
        """Queue ``job``; it starts as soon as a worker is free."""
        with self._cond:
            if self._closed:
                raise RuntimeError("the dispatcher is closed")
            self._queue.append(job)
            self._cond.notify_all()

    def stats(self) -> dict[str, int]:
        """Queued and running jobs, and worker processes replaced after dying."""
        with self._cond:
            running = sum(j is not None for j in self._running)
            return {"queued": len(self._queue), "running": running, "worker_restarts": self._restarts}

    def close(self) -> None:
        """Finish every queued and running job, then end the workers."""
        with self._cond:
            self._closed = True
            self._cond.notify_all()
        if self._thread.is_alive():
            self._thread.join()
        with self._cond:
            pools, self._pools = self._pools, [None] * len(self._pools)
        for pool in pools:
            if pool is not None:
                pool.shutdown(wait=True, cancel_futures=True)

    def _idle(self) -> bool:
        return not self._queue and not self._done and all(j is None for j in self._running)

    def _free_slot(self) -> int | None:
        if not self._queue:
            return None
        for i, (pool, job) in enumerate(zip(self._pools, self._running, strict=True)):
            if pool is not None and job is None:
                return i
        return None

    def _has_work(self) -> bool:
        return bool(self._done) or self._free_slot() is not None or (self._closed and self._idle())

    def _loop(self) -> None:
        while True:
            with self._cond:
                self._cond.wait_for(self._has_work)
                if self._done:
                    slot, job, future = self._done.popleft()
                    self._running[slot] = None
                    pool = None
                elif (free := self._free_slot()) is not None:
                    slot, job, future = free, self._queue.popleft(), None
                    self._running[slot] = job
                    pool = self._pools[slot]
                else:
                    return  # closed, and nothing left to do
            if future is None:
                self._start(slot, job, pool)
            else:
                self._settle(slot, job, future)

    def _start(self, slot: int, job: Job, pool: ProcessPoolExecutor | None) -> None:
        future: Future
        if job.data is None:  # submitted before validation: a bug, answered as one
            future = Future()
            future.set_exception(RuntimeError("a job was dispatched without its validated request"))
        else:
            try:
                if pool is None:  # _free_slot only picks live pools; kept safe all the same
                    raise BrokenProcessPool("no worker process in this slot")
                future = pool.submit(self._task, job.data, job.retry_budget_s)
            except (BrokenProcessPool, RuntimeError) as err:
                future = Future()
                future.set_exception(BrokenProcessPool(str(err)))
        future.add_done_callback(lambda f: self._completed(slot, job, f))

    def _completed(self, slot: int, job: Job, future: Future) -> None:
        # Runs on the pool's own thread: hand over, decide on the dispatcher's.
        with self._cond:
            self._done.append((slot, job, future))
            self._cond.notify_all()

    def _settle(self, slot: int, job: Job, future: Future) -> None:
        if not isinstance(future.exception(), BrokenProcessPool):
            self._finish(job, future)
            return
        job.crashes += 1
        with self._cond:
            broken, self._pools[slot] = self._pools[slot], None
            self._restarts += 1
            if job.crashes <= self._retries:
                self._queue.appendleft(job)  # first in line for the next free worker
        threading.Thread(target=self._replace, args=(slot, broken), name=f"stairs-respawn-{slot}", daemon=True).start()
        if job.crashes > self._retries:
            failed: Future = Future()
            failed.set_exception(WorkerDied(f"the worker process planning it died {job.crashes} times"))
            self._finish(job, failed)

    def _replace(self, slot: int, broken: ProcessPoolExecutor | None) -> None:
        if broken is not None:
            broken.shutdown(wait=False, cancel_futures=True)
        pool: ProcessPoolExecutor | None = None
        while pool is None:
            try:
                pool = self._new_pool()
            except (BrokenProcessPool, OSError, RuntimeError):
                with self._cond:
                    if self._closed:
                        return
                    self._cond.wait(timeout=1.0)  # back off before spawning again
        with self._cond:
            if self._closed and self._idle():
                pool.shutdown(wait=False)
                return
            self._pools[slot] = pool
            self._cond.notify_all()
