"""Exceptions of the stair-descent planner. Every one carries the data that explains it, and
pickles with that data (a worker process raises it, the service replica reads it)."""

from __future__ import annotations

from typing import Any

__all__ = [
    "ERROR_CODES",
    "CollisionError",
    "ContactLost",
    "InfeasiblePlan",
    "InvalidParameter",
    "InvalidRobotModel",
    "NoSolutionFound",
    "RequestError",
    "RestPoseInfeasible",
    "RobotCannotFollow",
    "StairsError",
    "TargetOutOfReach",
    "Unbalanced",
]


ERROR_CODES = {
    "not_json": "the request is not JSON (or nested too deeply to read)",
    "schema": "a field is malformed: wrong type, out of its range, unknown choice",
    "infeasible": "well formed, but no plan exists for these stairs, robot and timing",
    "ik": "the chosen IK solver found no acceptable answer for a sample",
    "limits": "well formed, but over the caps of the service replica",
    "overload": "the replica has as many requests in flight as it accepts",
    "shutting_down": "the replica is draining after SIGTERM or SIGINT",
    "unavailable": "no replica gave a final reply",
    "internal": "a bug, or a request whose worker process died twice",
}
"""Every error code the planner, the CLI and the service report, and what it means."""


def _rebuild(cls: type[StairsError], args: tuple[Any, ...], state: dict[str, Any]) -> StairsError:
    error = cls.__new__(cls)
    Exception.__init__(error, *args)
    error.__dict__.update(state)
    return error


class StairsError(Exception):
    """Base class of every error the planner raises on purpose.

    Attributes:
        code: machine-readable kind of error ("schema", "infeasible", ...).
        field: dotted path of the request field at fault, or None.
        reason: human-readable explanation.
    """

    code = "error"

    def __init__(self, field: str | None, reason: str) -> None:
        self.field = field
        self.reason = reason
        super().__init__(f"{field}: {reason}" if field else reason)

    def extend(self, note: str) -> None:
        """Append ``note`` to the reason and the message (what else was tried, say); the
        type, code, field and data stay."""
        self.reason = f"{self.reason}; {note}"
        self.args = (f"{self.field}: {self.reason}" if self.field else self.reason, *self.args[1:])

    def __reduce__(self) -> tuple[Any, ...]:
        # Exception pickles as cls(*args), which subclasses with their own signatures refuse:
        # rebuild from the message and every attribute instead.
        return (_rebuild, (type(self), self.args, dict(self.__dict__)))


class RequestError(StairsError):
    """A request field is malformed: wrong type, out of range, unknown choice."""

    code = "schema"


class InvalidParameter(StairsError):
    """A model parameter is out of its range; ``field`` names it as its own object does (``l1``),
    and the request layer maps it to the request's path (``robot.links.l1``).

    Attributes:
        parameter: the parameter's name. value: the value refused.
    """

    code = "schema"

    def __init__(self, parameter: str, value: float, reason: str) -> None:
        self.parameter = parameter
        self.value = value
        super().__init__(parameter, reason)


class InvalidRobotModel(StairsError):
    """A robot description (a URDF, its legs) cannot make a biped the planner plans for;
    ``field`` names the part as the robot's own description does (``urdf``, ``legs.0.knee``),
    and the request layer maps it under ``robot.``.

    Attributes:
        part: that part. choices: the valid names where the part names one (joints, frames).
    """

    code = "schema"

    def __init__(self, part: str, reason: str, choices: tuple[str, ...] = ()) -> None:
        self.part = part
        self.choices = choices
        if choices:
            shown = ", ".join(choices[:40]) + (f", ... ({len(choices)} in all)" if len(choices) > 40 else "")
            reason = f"{reason}; valid choices: {shown}"
        super().__init__(part, reason)


class InfeasiblePlan(StairsError):
    """The request is well formed, but no plan exists for it (stairs, robot, timing).

    Attributes:
        explanation: why no plan can exist, where a proof beyond the failure itself was found
            (:meth:`explain`; the weight transfer's bound, say), or None; part of the reason too.
    """

    code = "infeasible"
    explanation: str | None = None

    def explain(self, note: str) -> None:
        """Append ``note``, a reason no plan can exist, to the reason, and keep it as the
        :attr:`explanation` (a refused alternative is quoted by its first clause and this)."""
        self.explanation = note
        self.extend(note)


class Unbalanced(InfeasiblePlan):
    """No hip path found keeps the full model's ZMP inside the feet with the margin asked.

    Attributes:
        strategy: the hip strategy.
        iterations: balance steps taken.
        margin: the least margin reached, in [m] (negative: outside the support).
        required: the margin asked, in [m].
        index: the sample where the margin is least. time: its time, in [s].
        limit: the constraint that stops it there: ``"support"`` (the support polygon is too
            narrow for the margin), ``"leg 1 reach"`` / ``"leg 2 reach"`` (that leg cannot
            stretch to carry the hip further), ``"leg k ankle dorsiflexion"`` / ``"leg k ankle
            plantar flexion"`` (that ankle is at its limit), or the QP solver's failure.
        passed: True where the margin is met but only on a path that passes ``limit``.
    """

    def __init__(
        self, strategy: str, iterations: int, margin: float, required: float, index: int, time: float,
        limit: str = "support", passed: bool = False,
    ) -> None:  # fmt: skip
        self.strategy = strategy
        self.limit = limit
        self.iterations = iterations
        self.margin = margin
        self.required = required
        self.index = index
        self.time = time
        self.passed = passed
        where = f"t = {time:.4f} s (sample {index})"
        if passed:
            what = f"the multibody ZMP meets the margin only on a path that passes {limit} at {where}"
        else:
            what = (
                f"the multibody ZMP stays at best {margin * 1e3:.1f} mm inside the support polygon (required "
                f"{required * 1e3:.1f} mm); least at {where}, held back by {limit}"
            )
        super().__init__(
            "balance",
            f'{strategy}: {what} after {iterations} balance steps; use "balance": "lipm" for the one-mass plan, '
            "or other stairs or timing",
        )


class RestPoseInfeasible(InfeasiblePlan):
    """No hip rest pose between steps that the stance leg can hold and the landing leg reach
    from (:func:`~stairs.planning.rest_pose.rest_pose`): the optimiser's proof.

    Attributes:
        rise, tread: the stairs, in [m].
        status: the NLP solver's (IPOPT's) return status.
        values: each constraint's value at the pose that violates them least (units in its name).
        bounds: each constraint's (lower, upper) bounds.
    """

    def __init__(
        self, rise: float, tread: float, status: str, values: dict[str, float], bounds: dict[str, tuple[float, float]]
    ) -> None:
        self.rise = rise
        self.tread = tread
        self.status = status
        self.values = values
        self.bounds = bounds
        broken = [
            f"{name} {value:.4g} outside [{bounds[name][0]:.4g}, {bounds[name][1]:.4g}]"
            for name, value in values.items()
            if not bounds[name][0] - 1e-6 <= value <= bounds[name][1] + 1e-6
        ]
        super().__init__(
            "stairs.rise",
            f"{rise:.4f} m x {tread:.4f} m: no hip rest pose keeps the stance ankle within its limits and lets the "
            f"landing leg reach the next tread (IPOPT: {status}; the pose nearest to it breaks {'; '.join(broken)})",
        )


class TargetOutOfReach(InfeasiblePlan):
    """An ankle target lies outside the leg's reach.

    Attributes:
        leg: 1 or 2.
        index: first sample index out of reach.
        time: time of that sample, in [s] (None when unknown to the solver).
        distance: hip to target distance there, in [m].
        reach: the leg's reach, in [m].
        shortest: the closest the ankle comes to the hip with the knee fully bent, in [m].
    """

    def __init__(
        self, leg: int, index: int, distance: float, reach: float, time: float | None = None, shortest: float = 0.0
    ) -> None:
        self.leg = leg
        self.index = index
        self.distance = distance
        self.reach = reach
        self.time = time
        self.shortest = shortest
        when = f"t = {time:.4f} s" if time is not None else f"sample {index}"
        if distance != distance or distance in (float("inf"), float("-inf")):  # NaN or inf
            super().__init__("stairs", f"leg {leg} has a non-finite ankle target at {when}")
            return
        why = (
            f"{distance:.4f} m < {shortest:.4f} m, the closest a fully bent knee brings it"
            if distance < shortest
            else f"{distance:.4f} m > reach {reach:.4f} m"
        )
        super().__init__("stairs", f"leg {leg} cannot reach its ankle target at {when}: hip to ankle {why}")


class CollisionError(InfeasiblePlan):
    """A swing foot would penetrate the stairs.

    Attributes:
        leg: 1 or 2.
        time: the instant of deepest penetration, in [s].
        clearance: signed distance there (negative), in [m].
    """

    def __init__(self, leg: int, time: float, clearance: float, field: str = "stairs") -> None:
        self.leg = leg
        self.time = time
        self.clearance = clearance
        super().__init__(
            field,
            f"the foot of leg {leg} penetrates the stairs by {-clearance:.4f} m at t = {time:.4f} s; "
            "no collision-free swing exists for these stairs and foot parameters",
        )


class NoSolutionFound(InfeasiblePlan):
    """An inverse-kinematics solver found no acceptable joint angles for a sample.

    Attributes:
        solver: name of the solver.
        leg: 1 or 2.
        index: the first failing sample.
        time: time of that sample, in [s] (None when unknown to the solver).
        problem: what was wrong with the solver's answer there.
    """

    code = "ik"
    at = "ik"  # the request field to blame

    def __init__(self, solver: str, leg: int, index: int, problem: str, time: float | None = None) -> None:
        self.solver = solver
        self.leg = leg
        self.index = index
        self.problem = problem
        self.time = time
        when = f"t = {time:.4f} s" if time is not None else f"sample {index}"
        super().__init__(self.at, f"solver {solver!r} failed for leg {leg} at {when}: {problem}")


class RobotCannotFollow(NoSolutionFound):
    """A real robot's legs cannot follow the planned feet within their joint limits: the robot
    is the problem, not the IK solver chosen by ``ik``."""

    code = "infeasible"
    at = "robot.name"


class ContactLost(InfeasiblePlan):
    """The feet would have to pull on the stairs, or slide: the contact force the motion needs
    (the full model's, from RNEA) carries too little of the robot's weight, or leans past the
    friction cone.

    Attributes:
        strategy: the hip strategy.
        constraint: ``"normal load"`` (the vertical force over the weight, at least ``bound``),
            ``"friction"`` (the horizontal force over the vertical one, at most ``bound``) or
            ``"contact wrench cone"`` (how far inside the cone of the feet's contacts' friction
            cones the wrench is, relative to its size, at least ``bound`` = 0).
        value: its value at the worst sample (the load [1], the ratio [1], or the cone's slack
            [1]: the wrench's component along the violated face's inward normal over its size,
            moments about the contacts' centre).
        bound: what it must meet.
        index: that sample. time: its time, in [s].
        what: the clause that says so (the reason's, between the strategy and the advice).
    """

    def __init__(self, strategy: str, constraint: str, value: float, bound: float, index: int, time: float) -> None:
        self.strategy = strategy
        self.constraint = constraint
        self.value = value
        self.bound = bound
        self.index = index
        self.time = time
        if constraint == "normal load":
            what = (
                f"the feet carry {value:.3f} of the robot's weight at t = {time:.4f} s (sample {index}), at least "
                f"{bound:g} required: the hip drops too fast for the stairs to hold it up (a negative load pulls)"
            )
        elif constraint == "friction":
            what = (
                f"the contact force leans {value:.3f} (horizontal over vertical) at t = {time:.4f} s (sample {index}), "
                f"at most {bound:g} (the friction assumed): the feet would slide"
            )
        else:
            what = (
                f"no forces at the two feet's contacts, each inside its friction cone, sum to the contact wrench at "
                f"t = {time:.4f} s (sample {index}): it lies {-value:.4f} of its size outside their cone (moments "
                "about the contacts' centre), the soles on their treads cannot hold it"
            )
        self.what = what
        super().__init__(
            "balance", f"{strategy}: {what}; slower timing (timing.t_lower, timing.t_stop) or other stairs"
        )
