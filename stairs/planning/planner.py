"""The stair-descent planner: what every strategy shares, then each strategy in stages
(:mod:`stairs.planning.strategy_planner`)."""

from __future__ import annotations

import math
import time
from dataclasses import replace

from stairs.exceptions import InfeasiblePlan
from stairs.ik import make_solver
from stairs.planning.adaptive_height import adaptive_pose
from stairs.planning.feet import FeetTrajectory
from stairs.planning.gait import step_sequence
from stairs.planning.gait_parameters import FootParameters
from stairs.planning.plan_result import Plan
from stairs.planning.planner_config import LIMITS, PlannerConfig
from stairs.planning.planning_context import PlanningContext
from stairs.planning.rest_pose import rest_pose
from stairs.planning.stage_clock import StageClock
from stairs.planning.strategy_planner import plan_strategy
from stairs.planning.swing_fit import swing_notes
from stairs.planning.time_grid import sample_times

# The configuration is re-exported: callers plan with it.
__all__ = ["LIMITS", "PlannerConfig", "plan", "planning_context"]


def plan(config: PlannerConfig, retry_budget_s: float = math.inf) -> Plan:
    """Plan the descent of ``config`` with every requested hip strategy; where it is refused,
    again at each lift-off pitch of ``config.theta_b_alternatives`` in turn, then at each
    touch-down pitch of ``config.theta_l_alternatives``, the first that plans answered (its
    pitch in the plan's ``foot``, the refusal in its warnings, the refused plans' time in its
    timing as ``refused_lift_off`` or ``refused_landing``).

    Args:
        retry_budget_s: how long [s] the refused plans may have taken for one more alternative
            to be tried (the service's time limit less its estimate of one plan).

    Raises:
        RequestError: a field is malformed (raised when ``config`` is built).
        InfeasiblePlan: the stairs cannot be descended as asked; the message says why (the
            refusal as asked, naming the alternatives refused, or not tried).
    """
    start = time.perf_counter()
    try:
        return _plan(config)
    except InfeasiblePlan as refusal:
        candidates = [("theta_b", p) for p in config.theta_b_alternatives]
        candidates += [("theta_l", p) for p in config.theta_l_alternatives]
        if not candidates:
            raise
        tried: dict[str, list[str]] = {}
        for k, (name, pitch) in enumerate(candidates):
            spent = time.perf_counter() - start
            if spent > retry_budget_s:
                for left in dict.fromkeys(n for n, _ in candidates[k:]):
                    rest = ", ".join(f"{p:.4g}" for n, p in candidates[k:] if n == left)
                    note = f"{rest} rad not tried (the refusals took {spent:.1f} s of {retry_budget_s:.1f} s)"
                    tried.setdefault(left, []).append(note)
                break
            foot = config.foot.with_pitch(name, pitch)
            other = replace(config, foot=foot, theta_b_alternatives=(), theta_l_alternatives=())
            try:
                result = _plan(other)
            except InfeasiblePlan as err:
                # Its reason's first clause: what stopped it (the rest say what else was tried),
                # and why nothing could have passed, where that was proved.
                first = err.reason.split("; ")[0] + (f"; {err.explanation}" if err.explanation else "")
                tried.setdefault(name, []).append(f"{pitch:.4g} rad refused ({err.code} on {err.field}: {first})")
                continue
            before = "".join(f" (at foot.{n}_alternatives: {', '.join(v)})" for n, v in tried.items())
            result.warnings.insert(
                0,
                f"foot.{name}: planned at {pitch:.4g} rad of foot.{name}_alternatives{before}; at "
                f"{_asked(config.foot, name)}: {refusal}",
            )
            # Every refused plan's time, the lift-off alternatives' too where a landing one planned.
            result.timing["refused_lift_off" if name == "theta_b" else "refused_landing"] = spent
            return result
        refusal.extend("; ".join(f"at foot.{name}_alternatives: {', '.join(notes)}" for name, notes in tried.items()))
        raise


def _asked(foot: FootParameters, name: str) -> str:
    """The pitch the request asked for, as the warnings name it."""
    if name == "theta_l" and foot.theta_l is None:
        return f"its lift-off pitch ({foot.theta_b:.4g} rad)"  # a foot without theta_l lands as it lifted off
    return f"{getattr(foot, name):.4g} rad"


def _plan(config: PlannerConfig) -> Plan:
    """Plan the descent of ``config`` with every requested hip strategy, as configured."""
    ctx = planning_context(config)
    plans = {name: plan_strategy(name, ctx) for name in config.strategies}
    return Plan(ctx.robot, ctx.stairs, ctx.feet, plans, ctx.clock.stages, ctx.warnings, config.foot)


def planning_context(config: PlannerConfig) -> PlanningContext:
    """What every strategy of ``config`` shares: the times, the feet, the rest pose, the IK
    solver (each stage's time on the context's clock)."""
    clock = StageClock()
    robot = config.robot
    model = robot.planar
    legs = (robot.parameters.leg(1), robot.parameters.leg(2))
    stairs = config.stairs()
    steps = step_sequence(config.steps)
    dt = 1.0 / config.rate_hz
    t = sample_times(config.steps, config.timing, config.rate_hz)
    clock.lap("setup")
    initial_pose = rest_pose(
        adaptive_pose(stairs, legs, config.foot, config.timing), stairs, legs, config.foot, config.timing,
        robot.joint_geometry, over_foot=config.rest_over_foot,
    )  # fmt: skip
    clock.lap("curves")
    feet = FeetTrajectory.plan(t, steps, stairs, legs, config.foot, config.timing)
    clock.lap("sampling")
    solver = make_solver(config.ik or config.robot.default_ik, config.ik_seed)
    clock.lap("ik")  # building a neural solver imports torch: count it as IK time
    warnings = robot.notes(config.foot.theta_b, config.foot.theta_l, config.foot.heel_hold) + swing_notes(
        feet.shapes, steps
    )
    clock.lap("setup")
    return PlanningContext(
        config, model, legs, stairs, steps, t, dt, feet, initial_pose, solver, robot, warnings, clock
    )  # fmt: skip
