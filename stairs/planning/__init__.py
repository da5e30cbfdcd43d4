"""Stair-descent planning for a planar toe-foot biped (Bhardwaj et al., RoAI 2020).

The planner itself is :func:`planning.planner.plan`; requests are
:class:`planning.request.PlanRequest`. This package root only holds the exceptions, so that
the low-level packages (``robot``, ``ik``) can raise them without import cycles.
"""

from stairs.exceptions import (
    CollisionError,
    InfeasiblePlan,
    RequestError,
    StairsError,
    TargetOutOfReach,
)

__all__ = [
    "CollisionError",
    "InfeasiblePlan",
    "RequestError",
    "StairsError",
    "TargetOutOfReach",
]
