"""The result document (``stairs plan --json``, and the service's final reply)."""

from __future__ import annotations

from typing import Any

import numpy as np

from stairs.planning.feet import PhaseEvent
from stairs.planning.gait_parameters import FootParameters
from stairs.planning.plan_result import Plan, StrategyPlan
from stairs.planning.request import PlanRequest
from stairs.planning.stairs import TOE_SETBACK
from stairs.planning.swing_fit import SwingShape
from stairs.robot.model import POINTS

__all__ = ["PAPER_TABLE_IV", "encode_document", "result_document"]

PAPER_TABLE_IV = {
    "brachistochrone": {"initial_hip_height": 0.73, "max_abs_joint_acc": 32.0, "max_abs_joint_jerk": 2000.0},
    "circular": {"initial_hip_height": 0.73, "max_abs_joint_acc": 38.0, "max_abs_joint_jerk": 2700.0},
    "virtual_slope": {"initial_hip_height": 0.68, "max_abs_joint_acc": 48.0, "max_abs_joint_jerk": 4700.0},
}
"""The paper's Table IV (approximate values, its stairs unknown): metres, rad/s^2, rad/s^3. Its
"Max z_Ci" row is the initial hip height of the adaptive policy (``initial_hip_height``)."""


def _series(a: np.ndarray) -> np.ndarray:
    # orjson writes C-contiguous arrays straight from their buffer; a column view is not one.
    return np.ascontiguousarray(a)


def _strategy(sp: StrategyPlan, request: PlanRequest) -> dict[str, Any]:
    wanted = request.outputs
    out: dict[str, Any] = {}
    if wanted.format == "json":
        if wanted.joints or wanted.points or wanted.targets or wanted.zmp:
            out["t"] = _series(sp.t)
        if wanted.joints:
            out["joints"] = {f"theta{i + 1}": _series(sp.joints[:, i]) for i in range(9)}
        if wanted.points:
            out["points"] = {name: _series(sp.points[name]) for name in POINTS}
        if wanted.targets:
            out["targets"] = {name: _series(value) for name, value in sp.targets.items()}
        if wanted.zmp:
            out["zmp_x"] = _series(sp.zmp_x)
            out["zmp"] = {"multibody_x": _series(sp.zmp_x_multibody), "plane_z": _series(sp.zmp_plane_z)}
            out["support_x"] = {"min": _series(sp.support[0]), "max": _series(sp.support[1])}
    out["metrics"] = sp.metrics.as_dict()
    if sp.physics is not None:
        physics = sp.physics.as_dict()
        out["limits"] = physics.pop("limits")
        out["physics"] = physics
    if sp.simulation is not None:
        out["simulation"] = sp.simulation.as_dict()
    out["foot_distance"] = {
        f"leg{k + 1}": {"min_distance": d.minimum, "time": float(sp.t[d.index])} for k, d in enumerate(sp.foot_distance)
    }
    out["ik"] = {
        "solver": request.solver,
        "seed": request.ik_seed,
        "max_iterations": int(sp.ik_iterations.max(initial=0)),
        "mean_iterations": float(sp.ik_iterations.mean()) if sp.ik_iterations.size else 0.0,
        "max_residual": float(sp.ik_residual.max(initial=0.0)),
    }
    if wanted.format == "json":
        if wanted.configuration and sp.configuration is not None:
            out["configuration"] = _series(sp.configuration)
        if wanted.ik:
            out["ik"]["iterations"] = {f"leg{k + 1}": _series(sp.ik_iterations[k]) for k in range(2)}
            out["ik"]["residual"] = {f"leg{k + 1}": _series(sp.ik_residual[k]) for k in range(2)}
    out["balance"] = {"mode": request.balance_mode}
    if sp.balance is not None:
        out["balance"].update(
            iterations=sp.balance.iterations,
            evaluations=sp.balance.evaluations,
            margin=sp.balance.margin,
            residual=sp.balance.residual,
            max_hip_shift=sp.balance.shift,
        )
    out["swings"] = [_swing(k + 1, shape) for k, shape in enumerate(sp.swings)]
    out["events"] = _events(sp.events)
    out["hip"] = {
        "rest_height": sp.pose.height,
        "rest_forward": sp.pose.forward,
        "curves": list(sp.curves),
    }
    return out


def _events(events: tuple[PhaseEvent, ...]) -> list[dict[str, Any]]:
    return [{"t": e.time, "leg": e.leg, "phase": e.name} for e in events]


def _swing(step: int, shape: SwingShape) -> dict[str, Any]:
    return {
        "step": step,
        "theta_c0": shape.theta_c0,
        "radius": shape.radius,
        "adapted": list(shape.adapted),
        "clearance": shape.clearance,
        "reference_clearance": shape.reference_clearance,
        "lift": shape.lift,
    }


def result_document(request: PlanRequest, plan: Plan, timing: dict[str, float] | None = None) -> dict[str, Any]:
    """The result as a dict: the normalised request, what was used, the plans; its series are
    numpy arrays (:func:`encode_document` writes it). With ``outputs.format`` ``arrow`` the
    series are left out and ``series`` says where they are (the Arrow result).

    Args:
        timing: stage timings [s] to report; defaults to the plan's own.
    """
    stairs = plan.stairs
    robot = plan.robot.describe()
    robot["name"] = request.robot.name
    return {
        "request": request.model_dump(mode="json"),
        "robot": robot,
        # The foot angles planned: the request's, or the lift-off pitch of its
        # theta_b_alternatives, or the touch-down pitch of its theta_l_alternatives, that planned
        # (the warnings say why).
        "foot": _foot(plan.foot) if plan.foot is not None else request.foot.model_dump(mode="json"),
        "stairs": {
            "rise": stairs.rise,
            "tread": stairs.tread,
            "steps": stairs.steps,
            "toe_setback": TOE_SETBACK,
            "profile": _series(stairs.profile()),
        },
        "plans": {name: _strategy(sp, request) for name, sp in plan.plans.items()},
        "paper_table_iv": {k: PAPER_TABLE_IV[k] for k in plan.plans if k in PAPER_TABLE_IV},
        # The feet as fitted, before any strategy's refit (each strategy's own: plans.<s>.events).
        "events": _events(plan.feet.events),
        "swings": [_swing(k + 1, shape) for k, shape in enumerate(plan.feet.shapes)],
        "timing": dict(timing if timing is not None else plan.timing),
        "warnings": list(plan.warnings),
        "series": {"format": request.outputs.format},
    }


def _foot(foot: FootParameters) -> dict[str, Any]:
    """The foot angles [rad] and heel hold [s] planned, by their request names."""
    return {
        "theta_a": foot.theta_a, "theta_b": foot.theta_b, "theta_c0": foot.theta_c0, "theta_l": foot.theta_l,
        "heel_hold": foot.heel_hold,
    }  # fmt: skip


def encode_document(document: dict[str, Any]) -> bytes:
    """The document as JSON bytes (orjson: numpy arrays from their buffers, no Python float per
    value; NaN and infinities, which JSON has not, as null)."""
    import orjson

    return orjson.dumps(document, option=orjson.OPT_SERIALIZE_NUMPY)
