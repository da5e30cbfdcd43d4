"""The paper's figures as PNG files."""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

from stairs.service.writers.writer import Writer

if TYPE_CHECKING:
    from stairs.planning.plan_result import Plan
    from stairs.planning.request import PlanRequest

__all__ = ["PlotsWriter"]


class PlotsWriter(Writer):
    """``plots/``: swing ankle and leg, motion snapshots, joints (matplotlib, headless)."""

    name = "plots"
    default_path = "plots"
    encoding = "image/png"

    def render(self, request: PlanRequest, plan: Plan, timing: dict[str, float]) -> dict[str, bytes]:
        from stairs.service.plots import write_plots

        with tempfile.TemporaryDirectory(prefix="stairs-plots-") as staging:
            return {p.name: p.read_bytes() for p in sorted(write_plots(plan, Path(staging)))}
