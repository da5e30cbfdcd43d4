"""Base class of the output writers: one plan, rendered as named files."""

from __future__ import annotations

import abc
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the planner's types, for annotations only: writers load on demand
    from stairs.planning.plan_result import Plan
    from stairs.planning.request import PlanRequest

__all__ = ["Writer"]


class Writer(abc.ABC):
    """Renders a plan as files: ``{relative path: bytes}``, all in memory, so that nothing is
    written until every writer asked for has succeeded (no half output).

    Attributes:
        name: the writer's name in :data:`~stairs.service.writers.WRITERS` and in the stage timings.
        default_path: where ``stairs plan --out DIR`` puts it, relative to DIR (a folder for
            writers of several files).
        encoding: the zenoh encoding the service replies with, for a single-file writer.
    """

    name: str = ""
    default_path: str = ""
    encoding: str = "application/octet-stream"

    @abc.abstractmethod
    def render(self, request: PlanRequest, plan: Plan, timing: dict[str, float]) -> dict[str, bytes]:
        """The files of ``plan`` (``timing``: the stage times measured so far, in [s])."""
