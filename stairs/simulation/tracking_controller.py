"""The controller that plays a plan in MuJoCo: joint PD about the plan plus its inverse dynamics."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from stairs.planning.full_model import motion
from stairs.robot.robot import Robot
from stairs.simulation.pd_gains import gains
from stairs.simulation.plan_dynamics import PlanDynamics

if TYPE_CHECKING:
    from stairs.simulation.mujoco_model import SimModel

__all__ = ["TrackingController"]


@dataclass(frozen=True)
class TrackingController:
    """``tau = clip(tau_ff(t) + kp (q_ref(t) - q) + kd (v_ref(t) - v), -effort, effort)`` per
    actuated joint, the references linear between the plan's samples.

    The PD lives in MuJoCo's actuators (``ctrl - kp q - kd v``, damping integrated implicitly,
    the sum clamped to ``effortLimit``, :class:`SimModel`); this class gives ``ctrl``.
    ``tau_ff`` is the plan's own inverse dynamics on MuJoCo's model (armature included) less
    the plan's contact forces (:class:`PlanDynamics`): on a perfect model it alone would play
    the plan; the PD corrects where contacts and model differ.

    Attributes:
        t: (n,) reference times [s]; qpos, qvel: (n, nq), (n, nv) the plan as MuJoCo's state at
            them; qpos_of, dof_of: where the actuated joints are in them;
        tau_ff: (n, j) feed-forward torques [N m] at the same times.
        kp: (j,) [N m/rad]; kd: (j,) [N m s/rad]; effort: (j,) torque limits [N m].
    """

    t: np.ndarray
    qpos: np.ndarray
    qvel: np.ndarray
    qpos_of: tuple[int, ...]
    dof_of: tuple[int, ...]
    tau_ff: np.ndarray
    kp: np.ndarray
    kd: np.ndarray
    effort: np.ndarray

    @classmethod
    def build(
        cls, sim: SimModel, robot: Robot, q: np.ndarray, t: np.ndarray, dynamics: PlanDynamics, feed_forward: bool
    ) -> TrackingController:
        """For the plan ``q`` (n, nq) at ``t`` (n,) [s] on ``sim``; without ``feed_forward``, PD alone."""
        v, a = motion(robot.full_model, q, t)
        states = [sim.state(robot, qi, vi) for qi, vi in zip(q, v, strict=True)]
        qpos, qvel = np.array([x for x, _ in states]), np.array([x for _, x in states])
        if feed_forward:
            tau = _feed_forward(sim, robot, q, v, a, qpos, qvel, dynamics)
        else:
            tau = np.zeros((dynamics.t.size, len(sim.joints)))
        tau_ff = np.stack([np.interp(t, dynamics.t, column) for column in tau.T], axis=1)
        effort = np.array([sim.model.actuator_forcerange[sim.model.actuator(n).id, 1] for n in sim.joints])
        kp, kd = np.array([gains(e) for e in effort]).T
        return cls(t, qpos, qvel, sim.qpos_of, sim.dof_of, tau_ff, kp, kd, effort)

    def command(self, time: float) -> np.ndarray:
        """MuJoCo's ``ctrl`` (j,) at ``time`` [s]: ``tau_ff + kp q_ref + kd v_ref``."""
        k = float(np.interp(time, self.t, np.arange(self.t.size)))
        lo = min(int(k), max(self.t.size - 2, 0))
        hi, w = min(lo + 1, self.t.size - 1), k - lo
        angles = (1.0 - w) * self.qpos[lo, list(self.qpos_of)] + w * self.qpos[hi, list(self.qpos_of)]
        speeds = (1.0 - w) * self.qvel[lo, list(self.dof_of)] + w * self.qvel[hi, list(self.dof_of)]
        return (1.0 - w) * self.tau_ff[lo] + w * self.tau_ff[hi] + self.kp * angles + self.kd * speeds

    def torque(self, time: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """The torques [N m] the law asks before the limits, for angles ``q`` and speeds ``v`` (j,)."""
        return self.command(time) - self.kp * q - self.kd * v


def _feed_forward(
    sim: SimModel, robot: Robot, q: np.ndarray, v: np.ndarray, a: np.ndarray, qpos: np.ndarray, qvel: np.ndarray,
    dynamics: PlanDynamics,
) -> np.ndarray:  # fmt: skip
    """(k, j) actuator torques [N m] at ``dynamics``' samples: MuJoCo's inverse dynamics of the
    planned motion (its root as it moves there, ``qpos`` and ``qvel`` its states) less the contact
    wrenches' generalised forces."""
    import mujoco

    model = sim.model
    data = mujoco.MjData(model)
    saved = model.opt.disableflags
    model.opt.disableflags = saved | mujoco.mjtDisableBit.mjDSBL_CONTACT  # the plan's forces instead
    bodies = [model.body(name).id for name in dynamics.parts]
    out = np.zeros((dynamics.index.size, len(sim.joints)))
    applied = np.zeros(model.nv)
    try:
        for row, i in enumerate(dynamics.index):
            data.qpos[:], data.qvel[:] = qpos[i], qvel[i]
            data.qacc[:] = sim.acceleration(robot, q[i], v[i], a[i])
            mujoco.mj_inverse(model, data)
            applied[:] = 0.0
            for body, wrench in zip(bodies, dynamics.part_wrenches[row], strict=True):
                mujoco.mj_applyFT(model, data, wrench[:3], wrench[3:], data.xpos[body], body, applied)
            out[row] = (data.qfrc_inverse - applied)[list(sim.dof_of)]
    finally:
        model.opt.disableflags = saved
    return out
