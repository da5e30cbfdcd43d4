"""The 3-D checks of a plan, one per file: each takes its :class:`PlanDynamics` and returns a
:class:`Verdict` (``passed``, the worst value, where and when)."""

from __future__ import annotations

from collections.abc import Callable

from stairs.simulation.checks.contact_wrench import contact_wrench
from stairs.simulation.checks.joint_speeds import joint_speeds
from stairs.simulation.checks.joint_torques import joint_torques
from stairs.simulation.checks.support_margin import support_margin
from stairs.simulation.checks.toe_contact import toe_contact
from stairs.simulation.checks.verdict import Verdict
from stairs.simulation.plan_dynamics import PlanDynamics

__all__ = ["CHECKS", "CONSTRAINTS", "Verdict"]

CHECKS: tuple[Callable[[PlanDynamics], Verdict], ...] = (
    contact_wrench, support_margin, joint_torques, joint_speeds, toe_contact,
)  # fmt: skip
"""Every 3-D check, in the order the warnings name them."""

CONSTRAINTS = frozenset({"contact wrench", "support margin", "joint torques", "joint speeds"})
"""The checks a ``multibody`` plan must pass (it is refused otherwise); the others warn. The
toe contact warns only: the planar toe a rigid foot pivots about is its geometry's bounding
box's (a rounded toe rolls, and no fixed pivot keeps it on the tread)."""
