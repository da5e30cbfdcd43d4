"""Output writers: one :class:`Writer` subclass per format, registered by name.

The CLI (``--json``, ``--rrd``, ``--plots``, ``--out``) and the service's workers render through
:func:`render`; a new format is a subclass in its own file and one line in :data:`WRITERS`.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

from stairs.service.writers.arrow_writer import ARROW_ENCODING, ArrowWriter
from stairs.service.writers.json_writer import JsonWriter
from stairs.service.writers.plots_writer import PlotsWriter
from stairs.service.writers.rerun_writer import RerunWriter
from stairs.service.writers.writer import Writer

if TYPE_CHECKING:
    from stairs.planning.plan_result import Plan
    from stairs.planning.request import PlanRequest

WRITERS: dict[str, type[Writer]] = {cls.name: cls for cls in (JsonWriter, ArrowWriter, RerunWriter, PlotsWriter)}
"""Writer name -> class."""


def render(
    writers: list[Writer], request: PlanRequest, plan: Plan
) -> tuple[dict[str, dict[str, bytes]], dict[str, float]]:
    """Every writer's files by writer name, and the stage timings with each writer's time in [s].

    The JSON writer runs last, so that its document holds the other writers' times (not its own).
    """
    timing = dict(plan.timing)
    outputs: dict[str, dict[str, bytes]] = {}
    for writer in sorted(writers, key=lambda w: isinstance(w, JsonWriter)):
        start = time.perf_counter()
        outputs[writer.name] = writer.render(request, plan, timing)
        timing[writer.name] = time.perf_counter() - start  # after rendering: not in its own document
    return outputs, timing


__all__ = ["ARROW_ENCODING", "WRITERS", "ArrowWriter", "JsonWriter", "PlotsWriter", "RerunWriter", "Writer", "render"]
