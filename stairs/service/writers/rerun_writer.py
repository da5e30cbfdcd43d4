"""The Rerun recording of a plan (.rrd), as docs/recording.md describes it."""

from __future__ import annotations

from typing import TYPE_CHECKING

from stairs.service.writers.writer import Writer

if TYPE_CHECKING:
    from stairs.planning.plan_result import Plan
    from stairs.planning.request import PlanRequest

__all__ = ["RerunWriter"]


class RerunWriter(Writer):
    """``plan.rrd``: one complete recording, named by the request's id."""

    name = "recording"
    default_path = "plan.rrd"
    encoding = "application/vnd.rerun.rrd"

    def render(self, request: PlanRequest, plan: Plan, timing: dict[str, float]) -> dict[str, bytes]:
        from stairs.service.recording import build_recording

        return {"": build_recording(plan, request.id)}
