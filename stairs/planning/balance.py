"""Balance for the full body: move the hip so that the multibody ZMP stays inside the feet."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from stairs.exceptions import NoSolutionFound, TargetOutOfReach
from stairs.planning.hip_shift_qp import HipShiftQP, ShiftStep

__all__ = [
    "BALANCED_MODES",
    "BALANCE_MARGIN",
    "BALANCE_MODES",
    "COARSE_S",
    "MAX_ITERATIONS",
    "BalanceReport",
    "balance_hip",
]

BALANCE_MODES = ("lipm", "multibody", "multibody_3d")
"""``lipm``: the paper's one-mass plan as it is; ``multibody``: its hip x corrected until the
full model's ZMP is :data:`BALANCE_MARGIN` inside the support polygon at every sample;
``multibody_3d``: for a 3-D robot, the hip moved in x and sideways until that holds in the
soles' own 3-D support polygon, with the 3-D checks as constraints (a planar robot: as
``multibody``)."""

BALANCED_MODES = ("multibody", "multibody_3d")
"""The modes that balance the full model (or refuse)."""

BALANCE_MARGIN = 0.01
"""Least distance [m] of the multibody ZMP inside the support polygon that ``multibody`` asks."""

COARSE_S = 0.01
"""[s] between the samples the full model is evaluated on while the balance iterates; every
sample is evaluated to accept a path."""

MAX_ITERATIONS = 12
_QP_MARGIN = 0.0015  # [m] asked beyond BALANCE_MARGIN of each linearised step
_JUMP = 0.005  # [m] between neighbouring samples: the support changed (a foot landed or left)
_ROW_S = 0.02  # [s] between the QP's rows (besides the support's jumps and the worst samples)
_EVALUATIONS = 2  # the balance's own full evaluations that, short of the margin, let the steps go on
_LIMIT_TOLERANCE = 1e-6  # [m] or [rad] a limit may be passed by on the accepted path (round-off)
_PROGRESS = 0.0005  # [m]: two steps running that gain less margin than this end the iteration
# A step that moves the hip less than _STILL [m] while its QP falls _FAR [m] short has found
# the closest path the limits leave (steps of a millimetre cannot gain centimetres): it ends
# the iteration, without the fresh starts a full evaluation gives (TALOS: 12 steps to 8).
_STILL = 0.001
_FAR = 0.005
_BACKTRACK = (1.0, 0.5, 0.25, 0.125)  # fractions of a QP step tried until the legs follow one


@dataclass(frozen=True)
class BalanceReport:
    """How the multibody balance went.

    Attributes:
        iterations: QP steps taken (0: the plan was balanced as it was).
        evaluations: full-model evaluations on every sample (the plan's own counted where the
            caller made it: a real robot's plan saves it, 0.24 s on TALOS at 1 kHz).
        margin: least distance [m] of the multibody ZMP inside the support at the end.
        residual: how far [m] the margin falls short of :data:`BALANCE_MARGIN` (0: met; inf:
            the margin is met but the path passes one of the limits, named in ``limit``).
        shift: largest change of the hip x [m] from the one-mass plan.
        index: the sample of the least margin (or of the limit passed). limit: what stops the
            margin there when it is short: ``"support"`` (the polygon is too narrow for it), or the name of the limit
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
    zmp: np.ndarray | None, height: np.ndarray | None, names: tuple[str, ...], pinned: bool = False,
) -> tuple[np.ndarray, BalanceReport]:  # fmt: skip
    """The hip x (n,) [m] whose multibody ZMP stays :data:`BALANCE_MARGIN` inside ``support``
    (lo, hi (n,) [m]), from the one-mass plan's ``hip_x`` and its ZMP ``zmp`` and CoM height
    (None, None: not evaluated on every sample yet; the steps then start from the coarse
    samples), within ``limits`` (called ``names``).

    A dynamics filter: each step solves a QP (:class:`~stairs.planning.hip_shift_qp.HipShiftQP`)
    for a C2 shift of the hip under the cart-table model; then the full model is evaluated again
    on the shifted hip, which corrects the model's error (legs that do not move with the hip,
    angular momentum), until the margin holds or the steps run out. The steps evaluate the
    model every :data:`COARSE_S` only, corrected by the difference between the coarse and the
    full evaluation last made, if any (what the coarse samples miss: the ZMP between them); with
    ``pinned`` the shift is also zero at both ends (the path starts and ends where it was). A path that
    meets the margin there is evaluated on every sample before it is accepted. The caller's
    last evaluation is always one on every sample. The caller refuses the plan when
    ``residual`` > 0.
    """
    lo, hi = support
    if t.size < 4:  # too short for a spline or a difference: only the plan as it is
        if zmp is None:
            zmp, height = evaluate(hip_x, None)
        least = float(np.min(np.minimum(zmp - lo, hi - zmp), initial=np.inf))
        short = BALANCE_MARGIN - least if np.isfinite(least) else np.inf
        worst = int(np.argmin(np.minimum(zmp - lo, hi - zmp))) if t.size else 0
        return hip_x.copy(), BalanceReport(0, 1, least, max(0.0, short), 0.0, worst, "support" if short > 0 else "")
    qp = HipShiftQP(t, pinned)
    jumps = _jumps(lo, hi)
    # The model is evaluated on a uniform grid: samples 1 ms apart beside others 10 ms apart
    # would difference a landing foot's velocity kink into a spurious ZMP (measured: -0.6 m).
    grid = _every(t, COARSE_S, np.zeros(0, dtype=int))
    base_rows = _every(t, _ROW_S, jumps)
    # What the one-mass plan already asks of each limit (its legs at their reach: a room of
    # -1e-4 m by construction): the balance may use none beyond that, anywhere.
    allowance = np.minimum(limits(hip_x)[1], 0.0)
    x = hip_x.copy()
    full_zmp, full_height = zmp, height
    coarse_zmp, coarse_height = evaluate(x, grid)
    if full_zmp is None or full_height is None:
        # No correction yet: the first full evaluation, of the first path that meets the margin
        # on the coarse samples, makes one.
        correction, height_correction = np.zeros(t.size), np.zeros(t.size)
        predicted = np.interp(t, t[grid], coarse_zmp)
        predicted_height = np.interp(t, t[grid], coarse_height)
        exact, evaluations = False, 0
    else:
        correction = full_zmp - np.interp(t, t[grid], coarse_zmp)
        height_correction = full_height - np.interp(t, t[grid], coarse_height)
        predicted, predicted_height = full_zmp, full_height
        exact, evaluations = True, 1
    own, iterations, stuck = 0, 0, 0
    step: ShiftStep | None = None
    previous = -np.inf
    followed = x  # the last path evaluated on every sample
    blocked = False  # the legs cannot follow even a short step (or the QP failed): the iteration ends
    refused: TargetOutOfReach | NoSolutionFound | None = None  # the IK's word when it stopped the iteration
    while True:
        least = float(np.minimum(predicted - lo, hi - predicted).min())
        met = least >= BALANCE_MARGIN
        stuck = stuck + 1 if least < previous + _PROGRESS else 0
        previous = max(previous, least)
        still = step is not None and step.short > _FAR and float(np.abs(step.shift).max()) < _STILL
        if met or iterations == MAX_ITERATIONS or stuck >= 2 or still or blocked:
            if exact:
                break
            try:
                full_zmp, full_height = evaluate(x, None)
            except (TargetOutOfReach, NoSolutionFound) as err:
                if full_zmp is None and x is followed:
                    raise  # the plan's own path, on every sample: its legs cannot follow it
                # Between the coarse samples the legs cannot follow it: the last path that
                # they follow on every sample is the answer (the plan's own, evaluated on
                # every sample now if it was not: where its legs cannot follow it either,
                # that is the refusal).
                x, exact, refused = followed, True, err
                if full_zmp is None:
                    full_zmp, full_height = evaluate(x, None)
                    evaluations += 1
                break
            followed = x
            correction = full_zmp - np.interp(t, t[grid], coarse_zmp)
            height_correction = full_height - np.interp(t, t[grid], coarse_height)
            predicted, predicted_height, exact = full_zmp, full_height, True
            evaluations, own = evaluations + 1, own + 1
            # Short on every sample although the coarse steps met it or stalled: with this
            # correction the steps may gain again.
            short = float(np.minimum(full_zmp - lo, hi - full_zmp).min()) < BALANCE_MARGIN
            if short and not still and iterations < MAX_ITERATIONS and own <= _EVALUATIONS:
                previous, stuck = -np.inf, 0
            continue
        want = BALANCE_MARGIN + _QP_MARGIN
        rows = _rows(base_rows, np.minimum(predicted - lo, hi - predicted), want)
        slope, room = limits(x)
        step = qp.solve(rows, base_rows, (lo + want - predicted, hi - want - predicted), predicted_height, slope,
                        room - allowance)  # fmt: skip
        if not np.isfinite(step.short):  # the solver failed: its zero step is not evaluated
            blocked = True
            continue
        # A step the legs cannot follow (the rows are linearised: a leg at its reach, a knee
        # at its limit) is shortened, as a line search would.
        for scale in _BACKTRACK:
            try:
                coarse_zmp, coarse_height = evaluate(x + scale * step.shift, grid)
            except (TargetOutOfReach, NoSolutionFound) as err:
                refused = err
                continue
            x, refused, iterations = x + scale * step.shift, None, iterations + 1
            break
        else:
            blocked = True  # no step taken
            continue
        predicted = np.interp(t, t[grid], coarse_zmp) + correction
        predicted_height = np.interp(t, t[grid], coarse_height) + height_correction
        exact = False
    margin = np.minimum(full_zmp - lo, hi - full_zmp)
    worst = int(np.argmin(margin))
    least = float(margin[worst]) if np.all(np.isfinite(margin)) else -np.inf
    limit = ""
    # The limits hold on every sample of the accepted path, not only where the QP had rows
    # (they are linearised there): a path that breaks one is refused, naming it.
    room = limits(x)[1] - allowance
    broken = room.min(axis=1)
    if least < BALANCE_MARGIN:
        limit = names[step.limit - 1] if step is not None and step.limit else "support"
        if step is not None and not np.isfinite(step.short):
            limit = f"the QP solver ({step.status})"
        elif refused is not None:
            limit = _refusal(refused)
    residual = BALANCE_MARGIN - least if np.isfinite(least) else np.inf
    if least >= BALANCE_MARGIN and float(broken.min()) < -_LIMIT_TOLERANCE:
        family = int(np.argmin(broken))
        worst = int(np.argmin(room[family]))
        residual, limit = np.inf, names[family]
    report = BalanceReport(
        iterations, evaluations, least, max(0.0, residual), float(np.abs(x - hip_x).max()), worst, limit
    )
    return x, report


def _refusal(err: TargetOutOfReach | NoSolutionFound) -> str:
    """The limit the IK met, named as the report names limits."""
    if isinstance(err, TargetOutOfReach):
        return f"leg {err.leg} reach (the IK)"
    return f"leg {err.leg} joint limits (the {err.solver} IK)"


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
