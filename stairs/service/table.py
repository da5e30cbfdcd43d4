"""The comparison table of the strategies, printed next to the paper's Table IV."""

from __future__ import annotations

from collections.abc import Mapping

from stairs.planning.result_document import PAPER_TABLE_IV

__all__ = ["comparison_table"]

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


def comparison_table(metrics: Mapping[str, Mapping[str, float]], markdown: bool = False) -> str:
    """One row per strategy (name -> metrics); the paper's value follows ours in parentheses.

    ``markdown`` gives a markdown table (the recording's metrics document) instead of text columns.
    """
    header = ["strategy"] + [label for _, label, _ in _COLUMNS]
    rows = []
    for name, values in metrics.items():
        paper = PAPER_TABLE_IV.get(name, {})
        row = [name]
        for key, _, fmt in _COLUMNS:
            cell = fmt.format(values[key])
            if key in paper:
                cell += f" ({fmt.format(paper[key])})"
            row.append(cell)
        rows.append(row)
    note = "(paper's Table IV in parentheses: approximate values for unstated stairs)"
    if markdown:
        table = [header, ["---"] * len(header), *rows]
        cells = [[c.replace("|", "\\|") for c in r] for r in table]  # |acc| must not split a column
        return "\n".join("| " + " | ".join(r) + " |" for r in cells) + "\n\n" + note
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in [header, *rows]]
    lines.insert(1, "  ".join("-" * w for w in widths))
    lines.append(note)
    return "\n".join(lines)
