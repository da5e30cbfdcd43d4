"""Which stairs plan: a sweep of rise x tread for every strategy, as a table and a figure.

Run: .venv/bin/python benchmark/stair_envelope.py [--out docs/images/envelope.png]

Each stair is planned with the default request (paper robot, 3 steps) at 100 Hz, one strategy
at a time. A stair "plans" when every check holds and the whole swinging foot stays 1 cm from
the stairs; "close" when it plans with less clearance; else the refusal's field is counted.
The building-code envelope (rise 0.10-0.22 m, tread 0.22-0.36 m, 2 rise + tread 0.55-0.70 m)
is outlined. ``--scale 0.8`` plans for the paper robot with every link scaled (all three
strategies in one request, so a stair counts once). To draw the same figure for an earlier
commit, run this file against a worktree of it: ``git worktree add /tmp/before REV &&
PYTHONPATH=/tmp/before .venv/bin/python benchmark/stair_envelope.py --out before.png``.
``--ik-check`` plans every envelope stair at 1 kHz with the default solver (``neural-amortised``)
and with the closed form, and prints the largest joint difference over all of them.
"""

from __future__ import annotations

import argparse
import collections
from pathlib import Path

import numpy as np
from machine import cpu_name

from stairs.exceptions import StairsError
from stairs.planning.planner import PlannerConfig, plan
from stairs.robot.paper_robot import PaperRobot
from stairs.robot.parameters import BipedParameters

STRATEGIES = ("brachistochrone", "circular", "virtual_slope")
RISES = np.round(np.arange(0.08, 0.2401, 0.02), 2)
TREADS = np.round(np.arange(0.20, 0.3801, 0.02), 2)


def in_envelope(rise: float, tread: float) -> bool:
    return (
        0.10 - 1e-9 <= rise <= 0.22 + 1e-9
        and 0.22 - 1e-9 <= tread <= 0.36 + 1e-9
        and (0.55 - 1e-9 <= 2 * rise + tread <= 0.70 + 1e-9)
    )


def status(rise: float, tread: float, strategy: str) -> str:
    try:
        result = plan(PlannerConfig(rise=float(rise), tread=float(tread), rate_hz=100.0, strategies=(strategy,)))
    except StairsError as err:
        return f"refused: {err.field}"
    return "plans" if result.plans[strategy].metrics.min_foot_clearance >= 0.01 - 1e-6 else "close"


def scaled_status(rise: float, tread: float, robot: PaperRobot) -> str:
    try:
        result = plan(PlannerConfig(robot=robot, rise=float(rise), tread=float(tread), rate_hz=100.0))
    except StairsError as err:
        return f"refused: {err.field}: {err.reason}"
    clear = all(sp.metrics.min_foot_clearance >= 0.01 - 1e-6 for sp in result.plans.values())
    return "plans" if clear else "close"


def scaled(factor: float) -> None:
    base = BipedParameters()
    robot = PaperRobot(BipedParameters(**{f"l{i}": factor * getattr(base, f"l{i}") for i in range(1, 10)}))
    envelope = [(r, t) for r in RISES for t in TREADS if in_envelope(r, t)]
    states = {(r, t): scaled_status(r, t, robot) for r, t in envelope}
    print(f"machine: {cpu_name()}; paper robot, every link x{factor}, all three strategies per request")
    counts = collections.Counter(v.split(":")[0] for v in states.values())
    print(f"envelope stairs: {counts['plans']} of {len(envelope)} plan 1 cm clear, {counts['close']} nearer")
    for (r, t), v in sorted(states.items()):
        if v != "plans":
            print(f"  {r:.2f} x {t:.2f}: {v}")


def ik_check() -> None:
    envelope = [(r, t) for r in RISES for t in TREADS if in_envelope(r, t)]
    worst, where, samples = 0.0, None, 0
    for r, t in envelope:
        try:
            default = plan(PlannerConfig(rise=float(r), tread=float(t)))
        except StairsError as err:
            print(f"  {r:.2f} x {t:.2f}: refused ({err.field})")
            continue
        closed = plan(PlannerConfig(rise=float(r), tread=float(t), ik="analytic"))
        for name, sp in default.plans.items():
            diff = float(np.abs(sp.joints - closed.plans[name].joints).max())
            samples += sp.t.size
            if diff > worst:
                worst, where = diff, (r, t, name)
    print(f"machine: {cpu_name()}; {len(envelope)} envelope stairs, 3 strategies, 1 kHz, {samples} samples")
    print(f"neural-amortised (default) vs analytic: largest joint difference {worst:.2e} rad at {where}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, help="write the figure here (PNG)")
    parser.add_argument("--scale", type=float, help="the paper robot with every link scaled by this factor")
    parser.add_argument("--ik-check", action="store_true", help="the default IK against the closed form, 1 kHz")
    args = parser.parse_args()
    if args.ik_check:
        ik_check()
        return
    if args.scale is not None:
        scaled(args.scale)
        return
    grid = {(r, t, s): status(r, t, s) for r in RISES for t in TREADS for s in STRATEGIES}
    print(f"machine: {cpu_name()}")
    print("| strategy | envelope stairs that plan (1 cm clear) | close | refused (by field) |")
    print("|---|---|---|---|")
    envelope = [(r, t) for r in RISES for t in TREADS if in_envelope(r, t)]
    for s in STRATEGIES:
        counts = collections.Counter(grid[(r, t, s)] for r, t in envelope)
        refused = ", ".join(
            f"{k.removeprefix('refused: ')} {v}" for k, v in sorted(counts.items()) if k.startswith("refused")
        )
        print(f"| {s} | {counts['plans']} of {len(envelope)} | {counts['close']} | {refused or '-'} |")
    missing = sorted({(r, t) for r, t in envelope for s in STRATEGIES if grid[(r, t, s)] != "plans"})
    print("envelope stairs that do not plan for every strategy:", ", ".join(f"{r:.2f} x {t:.2f}" for r, t in missing))
    if args.out is not None:
        _figure(grid, args.out)
        print(f"wrote {args.out}")


def _figure(grid: dict[tuple[float, float, str], str], out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colors = {"plans": "#2e8b57", "close": "#e0a030"}
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.4), sharey=True)
    for ax, s in zip(axes, STRATEGIES, strict=True):
        for r in RISES:
            for t in TREADS:
                state = grid[(r, t, s)]
                ax.scatter(t, r, s=70, marker="s", color=colors.get(state, "#c03030"))
        # The envelope: the rise and tread box, cut by 2 rise + tread in [0.55, 0.70].
        tt = np.linspace(0.22, 0.36, 50)
        for total in (0.55, 0.70):
            ax.plot(tt, np.clip((total - tt) / 2, 0.10, 0.22), "k--", lw=1)
        ax.plot([0.22, 0.36, 0.36, 0.22, 0.22], [0.10, 0.10, 0.22, 0.22, 0.10], "k-", lw=0.8)
        ax.set_title(s)
        ax.set_xlabel("tread [m]")
    axes[0].set_ylabel("rise [m]")
    handles = [plt.Line2D([], [], marker="s", ls="", color=c, label=k) for k, c in (*colors.items(),)]
    handles.append(plt.Line2D([], [], marker="s", ls="", color="#c03030", label="refused"))
    fig.legend(handles=handles, loc="lower center", ncol=3)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=100)


if __name__ == "__main__":
    main()
