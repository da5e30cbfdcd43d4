"""The comparison table of the strategies, printed next to the paper's Table IV."""

from __future__ import annotations

from collections.abc import Mapping

from stairs.planning.result_document import PAPER_TABLE_IV

__all__ = ["BALANCE_LABELS", "comparison_table", "metrics_markdown", "text_table"]

BALANCE_LABELS = {
    "lipm": "the paper's one-mass plan (reproduces its Table IV)",
    "multibody": "balanced for the full body (the default)",
    "multibody_3d": "balanced for the full body in 3-D, the 3-D checks as constraints",
}
"""What each ``balance`` mode's table is, in the line above it."""

_COLUMNS = (
    ("initial_hip_height", "initial hip height [m]", "{:.3f}"),
    ("max_abs_joint_acc", "max |acc| [rad/s^2]", "{:.1f}"),
    ("max_abs_joint_jerk", "max |jerk| [rad/s^3]", "{:.0f}"),
    ("max_abs_stance_joint_acc", "stance |acc| [rad/s^2]", "{:.2f}"),
    ("max_abs_stance_joint_jerk", "stance |jerk| [rad/s^3]", "{:.1f}"),
    ("max_abs_hip_z_acc", "hip z |acc| [m/s^2]", "{:.3f}"),
    ("max_abs_hip_z_jerk", "hip z |jerk| [m/s^3]", "{:.2f}"),
    ("min_foot_clearance", "min clearance [m]", "{:.4f}"),
    ("max_ik_error", "max IK error [m]", "{:.1e}"),
    ("zmp_margin", "ZMP margin [m]", "{:.4f}"),
    ("zmp_margin_multibody", "multibody ZMP margin [m]", "{:.4f}"),
    ("max_com_hip_distance", "CoM-hip [m]", "{:.3f}"),
    ("min_normal_load", "least load [x weight]", "{:.2f}"),
    ("max_friction_ratio", "friction needed", "{:.2f}"),
)

_NOTE = "(paper's Table IV in parentheses: approximate values for unstated stairs)"


def _cells(metrics: Mapping[str, Mapping[str, float | None]]) -> list[list[str]]:
    """Per strategy, its formatted value of each column, the paper's in parentheses after it."""
    out = []
    for name, values in metrics.items():
        paper = PAPER_TABLE_IV.get(name, {})
        row = []
        for key, _, fmt in _COLUMNS:
            cell = fmt.format(values[key])
            if key in paper:
                cell += f" ({fmt.format(paper[key])})"
            row.append(cell)
        out.append(row)
    return out


def comparison_table(metrics: Mapping[str, Mapping[str, float | None]]) -> str:
    """One row per strategy (name -> metrics) in text columns; the paper's value follows ours
    in parentheses."""
    header = ["strategy"] + [label for _, label, _ in _COLUMNS]
    rows = [[name, *cells] for name, cells in zip(metrics, _cells(metrics), strict=True)]
    return text_table(header, rows) + "\n" + _NOTE


def text_table(header: list[str], rows: list[list[str]]) -> str:
    """Left-aligned text columns under ``header``, a rule of dashes below it."""
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in [header, *rows]]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def metrics_markdown(metrics: Mapping[str, Mapping[str, float | None]]) -> str:
    """The same table as markdown with a row per metric and a column per strategy (the
    recording's metrics document: a narrow panel shows every metric)."""
    by_strategy = _cells(metrics)
    rows = [["metric", *metrics], ["---"] * (len(metrics) + 1)]
    rows += [[label, *(cells[k] for cells in by_strategy)] for k, (_, label, _) in enumerate(_COLUMNS)]
    cells = [[c.replace("|", "\\|") for c in r] for r in rows]  # |acc| must not split a column
    return "\n".join("| " + " | ".join(r) + " |" for r in cells) + "\n\n" + _NOTE
