"""A plan played in MuJoCo: does the robot reach the bottom standing, and where does it part from the plan?"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from stairs.planning.contact_forces import FRICTION
from stairs.planning.plan_result import Plan
from stairs.simulation.mujoco_model import CONTACT_TIME, TIMESTEP, SimModel
from stairs.simulation.pd_gains import DAMPING_TIME, FULL_EFFORT_ERROR
from stairs.simulation.plan_dynamics import PlanDynamics
from stairs.simulation.simulation_report import SimulationReport
from stairs.simulation.tracking_controller import TrackingController

__all__ = ["FALL_DROP", "FALL_TILT", "RECORD_RATE_HZ", "Simulator"]

FALL_TILT = 0.5236
"""[rad] (30 degrees) a root tilted this far from its planned orientation has fallen (mc_rtc's
walking CI fails a simulated walk there)."""

FALL_DROP = 0.25
"""[m] a root this far below its planned height has fallen (or folded)."""

RECORD_RATE_HZ = 100.0
"""[Hz] the simulated motion is kept at (for the report's series and the recording)."""

_SERIES = ("t", "qpos", "root", "root_ref", "tilt", "feet", "force")


@dataclass(frozen=True)
class Simulator:
    """Plays a plan's strategies in MuJoCo (:class:`SimModel`, :class:`TrackingController`).

    Attributes:
        planar: a real robot's root in x, z and pitch only (the paper robot's always is).
        feed_forward: add the plan's inverse dynamics to the PD (off: PD alone).
        box_feet: a mesh foot as its bounding box (the sole the planner draws) instead of its
            collision mesh.
    """

    planar: bool = False
    feed_forward: bool = True
    box_feet: bool = False

    def describe(self) -> dict[str, Any]:
        """The simulator's settings, as the report writes them (SI units)."""
        return {
            "timestep": TIMESTEP, "contact_time": CONTACT_TIME, "friction": FRICTION,
            "root": "x, z and pitch" if self.planar else "free (x, z and pitch for the paper robot)",
            "feet": "bounding boxes" if self.box_feet else "collision geometry (meshes by their lower vertices)",
            "controller": "joint PD " + ("plus the plan's inverse dynamics" if self.feed_forward else "alone"),
            "kp": f"effortLimit / {FULL_EFFORT_ERROR} rad", "kd": f"kp * {DAMPING_TIME} s",
        }  # fmt: skip

    def run(self, plan: Plan, strategy: str) -> SimulationReport:
        """Simulate ``strategy``'s plan from its first sample to its last, or to a fall."""
        import mujoco

        sp = plan.plans[strategy]
        q, t, robot = sp.configuration, sp.t, plan.robot
        if q is None:
            raise ValueError(f"{strategy} has no configuration to play")
        planar = self.planar or robot.full_model.joints[1].shortname() != "JointModelFreeFlyer"
        sim = SimModel.build(robot, plan.stairs, planar, q[0], self.box_feet)
        dynamics = PlanDynamics.of(robot, q, t, plan.feet.contact, plan.stairs, FRICTION)
        controller = TrackingController.build(sim, robot, q, t, dynamics, self.feed_forward)
        model = sim.model
        data, ref = mujoco.MjData(model), mujoco.MjData(model)
        data.qpos[:], data.qvel[:] = controller.qpos[0], controller.qvel[0]
        mujoco.mj_forward(model, data)
        every = max(1, round(1.0 / (RECORD_RATE_HZ * model.opt.timestep)))
        steps = math.ceil((t[-1] - t[0]) / model.opt.timestep - 1e-9)  # to the plan's last instant at least
        records: dict[str, list[Any]] = {k: [] for k in _SERIES}
        saturated, fall_time, step = 0, None, 0
        qpos_of, dof_of = list(sim.qpos_of), list(sim.dof_of)
        for step in range(steps + 1):
            time = t[0] + step * model.opt.timestep
            if step % every == 0 or step == steps:
                ref.qpos[:] = controller.qpos[_nearest(t, time)]
                mujoco.mj_kinematics(model, ref)
                tilt = _tilt(data.xmat[sim.root_body], ref.xmat[sim.root_body])
                row = (time, data.qpos.copy(), data.xpos[sim.root_body].copy(), ref.xpos[sim.root_body].copy(), tilt,
                       [data.xpos[leg[0]].copy() for leg in sim.feet], _foot_forces(model, data, sim))  # fmt: skip
                for key, value in zip(_SERIES, row, strict=True):
                    records[key].append(value)
                if tilt > FALL_TILT or data.xpos[sim.root_body][2] < ref.xpos[sim.root_body][2] - FALL_DROP:
                    fall_time = float(time)
                    break
            if step == steps:
                break
            data.ctrl[:] = controller.command(time)
            asked = controller.torque(time, data.qpos[qpos_of], data.qvel[dof_of])
            saturated += bool((np.abs(asked) > controller.effort).any())
            mujoco.mj_step(model, data)
        series = {k: np.asarray(v) for k, v in records.items()}
        configurations = tuple(sim.configuration(robot, x) for x in series["qpos"])
        return SimulationReport.of(
            strategy, series, fall_time, saturated / max(1, step), plan.feet.contact, t, dynamics, planar,
            configurations,
        )  # fmt: skip


def _nearest(t: np.ndarray, time: float) -> int:
    """The index of the sample of ``t`` (sorted) nearest ``time``."""
    k = int(np.searchsorted(t, time))
    if k >= t.size:
        return t.size - 1
    return k - 1 if k > 0 and time - t[k - 1] < t[k] - time else k


def _tilt(rotation: np.ndarray, reference: np.ndarray) -> float:
    """Angle [rad] between two orientations (row-major 3x3 as MuJoCo keeps them)."""
    relative = rotation.reshape(3, 3).T @ reference.reshape(3, 3)
    return float(np.arccos(np.clip((np.trace(relative) - 1.0) / 2.0, -1.0, 1.0)))


def _foot_forces(model: Any, data: Any, sim: SimModel) -> np.ndarray:
    """(2, 3) each foot's total contact force from the stairs [N], world axes."""
    import mujoco

    out = np.zeros((2, 3))
    wrench = np.zeros(6)
    for i in range(data.ncon):
        contact = data.contact[i]
        bodies = (model.geom_bodyid[contact.geom1], model.geom_bodyid[contact.geom2])
        for leg, mine in enumerate(sim.feet):
            if bodies[0] in mine or bodies[1] in mine:
                mujoco.mj_contactForce(model, data, i, wrench)
                # The contact frame's rows are its axes (normal first, from geom1 to geom2);
                # the force is geom1's on geom2.
                force = contact.frame.reshape(3, 3).T @ wrench[:3]
                out[leg] += force if bodies[1] in mine else -force
    return out
