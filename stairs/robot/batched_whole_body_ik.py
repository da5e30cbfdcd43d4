"""Inverse kinematics of a real biped's legs for all samples at once: batched damped Newton."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from stairs.robot.leg_chain import LegChain
from stairs.robot.whole_body_ik import WholeBodyIK
from stairs.robot.whole_body_solution import WholeBodySolution

if TYPE_CHECKING:  # the robot builds its solver: a run-time import would be circular
    from stairs.robot.real_robot import RealRobot

__all__ = ["SEEDS", "BatchedWholeBodyIK", "leg_error"]

SEEDS = ("learned", "crouch")
"""The first guesses of :class:`BatchedWholeBodyIK` for its coarse samples."""

# The answers are polished this far below the tolerance: one more Newton step costs little
# (quadratic convergence) and keeps the finite differences of q, hence the ZMP, reproducible.
_POLISH = 1e-3


class BatchedWholeBodyIK:
    """Both legs of a real robot to 6-D sole targets, every sample at once.

    Every ``stride``-th sample (and the last) is solved from a first guess, then every sample
    from the joints interpolated in time between those: damped least-squares steps on the stacked
    6 x 6 world Jacobians of each leg (:class:`~stairs.robot.leg_chain.LegChain`), joints
    clamped to their limits after each step, a sample iterated until its error is under
    ``tolerance`` x 1e-3 after at least one step. A sample that does not converge in
    ``max_iterations`` is handed to the sequential solver
    (:class:`~stairs.robot.whole_body_ik.WholeBodyIK`), which warm-starts from its neighbour in
    time and, where it too fails, names the leg, the instant and the joints at their limits.

    The first guess (``seed``) is ``learned`` (the default): an amortised network per leg from
    the sole pose in the root frame to the joints (:class:`~stairs.ik.leg_seed_network.LegSeedNetwork`,
    trained once per robot and cached), 1.1-2x faster overall than ``crouch`` (the knees-bent
    rest pose) in ``benchmark/bench_learned_seed.py``, since its guesses converge in fewer
    steps; both give the same joints to 1e-9 rad (tested).

    Args:
        tolerance: accepted sole position error in [m] (rotation error in [rad] alike).
        damping: Levenberg-Marquardt damping of the least-squares step.
        stride: samples between the ones solved from the first guess.
        seed: ``learned`` or ``crouch``.
    """

    name = "whole-body"

    def __init__(
        self, robot: RealRobot, tolerance: float = 1e-9, damping: float = 1e-8, max_iterations: int = 50,
        stride: int = 16, seed: str = "learned",
    ) -> None:  # fmt: skip
        if seed not in SEEDS:
            raise ValueError(f"unknown seed {seed!r}; valid choices: {', '.join(SEEDS)}")
        self.seed = seed
        self.robot = robot
        self.tolerance = tolerance
        self.damping = damping
        self.max_iterations = max_iterations
        self.stride = stride

    def solve(self, base: np.ndarray, targets: tuple[np.ndarray, np.ndarray], t: np.ndarray) -> WholeBodySolution:
        """Configurations for sole targets (n, 4, 4) per leg and base displacements (n, 3) in
        [m]: the robot's neutral pose moved by ``base[i]`` in the world, upright."""
        robot = self.robot
        model = robot.model
        n = base.shape[0]
        # The free flyer's coordinates are in its parent frame, which some models turn (the
        # human model's is y-up): the root in the world is T(base) * placement.
        placement = model.jointPlacements[1]
        root = np.tile(placement.homogeneous, (n, 1, 1))
        root[:, :3, 3] += base
        crouch = WholeBodyIK(robot).crouch()
        q = np.tile(crouch, (n, 1))
        q[:, :3] = base @ placement.rotation  # R0^T base, row by row
        q[:, 3:7] = (0.0, 0.0, 0.0, 1.0)
        errors = np.empty((2, n, 6))
        iterations = np.zeros(n, dtype=np.int64)
        coarse = np.unique(np.r_[np.arange(0, n, self.stride), n - 1])
        for leg in (0, 1):
            chain = LegChain.build(model, robot.sole_ids[leg], robot.leg_q[leg])
            bounds = (model.lowerPositionLimit[chain.q_index], model.upperPositionLimit[chain.q_index])
            start = q[coarse][:, chain.q_index]
            if self.seed == "learned":
                start = self._learned(chain, leg, crouch, root[coarse], targets[leg][coarse], bounds)
            seeds, first = self._coarse(chain, root[coarse], targets[leg][coarse], start, bounds)
            seed = _hermite(coarse, seeds, n)
            q[:, chain.q_index], errors[leg], steps = self._newton(chain, root, targets[leg], seed, bounds)
            steps[coarse] += first
            iterations = np.maximum(iterations, steps)
        if not np.all(np.abs(errors) < self.tolerance) or not np.all(np.isfinite(q)):
            # The sequential solver, warm-started sample by sample, either finds them or names
            # the first it cannot reach (and why).
            poses = ([pin.SE3(m) for m in targets[0]], [pin.SE3(m) for m in targets[1]])
            return WholeBodyIK(robot, self.tolerance, self.damping, self.max_iterations).solve(base, poses, t)
        position = np.linalg.norm(errors[..., :3], axis=-1)
        rotation = np.linalg.norm(errors[..., 3:], axis=-1)
        return WholeBodySolution(q, position, rotation, iterations)

    def _learned(
        self, chain: LegChain, leg: int, crouch: np.ndarray, root: np.ndarray, target: np.ndarray,
        bounds: tuple[np.ndarray, np.ndarray],
    ) -> np.ndarray:  # fmt: skip
        """The leg network's guesses (m, k) [rad] for targets (m, 4, 4) at roots (m, 4, 4)."""
        from stairs.ik.leg_seed_weights import leg_seed_weights, seed_guess

        low, high = self.seed_range(chain, leg, crouch)
        net = leg_seed_weights(chain, low, high)
        return np.clip(seed_guess(net, np.linalg.inv(root) @ target), bounds[0], bounds[1])

    def seeds_cached(self) -> bool:
        """Whether both legs' seed networks are in memory or in the disk cache, so that a plan
        trains none (a replica's time estimate counts the training only where it is not)."""
        from stairs.ik.leg_seed_weights import seed_key
        from stairs.ik.network_cache import NetworkCache

        model, cache = self.robot.model, NetworkCache.current()
        crouch = WholeBodyIK(self.robot).crouch()
        for leg in (0, 1):
            chain = LegChain.build(model, self.robot.sole_ids[leg], self.robot.leg_q[leg])
            key = seed_key(chain, *self.seed_range(chain, leg, crouch), 0)
            if key not in cache.in_memory() and not cache.path(key).is_file():
                return False
        return True

    def seed_range(self, chain: LegChain, leg: int, crouch: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The joint range (k,), (k,) [rad] a leg's seed network is trained on: the pitch joints
        (hip, knee, ankle) within SAGITTAL_SPAN of the crouch and their limits, the others at it."""
        from stairs.ik.leg_seed_weights import SAGITTAL_SPAN

        model = self.robot.model
        names = self.robot.description.legs[leg]
        pitch = {model.joints[model.getJointId(j)].idx_q for j in (names.hip, names.knee, names.ankle)}
        rest = crouch[chain.q_index]
        span = np.array([SAGITTAL_SPAN if i in pitch else 0.0 for i in chain.q_index])
        lower, upper = model.lowerPositionLimit[chain.q_index], model.upperPositionLimit[chain.q_index]
        return np.maximum(lower, rest - span), np.minimum(upper, rest + span)

    def _coarse(
        self, chain: LegChain, root: np.ndarray, target: np.ndarray, q: np.ndarray,
        bounds: tuple[np.ndarray, np.ndarray],
    ) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
        """The coarse samples' joints (m, k) [rad] and steps (m,): from the crouch, then, where
        that does not converge (from a crouch the human model's foot can settle turned 2.6 rad
        against its limits), from the converged neighbour in time, round by round, as the
        sequential solver's warm start would."""
        q, error, steps = self._newton(chain, root, target, q, bounds)
        ok = np.all(np.abs(error) < self.tolerance, axis=1)
        while not ok.all():
            failing = np.flatnonzero(~ok)
            left = np.r_[False, ok[:-1]][failing]
            right = np.r_[ok[1:], False][failing]
            frontier = failing[left | right]
            if frontier.size == 0:
                break
            source = np.where(left[left | right], frontier - 1, frontier + 1)
            q_f, error_f, steps_f = self._newton(chain, root[frontier], target[frontier], q[source], bounds)
            q[frontier], steps[frontier] = q_f, steps[frontier] + steps_f
            converged = np.all(np.abs(error_f) < self.tolerance, axis=1)
            if not converged.any():
                break
            ok[frontier] = converged
        return q, steps

    def _newton(
        self, chain: LegChain, root: np.ndarray, target: np.ndarray, q: np.ndarray,
        bounds: tuple[np.ndarray, np.ndarray],
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
        """Leg joints (n, k) [rad] from seeds ``q``, the error (n, 6) at the answer and the
        steps taken (n,)."""
        q = q.copy()
        n = q.shape[0]
        steps = np.zeros(n, dtype=np.int64)
        error = np.empty((n, 6))
        # The samples still iterating, and their roots, targets and joints (copied only when
        # some finish).
        active, root_a, target_a, q_a = np.arange(n), root, target, q.copy()
        eye = self.damping * np.eye(6)
        for k in range(self.max_iterations + 1):
            rotation, position, axes, origins = chain.forward(root_a, q_a)
            e = leg_error(rotation, position, target_a)
            error[active] = e
            steps[active] = k
            done = np.all(np.abs(e) < _POLISH * self.tolerance, axis=1) & (k >= 1)
            if k == self.max_iterations or done.all():
                q[active] = q_a
                break
            if done.any():
                q[active[done]] = q_a[done]
                keep = ~done
                active, root_a, target_a, q_a = active[keep], root_a[keep], target_a[keep], q_a[keep]
                e, axes, origins, position = e[keep], axes[keep], origins[keep], position[keep]
            jac = np.empty((active.size, 6, axes.shape[1]))
            jac[:, :3] = np.swapaxes(np.cross(axes, position[:, None] - origins), 1, 2)
            jac[:, 3:] = np.swapaxes(axes, 1, 2)
            gram = jac @ np.swapaxes(jac, 1, 2) + eye
            step = np.einsum("nji,nj->ni", jac, np.linalg.solve(gram, e[..., None])[..., 0])
            q_a = np.clip(q_a + step, bounds[0], bounds[1])
        return q, error, steps


def _hermite(x: np.ndarray, values: np.ndarray, n: int) -> np.ndarray:
    """``values`` (m, k) known at the sorted sample indices ``x`` (m,), interpolated at every
    index 0..n-1 by cubic Hermite segments with second-order slopes (``np.gradient``). On the
    TALOS default plan, 16 samples apart, the seed is 1.1e-7 rad from the answer (median;
    1.4e-4 at worst), a straight line 1.8e-5 (1.2e-3): one Newton step instead of two."""
    if x.size < 3:
        return np.stack([np.interp(np.arange(n), x, v) for v in values.T], axis=1)
    slope = np.gradient(values, x, axis=0)
    i = np.arange(n)
    seg = np.clip(np.searchsorted(x, i, side="right") - 1, 0, x.size - 2)
    h = (x[seg + 1] - x[seg]).astype(float)
    u = ((i - x[seg]) / h)[:, None]
    h = h[:, None]
    u2, u3 = u * u, u * u * u
    return (
        (2 * u3 - 3 * u2 + 1) * values[seg] + (u3 - 2 * u2 + u) * h * slope[seg]
        + (-2 * u3 + 3 * u2) * values[seg + 1] + (u3 - u2) * h * slope[seg + 1]
    )  # fmt: skip


def leg_error(rotation: np.ndarray, position: np.ndarray, target: np.ndarray) -> np.ndarray:
    """(n, 6) world-frame error from sole poses (rotations (n, 3, 3), positions (n, 3) [m]) to
    target poses (n, 4, 4): the position difference [m] and the rotation vector [rad] of
    ``R_target R^T`` (its angle below pi, as near a solution).

    With ``r_j``, ``t_j`` the columns of R and R_target, ``R_target R^T = sum_j t_j r_j^T``:
    its antisymmetric part is ``sum_j r_j x t_j / 2`` as a vector, its trace ``sum_j r_j . t_j``
    (no 3 x 3 products)."""
    out = np.empty((position.shape[0], 6))
    out[:, :3] = target[:, :3, 3] - position
    r = np.swapaxes(rotation, 1, 2)  # r[:, j]: column j
    t = np.swapaxes(target[:, :3, :3], 1, 2)
    w = 0.5 * np.cross(r, t).sum(axis=1)
    sin = np.linalg.norm(w, axis=1)
    cos = 0.5 * (np.einsum("nij,nij->n", r, t) - 1.0)
    angle = np.arctan2(sin, cos)
    # angle / sin -> 1 as the rotation vanishes (its series: 1 + angle^2 / 6).
    scale = np.where(sin > 1e-8, angle / np.maximum(sin, 1e-300), 1.0 + angle * angle / 6.0)
    out[:, 3:] = w * scale[:, None]
    return out
