"""The work a planning worker process does for one request (runs under spawn)."""

from __future__ import annotations

import os
import signal
import threading
import time
from typing import Any

__all__ = ["plan_request", "start_worker", "warm_up"]


def start_worker(parent: int) -> None:
    """Pool initializer: end this worker when the replica that spawned it is gone.

    A replica killed with SIGKILL cannot shut its pool down; without this its workers would
    wait on their task pipe forever. Ctrl-C reaches the whole process group: workers ignore it
    and let the replica finish what it accepted.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(0)

    threading.Thread(target=watch, name="parent-watch", daemon=True).start()


def warm_up() -> None:
    """Import the planner and plan once, so that the first request pays no start-up cost."""
    from stairs.planning.planner import PlannerConfig, plan

    plan(PlannerConfig(strategies=("virtual_slope",), steps=1, rate_hz=50.0))


def plan_request(data: dict[str, Any], retry_budget_s: float) -> tuple[bytes, bytes | None, bytes | None]:
    """Plan one validated request, its refused plans taking at most ``retry_budget_s`` [s] for
    one more of its alternatives (the replica's :meth:`ServiceLimits.retry_budget`).

    Returns:
        (result JSON bytes with ``"final": true``, recording bytes or None, the Arrow series
        or None).

    Raises:
        StairsError: the request cannot be planned (it pickles with its code, field and data,
            so the replica answers with them).
    """
    from stairs.planning.planner import plan
    from stairs.planning.request import parse_request
    from stairs.service.writers import ArrowWriter, JsonWriter, RerunWriter, Writer, render

    request = parse_request(data)
    result = plan(request.to_config(), retry_budget_s)
    if request.outputs.simulation:
        from stairs.simulation.simulate_plan import simulate_plan

        result = simulate_plan(result)
    writers: list[Writer] = [JsonWriter(final=True)]
    if request.outputs.recording:
        writers.append(RerunWriter())
    if request.outputs.format == "arrow":
        writers.append(ArrowWriter())
    outputs, _ = render(writers, request, result)
    recording = outputs["recording"][""] if "recording" in outputs else None
    series = outputs["arrow"][""] if "arrow" in outputs else None
    return outputs["json"][""], recording, series
