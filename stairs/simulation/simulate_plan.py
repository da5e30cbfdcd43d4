"""Every strategy of a plan played in MuJoCo, its report attached: what ``outputs.simulation`` asks."""

from __future__ import annotations

from dataclasses import replace

from stairs.planning.plan_result import Plan
from stairs.simulation.simulator import Simulator

__all__ = ["simulate_plan"]


def simulate_plan(plan: Plan, simulator: Simulator | None = None) -> Plan:
    """``plan`` with each strategy's ``simulation`` (:class:`SimulationReport`) filled in."""
    simulator = simulator or Simulator()
    plans = {name: replace(sp, simulation=simulator.run(plan, name)) for name, sp in plan.plans.items()}
    return replace(plan, plans=plans)
