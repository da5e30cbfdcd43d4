"""Comparison metrics of a plan (the paper's Table IV and our additions)."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from stairs.planning.feet import AIRBORNE, FLAT, SOLE_PIVOT

__all__ = ["Metrics", "joint_derivatives", "support_interval"]


def joint_derivatives(theta: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Velocity, acceleration and jerk of sampled angles (n, k) at step ``dt`` [s].

    Each derivative is numpy's second-order central difference of the previous one
    (one-sided second order at the ends), so the three are consistent with each other and
    with the samples; a jump in a derivative shows as a spike of height jump / (2 dt).
    """
    velocity = np.gradient(theta, dt, axis=0, edge_order=2)
    acceleration = np.gradient(velocity, dt, axis=0, edge_order=2)
    jerk = np.gradient(acceleration, dt, axis=0, edge_order=2)
    return velocity, acceleration, jerk


def support_interval(
    points: dict[str, np.ndarray], contact: np.ndarray, heel: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """x-extent [m] of the support polygon at each sample: the hull of all ground contacts.

    A flat foot touches from its heel (``heel`` [m] behind A: a real foot extends behind its
    ankle, the paper's ends at A) to T, a foot turning about S from S to T, a foot on its toe
    at T only, a swing foot nowhere.
    """
    lows, highs = [], []
    for leg in (1, 2):
        state = contact[leg - 1]
        a, s, t = (points[f"{name}{leg}"][:, 0] for name in "AST")
        lo = np.where(state == FLAT, a - heel, np.where(state == SOLE_PIVOT, s, t))
        airborne = state == AIRBORNE
        lows.append(np.where(airborne, np.inf, np.minimum(lo, t)))
        highs.append(np.where(airborne, -np.inf, np.maximum(lo, t)))
    return np.minimum(*lows), np.maximum(*highs)


@dataclass(frozen=True)
class Metrics:
    """Per-strategy figures of merit.

    Derivatives are the sampled ones of :func:`joint_derivatives`: every planned trajectory is
    C2 at every knot (C3 at the swing's blend and the hip's rests), so they converge with the
    rate instead of growing with it (docs/model.md, "Smoothness").

    Attributes:
        initial_hip_height: the adaptive initial hip height above the stance tread that this
            strategy starts each step from (the paper's Table IV "Max z_Ci"), in [m].
        max_hip_height: largest hip height above the stair surface below it, in [m].
        max_abs_joint_acc: largest |d2 theta / dt2| over theta1..theta4, in [rad/s^2].
        max_abs_joint_jerk: largest |d3 theta / dt3| over theta1..theta4, in [rad/s^3].
        max_abs_hip_z_acc: largest |d2 z_H / dt2| of the hip, in [m/s^2].
        max_abs_hip_z_jerk: largest |d3 z_H / dt3| of the hip, in [m/s^3].
        max_abs_stance_joint_acc: largest |d2 theta / dt2| of the stance leg's hip and knee in
            single support, where the hip path alone drives them, in [rad/s^2].
        max_abs_stance_joint_jerk: the same for |d3 theta / dt3|, in [rad/s^3].
        min_foot_clearance: least distance of a swinging foot (A-S-T) from the stair edges,
            risers and intermediate treads, in [m] (treads left or landed on excluded).
        max_ik_error: largest distance between an ankle from Pinocchio forward kinematics
            of the solved joints and its planned target, in [m].
        zmp_margin: least distance of the one-mass ZMP inside the support polygon, in [m]
            (negative: outside).
        zmp_margin_multibody: the same for the ZMP of the full multibody model (all link
            masses and inertias, from the rate of centroidal momentum), in [m].
        max_com_hip_distance: largest distance between the true centre of mass of the full
            model and the hip, which the one-mass model assumes to coincide, in [m].
        min_normal_load: least vertical contact force over the robot's weight [1] (the full
            model's, RNEA; below 0 the feet would pull on the stairs).
        max_friction_ratio: largest horizontal over vertical contact force [1]: the least
            friction coefficient the motion needs (inf, null in the result document, where the
            vertical force is <= 0 somewhere).
        max_torque_ratio: largest |joint torque| over its ``effortLimit`` [1], from the 3-D
            check's contact forces (a real robot's; None for the planar paper robot).
    """

    initial_hip_height: float
    max_hip_height: float
    max_abs_joint_acc: float
    max_abs_joint_jerk: float
    max_abs_hip_z_acc: float
    max_abs_hip_z_jerk: float
    max_abs_stance_joint_acc: float
    max_abs_stance_joint_jerk: float
    min_foot_clearance: float
    max_ik_error: float
    zmp_margin: float
    zmp_margin_multibody: float
    max_com_hip_distance: float
    min_normal_load: float
    max_friction_ratio: float
    max_torque_ratio: float | None = None

    def as_dict(self) -> dict[str, float | None]:
        return {k: None if v is None else float(v) for k, v in asdict(self).items()}
