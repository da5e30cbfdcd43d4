"""Leg inverse kinematics: one :class:`IKSolver` subclass per solver, chosen by name."""

from ik.analytic_ik import AnalyticIK
from ik.ik_solver import IKSolution, IKSolver
from planning.exceptions import RequestError

SOLVERS: dict[str, type[IKSolver]] = {AnalyticIK.name: AnalyticIK}
"""Solver name -> class. The neural solver of the paper registers here (issue 3)."""


def make_solver(name: str) -> IKSolver:
    """The solver called ``name``; a clear error lists the valid names otherwise."""
    try:
        return SOLVERS[name]()
    except KeyError:
        raise RequestError("ik", f"unknown solver {name!r}; valid choices: {', '.join(sorted(SOLVERS))}") from None


__all__ = ["SOLVERS", "AnalyticIK", "IKSolution", "IKSolver", "make_solver"]
