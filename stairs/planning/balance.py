"""Balance for the full body: move the hip so that the multibody ZMP stays inside the feet."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from stairs.planning.hip_shift_qp import HipShiftQP, ShiftStep

__all__ = ["BALANCE_MARGIN", "BALANCE_MODES", "COARSE_S", "BalanceReport", "balance_hip"]

BALANCE_MODES = ("lipm", "multibody")
"""``lipm``: the paper's one-mass plan as it is; ``multibody``: its hip x corrected until the
full model's ZMP is :data:`BALANCE_MARGIN` inside the support polygon at every sample."""

BALANCE_MARGIN = 0.01
"""Least distance [m] of the multibody ZMP inside the support polygon that ``multibody`` asks."""

COARSE_S = 0.01
"""[s] between the samples the full model is evaluated on while the balance iterates; every
sample is evaluated to accept a path."""

MAX_ITERATIONS = 12
_QP_MARGIN = 0.0015  # [m] asked beyond BALANCE_MARGIN of each linearised step
_JUMP = 0.005  # [m] between neighbouring samples: the support changed (a foot landed or left)
_ROW_S = 0.02  # [s] between the QP's rows (besides the support's jumps and the worst samples)
_EVALUATIONS = 3  # full evaluations at most that may restart a stalled iteration
_PROGRESS = 0.0005  # [m]: two steps running that gain less margin than this end the iteration


@dataclass(frozen=True)
class BalanceReport:
    """How the multibody balance went.

    Attributes:
        iterations: QP steps taken (0: the plan was balanced as it was).
        evaluations: full-model evaluations on every sample (the first, the plan's own, counted).
        margin: least distance [m] of the multibody ZMP inside the support at the end.
        residual: how far [m] the margin falls short of :data:`BALANCE_MARGIN` (0: met).
        shift: largest change of the hip x [m] from the one-mass plan.
        index: the sample of the least margin. limit: what stops the margin there when it is
            short: ``"support"`` (the polygon is too narrow for it), or the name of the limit
            that holds the hip back (e.g. ``"leg 1 reach"``: that leg cannot stretch further);
            ``""`` when met.
    """

    iterations: int
    evaluations: int
    margin: float
    residual: float
    shift: float
    index: int
    limit: str


Evaluate = Callable[[np.ndarray, "np.ndarray | None"], tuple[np.ndarray, np.ndarray]]
"""(Hip x (n,) [m], the sample indices to evaluate, None for all) -> (multibody ZMP x [m],
CoM height above the ground plane [m]) at those samples."""

Limits = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
"""Hip x (n,) -> (slope (k, n), room (k, n)): each of k limits holds while ``slope * dx <=
room`` (linearised at that hip x; e.g. a leg's hip-ankle distance under its longest [m], an
ankle angle inside its range [rad])."""


def balance_hip(
    t: np.ndarray, hip_x: np.ndarray, evaluate: Evaluate, limits: Limits, support: tuple[np.ndarray, np.ndarray],
    zmp: np.ndarray, height: np.ndarray, names: tuple[str, ...],
) -> tuple[np.ndarray, BalanceReport]:  # fmt: skip
    """The hip x (n,) [m] whose multibody ZMP stays :data:`BALANCE_MARGIN` inside ``support``
    (lo, hi (n,) [m]), from the one-mass plan's ``hip_x`` and its ZMP ``zmp`` and CoM height,
    within ``limits`` (called ``names``).

    A dynamics filter: each step solves a QP (:class:`~stairs.planning.hip_shift_qp.HipShiftQP`)
    for a C2 shift of the hip under the cart-table model; then the full model is evaluated again
    on the shifted hip, which corrects the model's error (legs that do not move with the hip,
    angular momentum), until the margin holds or the steps run out. The steps evaluate the
    model every :data:`COARSE_S` only, corrected by the difference between the coarse and the
    full evaluation last made (what the coarse samples miss: the ZMP between them); a path that
    meets the margin there is evaluated on every sample before it is accepted. The caller's
    last evaluation is always one on every sample. The caller refuses the plan when
    ``residual`` > 0.
    """
    lo, hi = support
    qp = HipShiftQP(t)
    jumps = _jumps(lo, hi)
    # The model is evaluated on a uniform grid: samples 1 ms apart beside others 10 ms apart
    # would difference a landing foot's velocity kink into a spurious ZMP (measured: -0.6 m).
    grid = _every(t, COARSE_S, np.zeros(0, dtype=int))
    base_rows = _every(t, _ROW_S, jumps)
    x = hip_x.copy()
    full_zmp, full_height = zmp, height
    coarse_zmp, coarse_height = evaluate(x, grid)
    correction = full_zmp - np.interp(t, t[grid], coarse_zmp)
    height_correction = full_height - np.interp(t, t[grid], coarse_height)
    exact, evaluations, iterations, stuck = True, 1, 0, 0
    predicted, predicted_height = full_zmp, full_height
    step: ShiftStep | None = None
    previous = -np.inf
    while True:
        least = float(np.minimum(predicted - lo, hi - predicted).min())
        met = least >= BALANCE_MARGIN
        stuck = stuck + 1 if least < previous + _PROGRESS else 0
        previous = max(previous, least)
        if met or iterations == MAX_ITERATIONS or stuck >= 2:
            if exact:
                break
            full_zmp, full_height = evaluate(x, None)
            correction = full_zmp - np.interp(t, t[grid], coarse_zmp)
            height_correction = full_height - np.interp(t, t[grid], coarse_height)
            predicted, predicted_height, exact = full_zmp, full_height, True
            evaluations += 1
            # The coarse steps stalled on a correction made far from here: with this one, the
            # steps may gain again.
            if not met and iterations < MAX_ITERATIONS and evaluations <= _EVALUATIONS:
                previous, stuck = -np.inf, 0
            continue
        want = BALANCE_MARGIN + _QP_MARGIN
        rows = _rows(base_rows, np.minimum(predicted - lo, hi - predicted), want)
        step = qp.solve(rows, base_rows, (lo + want - predicted, hi - want - predicted), predicted_height, *limits(x))
        iterations += 1
        x = x + step.shift
        coarse_zmp, coarse_height = evaluate(x, grid)
        predicted = np.interp(t, t[grid], coarse_zmp) + correction
        predicted_height = np.interp(t, t[grid], coarse_height) + height_correction
        exact = False
    margin = np.minimum(full_zmp - lo, hi - full_zmp)
    worst = int(np.argmin(margin))
    least = float(margin[worst])
    limit = ""
    if least < BALANCE_MARGIN:
        limit = names[step.limit - 1] if step is not None and step.limit else "support"
    report = BalanceReport(
        iterations, evaluations, least, max(0.0, BALANCE_MARGIN - least), float(np.abs(x - hip_x).max()), worst, limit
    )
    return x, report


def _every(t: np.ndarray, spacing: float, jumps: np.ndarray) -> np.ndarray:
    """Sample indices every ``spacing`` [s], the last, and both sides of each jump."""
    step = max(1, round(spacing / float(t[1] - t[0]))) if t.size > 1 else 1
    return np.unique(np.r_[np.arange(0, t.size, step), t.size - 1, jumps, jumps + 1])


def _jumps(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Samples after which the support jumps (a foot lands or leaves)."""
    return np.flatnonzero((np.abs(np.diff(lo)) > _JUMP) | (np.abs(np.diff(hi)) > _JUMP))


def _rows(base: np.ndarray, margin: np.ndarray, want: float) -> np.ndarray:
    """The QP's rows: ``base``, and every sample where the margin is short and least among its
    neighbours (the worst sample may lie between those of ``base``)."""
    inner = margin[1:-1]
    minima = 1 + np.flatnonzero((inner < want) & (inner <= margin[:-2]) & (inner <= margin[2:]))
    return np.union1d(base, minima)
