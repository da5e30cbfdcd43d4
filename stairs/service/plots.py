"""The paper's figures as PNG files (matplotlib, headless)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: the CLI writes files and never opens a window

import matplotlib.pyplot as plt
import numpy as np

from stairs.planning.feet import AIRBORNE
from stairs.planning.metrics import joint_derivatives
from stairs.planning.plan_result import Plan, StrategyPlan

__all__ = ["write_plots"]

_LEG_COLORS = {1: "tab:red", 2: "tab:blue"}


def _stairs(ax: plt.Axes, plan: Plan) -> None:
    profile = plan.stairs.profile()
    ax.fill_between(profile[:, 0], profile[:, 1], profile[:, 1].min() - 0.05, step=None, color="0.85")
    ax.plot(profile[:, 0], profile[:, 1], color="0.3", lw=1.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")


def _robot(ax: plt.Axes, sp: StrategyPlan, i: int, alpha: float = 1.0) -> None:
    p = sp.points
    ax.plot(*np.stack([p["H"][i], p["U"][i]]).T, color="k", lw=2, alpha=alpha)
    for leg in (1, 2):
        chain = np.stack([p[n][i] for n in ("H", f"K{leg}", f"A{leg}", f"S{leg}", f"T{leg}")])
        ax.plot(chain[:, 0], chain[:, 1], "-o", color=_LEG_COLORS[leg], lw=1.5, ms=2, alpha=alpha)


def _step_window(sp: StrategyPlan, index: int) -> np.ndarray:
    """Samples of step ``index`` (1-based)."""
    t = sp.t
    # A step starts with its lift-off's first turn: about S (toe-foot) or about T (rigid foot).
    first = ("lift-off: sole", "lift-off: foot")
    starts = sorted({e.time for e in sp.events if e.name.startswith(first)})
    start = starts[index - 1]
    end = starts[index] if index < len(starts) else t[-1]
    return np.flatnonzero((t >= start) & (t <= end))


def _swing_ankle(plan: Plan, sp: StrategyPlan, path: Path) -> None:
    step = 2 if len(plan.feet.swings) > 2 else 1
    leg = 1 if step % 2 else 2
    rows = _step_window(sp, step)
    ankle = sp.targets[f"A{leg}"][rows]
    t = sp.t[rows]
    names = [e for e in sp.events if e.leg == leg and t[0] <= e.time <= t[-1]]
    fig, ax = plt.subplots(figsize=(8, 4))
    _stairs(ax, plan)
    bounds = [e.time for e in names] + [t[-1]]
    for k, event in enumerate(names):
        sel = (t >= bounds[k]) & (t <= bounds[k + 1])
        ax.plot(ankle[sel, 0], ankle[sel, 1], lw=2.5, label=event.name)
    ax.set_xlim(ankle[:, 0].min() - 0.1, ankle[:, 0].max() + 0.25)
    ax.set_ylim(ankle[:, 1].min() - 0.08, ankle[:, 1].max() + 0.08)
    ax.set_title(f"Swing ankle trajectory, leg {leg}, step {step}")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _swing_leg(plan: Plan, sp: StrategyPlan, path: Path) -> None:
    step = 2 if len(plan.feet.swings) > 2 else 1
    leg = 1 if step % 2 else 2
    rows = _step_window(sp, step)
    fig, ax = plt.subplots(figsize=(8, 6))
    _stairs(ax, plan)
    for i in rows[:: max(1, rows.size // 14)]:
        chain = np.stack([sp.points[n][i] for n in ("H", f"K{leg}", f"A{leg}", f"S{leg}", f"T{leg}")])
        airborne = plan.feet.contact[leg - 1, i] == AIRBORNE
        ax.plot(chain[:, 0], chain[:, 1], "-o", ms=2, color="tab:orange" if airborne else "tab:purple", alpha=0.7)
    ax.plot(*sp.targets[f"A{leg}"][rows].T, "k--", lw=1, label="planned ankle")
    ax.set_title(f"Swing leg {leg} during step {step} ({sp.strategy} hip); orange: airborne")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _snapshots(plan: Plan, path: Path) -> None:
    plans = list(plan.plans.values())
    fig, axes = plt.subplots(len(plans), 1, figsize=(12, 3.6 * len(plans)), squeeze=False)
    for ax, sp in zip(axes[:, 0], plans, strict=True):
        _stairs(ax, plan)
        for i in np.linspace(0, sp.t.size - 1, 16).astype(int):
            _robot(ax, sp, i, alpha=0.55)
        ax.set_title(f"{sp.strategy}: motion snapshots every {sp.t[-1] / 15:.2f} s")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _joints(plan: Plan, path: Path) -> None:
    plans = list(plan.plans.values())
    fig, axes = plt.subplots(len(plans), 4, figsize=(16, 3.2 * len(plans)), squeeze=False)
    labels = ("position [rad]", "velocity [rad/s]", "acceleration [rad/s^2]", "jerk [rad/s^3]")
    for row, sp in zip(axes, plans, strict=True):
        dt = sp.t[1] - sp.t[0]
        series = (sp.joints[:, :4], *joint_derivatives(sp.joints[:, :4], dt))
        for ax, values, label in zip(row, series, labels, strict=True):
            for j in range(4):
                ax.plot(sp.t, values[:, j], lw=0.8, label=f"theta{j + 1}")
            ax.set_title(f"{sp.strategy}: {label}", fontsize=9)
            ax.set_xlabel("t [s]")
        row[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def write_plots(plan: Plan, directory: Path) -> list[Path]:
    """Write the paper's figures into ``directory`` (created if needed); returns the files."""
    directory.mkdir(parents=True, exist_ok=True)
    first = next(iter(plan.plans.values()))
    files = {
        "swing_ankle.png": lambda p: _swing_ankle(plan, first, p),
        "swing_leg.png": lambda p: _swing_leg(plan, first, p),
        "motion_snapshots.png": lambda p: _snapshots(plan, p),
        "joints.png": lambda p: _joints(plan, p),
    }
    written = []
    for name, draw in files.items():
        target = directory / name
        draw(target)
        written.append(target)
    return written
