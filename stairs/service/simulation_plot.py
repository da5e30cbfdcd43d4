"""The planned and simulated root paths of ``stairs simulate``, side view, one panel per strategy."""

from __future__ import annotations

import io
from collections.abc import Mapping

from stairs.simulation.simulation_report import SimulationReport

__all__ = ["root_paths"]


def root_paths(reports: Mapping[str, SimulationReport], robot: str) -> bytes:
    """PNG bytes: the root as planned and as simulated, side view (x-z) above, top view (x-y)
    below, a column per strategy, the fall marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(reports), figsize=(4.2 * len(reports), 6.0), squeeze=False, sharex="col")
    for k, (name, report) in enumerate(reports.items()):
        side, top = axes[0][k], axes[1][k]
        for ax, column in ((side, 2), (top, 1)):
            ax.plot(report.root_ref[:, 0], report.root_ref[:, column], color="0.4", lw=2.0, label="planned")
            ax.plot(report.root[:, 0], report.root[:, column], color="tab:red", lw=1.2, label="simulated")
            if report.fall_time is not None:
                ax.plot(report.root[-1, 0], report.root[-1, column], "x", color="tab:red", ms=9)
            ax.grid(alpha=0.3)
        verdict = "reached the bottom" if report.standing else (
            f"fell at {report.fall_time:.2f} s" if report.fall_time is not None else "stopped short"
        )  # fmt: skip
        side.set_title(f"{name}: {verdict}", fontsize=10)
        top.set_xlabel("x [m]")
    axes[0][0].set_ylabel("root z [m] (side view)")
    axes[1][0].set_ylabel("root y [m] (top view)")
    axes[0][0].legend(loc="best", fontsize=8)
    model = next(iter(reports.values())).as_dict()["model"]
    # On two lines: one strategy's column is narrower than the title on one.
    fig.suptitle(f"{robot}: the root as planned and in MuJoCo\n{model}", fontsize=11)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100)
    plt.close(fig)
    return buffer.getvalue()
