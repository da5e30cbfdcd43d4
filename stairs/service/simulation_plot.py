"""The planned and simulated root paths of ``stairs simulate``, side view, one panel per strategy."""

from __future__ import annotations

import io
from collections.abc import Mapping

from stairs.simulation.simulation_report import SimulationReport

__all__ = ["root_paths"]


def root_paths(reports: Mapping[str, SimulationReport], robot: str) -> bytes:
    """PNG bytes: x-z of the root as planned and as simulated, the fall marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(reports), figsize=(4.2 * len(reports), 3.6), squeeze=False, sharey=True)
    for ax, (name, report) in zip(axes[0], reports.items(), strict=True):
        ax.plot(report.root_ref[:, 0], report.root_ref[:, 2], color="0.4", lw=2.0, label="planned")
        ax.plot(report.root[:, 0], report.root[:, 2], color="tab:red", lw=1.2, label="simulated")
        verdict = "reached the bottom" if report.standing else (
            f"fell at {report.fall_time:.2f} s" if report.fall_time is not None else "stopped short"
        )  # fmt: skip
        if report.fall_time is not None:
            ax.plot(report.root[-1, 0], report.root[-1, 2], "x", color="tab:red", ms=9)
        ax.set_title(f"{name}: {verdict}", fontsize=10)
        ax.set_xlabel("x [m]")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("root z [m]")
    axes[0][0].legend(loc="lower left", fontsize=8)
    model = next(iter(reports.values())).as_dict()["model"]
    fig.suptitle(f"{robot}: root path planned and in MuJoCo ({model})", fontsize=11)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    plt.close(fig)
    return buffer.getvalue()
