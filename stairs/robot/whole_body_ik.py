"""Inverse kinematics of a real biped's legs: damped least squares on Pinocchio frame Jacobians."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from stairs.exceptions import RobotCannotFollow
from stairs.robot.whole_body_solution import WholeBodySolution

if TYPE_CHECKING:  # the robot builds its solver: a run-time import would be circular
    from stairs.robot.real_robot import RealRobot

__all__ = ["WholeBodyIK"]

# Hip flexion and ankle dorsiflexion of the initial crouch, in [rad]; the knee bends twice as much.
_CROUCH = 0.3


class WholeBodyIK:
    """Both legs of a real robot to 6-D sole targets, base pose given, sample by sample.

    Each leg's six joints drive its sole frame to the target pose: the error is
    ``log6(oMf^-1 oMdes)`` and the step the damped least-squares solution of the frame Jacobian
    (with the log's Jacobian), as in Pinocchio's own CLIK example. Samples are warm-started from
    the previous one, joints are clamped to their limits after each step, and a sample that does
    not reach its target within ``max_iterations`` is a :class:`RobotCannotFollow` naming the
    leg, the time, the error and the joints at their limits.

    Args:
        tolerance: accepted sole position error in [m] (rotation error in [rad] alike).
        damping: Levenberg-Marquardt damping of the least-squares step.
    """

    name = "whole-body"

    def __init__(self, robot: RealRobot, tolerance: float = 1e-9, damping: float = 1e-8, max_iterations: int = 50):
        self.robot = robot
        self.tolerance = tolerance
        self.damping = damping
        self.max_iterations = max_iterations

    def solve(self, base: np.ndarray, soles: tuple[list[pin.SE3], list[pin.SE3]], t: np.ndarray) -> WholeBodySolution:
        """Configurations for sole targets per leg and base displacements (n, 3) in [m]: the
        robot's neutral pose moved by ``base[i]`` in the world, upright."""
        robot = self.robot
        model = robot.model
        data = model.createData()
        n = base.shape[0]
        lower, upper = model.lowerPositionLimit, model.upperPositionLimit
        q = self.crouch()
        out = np.empty((n, model.nq))
        pos_err = np.empty((2, n))
        rot_err = np.empty((2, n))
        iterations = np.zeros(n, dtype=np.int64)
        eye = self.damping * np.eye(6)
        # The free flyer's coordinates are in its parent frame, which some models turn (the
        # human model's is y-up): move the neutral root by ``base`` in the world instead.
        root = model.jointPlacements[1]
        root_inv = root.inverse()
        identity = np.eye(3)
        legs = [(robot.sole_ids[leg], robot.leg_q[leg], robot.leg_v[leg]) for leg in (0, 1)]
        bounds = [(lower[idx], upper[idx]) for _, idx, _ in legs]
        for i in range(n):
            q[:7] = pin.SE3ToXYZQUAT(root_inv * pin.SE3(identity, base[i]) * root)
            # Warm start at constant joint velocity: one Newton step from there usually
            # suffices, and it is always taken, so that an extrapolated guess just inside the
            # tolerance is not kept as the answer (the answers stay ~1e-14 m from their targets).
            least = 1 if i >= 2 else 0
            if least:
                for idx, (lo, hi) in zip((legs[0][1], legs[1][1]), bounds, strict=True):
                    q[idx] = np.clip(2.0 * out[i - 1, idx] - out[i - 2, idx], lo, hi)
            targets = (soles[0][i], soles[1][i])
            for k in range(self.max_iterations + 1):
                pin.forwardKinematics(model, data, q)
                deltas = [
                    pin.updateFramePlacement(model, data, fid).actInv(targets[leg])
                    for leg, (fid, _, _) in enumerate(legs)
                ]
                errors = [pin.log6(delta).vector for delta in deltas]
                # NaN makes worst NaN, which is never below the tolerance.
                worst = float(np.max(np.abs(np.concatenate(errors))))
                if (worst < self.tolerance and k >= least) or k == self.max_iterations:
                    break
                pin.computeJointJacobians(model, data, q)
                for leg, (fid, idx, vdx) in enumerate(legs):
                    jac = pin.Jlog6(deltas[leg].inverse()) @ pin.getFrameJacobian(model, data, fid, pin.LOCAL)[:, vdx]
                    step = jac.T @ np.linalg.solve(jac @ jac.T + eye, errors[leg])
                    q[idx] = np.clip(q[idx] + step, *bounds[leg])
            iterations[i] = k
            for leg in (0, 1):
                pos_err[leg, i] = float(np.linalg.norm(errors[leg][:3]))
                rot_err[leg, i] = float(np.linalg.norm(errors[leg][3:]))
            # Clipping keeps every joint within its limits; only NaN can leave them.
            if not worst < self.tolerance or not np.all(np.isfinite(q)):
                leg = 0 if np.abs(errors[0]).max() >= np.abs(errors[1]).max() else 1
                raise RobotCannotFollow(
                    self.name, leg + 1, i, self._why(q, leg, pos_err[leg, i], rot_err[leg, i]), float(t[i])
                )
            out[i] = q
        return WholeBodySolution(out, pos_err, rot_err, iterations)

    def crouch(self) -> np.ndarray:
        """The first sample's initial guess: knees bent forward, so the solver starts on the
        human branch (from straight legs it may bend a knee backwards, beyond its limits).
        Each joint turns the way that flexes it on this model (``RealRobot.flexion``)."""
        model, robot = self.robot.model, self.robot
        q = robot.neutral()
        for leg, (hip, knee, ankle) in zip(robot.description.legs, robot.flexion, strict=True):
            crouch = ((leg.hip, hip * _CROUCH), (leg.knee, knee * 2.0 * _CROUCH), (leg.ankle, ankle * _CROUCH))
            for jname, angle in crouch:
                j = model.joints[model.getJointId(jname)].idx_q
                q[j] = np.clip(angle, model.lowerPositionLimit[j], model.upperPositionLimit[j])
        return q

    def _why(self, q: np.ndarray, leg: int, position: float, rotation: float) -> str:
        model = self.robot.model
        lower, upper = model.lowerPositionLimit, model.upperPositionLimit
        chain = self.robot.description.legs[leg]
        stuck = [
            (n, j)
            for n, j in zip(chain.joints, self.robot.leg_q[leg], strict=True)
            if q[j] <= lower[j] + 1e-9 or q[j] >= upper[j] - 1e-9
        ]
        at = [f"{n} ({q[j]:.3f} rad, limits [{lower[j]:.3f}, {upper[j]:.3f}])" for n, j in stuck]
        limits = f"; at or beyond their limits: {', '.join(at)}" if at else ""
        hint = ""
        ankle = [j for n, j in stuck if n == chain.ankle]
        if ankle:
            lifted = self.robot.flexion[leg][2] * q[ankle[0]]  # > 0: toes lifted towards the shank
            hint = (
                " (its dorsiflexion limit: the shank leans too far forward over the foot; a larger "
                "foot.theta_b pitches the foot further down at lift-off and early in the swing)"
                if lifted > 0
                else " (its plantar-flexion limit: the foot points down too far; a smaller foot.theta_l (its pitch "
                "at touch-down) or foot.theta_b (at lift-off) keeps it flatter)"
            )
        return (
            f"the {self.robot.name} sole stays {position:.3g} m and {rotation:.3g} rad from its target "
            f"after {self.max_iterations} iterations{limits}{hint}"
        )
