"""Leg inverse kinematics: one :class:`IKSolver` subclass per solver, chosen by name.

The neural solvers import torch, so they are built lazily: ``import ik`` stays light for the
closed form.
"""

from collections.abc import Callable

from stairs.ik.analytic_ik import AnalyticIK
from stairs.ik.ik_solver import IKSolution, IKSolver


def _analytic(seed: int) -> IKSolver:
    return AnalyticIK()


def _batched(seed: int) -> IKSolver:
    from stairs.ik.batched_ik import BatchedIK

    return BatchedIK(seed)


def _paper(seed: int) -> IKSolver:
    from stairs.ik.paper_ik import PaperIK

    return PaperIK(seed)


def _amortised(seed: int) -> IKSolver:
    from stairs.ik.amortised_ik import AmortisedIK

    return AmortisedIK(seed)


SOLVERS: dict[str, Callable[[int], IKSolver]] = {
    "analytic": _analytic,
    "neural": _batched,
    "neural-amortised": _amortised,
    "neural-paper": _paper,
}
"""Solver name -> factory taking the seed: ``analytic`` (closed form), ``neural`` (the paper's
per-instant networks, batched), ``neural-paper`` (the same, one instant after another, as
published), ``neural-amortised`` (one network per leg plus Gauss-Newton)."""


def unknown_solver(name: str) -> str:
    """Why ``name`` is no solver: the words every layer that validates one says it in."""
    return f"unknown solver {name!r}; valid choices: {', '.join(sorted(SOLVERS))}"


def make_solver(name: str, seed: int = 0) -> IKSolver:
    """The solver called ``name``, seeded with ``seed``; ValueError (:func:`unknown_solver`'s
    words) for a name that is none: the request and the planner's configuration check it first,
    naming their field."""
    try:
        factory = SOLVERS[name]
    except KeyError:
        raise ValueError(unknown_solver(name)) from None
    return factory(seed)


__all__ = ["SOLVERS", "AnalyticIK", "IKSolution", "IKSolver", "make_solver", "unknown_solver"]
