"""The lateral balance of a 3-D robot: its hip moved sideways until the full model's ZMP is
BALANCE_MARGIN inside the sides of each instant's support polygon."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from stairs.planning.balance import BALANCE_MARGIN, BalanceReport, balance_hip
from stairs.planning.full_model import ground_plane, multibody_zmp_xy
from stairs.planning.hip_motion import HipMotion
from stairs.planning.lateral_reach import LateralReach
from stairs.planning.leg_limits import LegLimits
from stairs.planning.planning_context import PlanningContext
from stairs.planning.strategy_body import StrategyBody
from stairs.planning.support_region import support_region
from stairs.robot.real_robot import RealRobot

__all__ = ["LateralBalance", "balance_lateral"]


@dataclass(frozen=True)
class LateralBalance:
    """What the lateral balance found.

    Attributes:
        motion: the hip path with its sideways position (``motion.lateral``).
        body: its whole body. com: (n, 3) its centre of mass [m].
        zmp: (n, 2) its multibody ZMP in x and y [m].
        report: how the balance went (its margin is the ZMP's least distance inside the sides).
    """

    motion: HipMotion
    body: StrategyBody
    com: np.ndarray
    zmp: np.ndarray
    report: BalanceReport


def balance_lateral(
    name: str, ctx: PlanningContext, motion: HipMotion, body: StrategyBody, com: np.ndarray
) -> LateralBalance:
    """``motion`` (sagittally balanced, its ``body`` and centre of mass ``com`` (n, 3) [m]
    evaluated on every sample) with its hip
    moved sideways: the same dynamics filter as the sagittal balance
    (:func:`~stairs.planning.balance.balance_hip`), on y. The cart-table model's first step is
    the one-mass lateral plan, a C2 sway at rest at both ends that carries the ZMP over the
    stance sole in single support and across the two soles' hull in double support; the full
    model's later evaluations correct it (the legs' masses, the swing leg). The polygon's sides
    at the ZMP's x bound it (:meth:`SupportRegion.lateral_bounds`), the legs' sideways reach
    (:class:`LateralReach`) holds it back. The caller refuses where ``report.residual`` > 0."""
    robot, t, contact = ctx.robot, ctx.t, ctx.feet.contact
    model = robot.full_model
    plane = ground_plane(body.points, contact)
    q_planar = ctx.model.configuration(motion.hip, body.joints)
    start = np.zeros(t.size) if motion.lateral is None else motion.lateral
    com, zmp = multibody_zmp_xy(model, body.q_full, t, body.points, contact, com)
    region = support_region(robot, ctx.feet, ctx.legs, ctx.dt)
    # balance_hip asks BALANCE_MARGIN of y: the sides moved in by it and out again along y make
    # that the distance to a slanted side (double support) too.
    lo, hi = region.lateral_bounds(zmp[:, 0], BALANCE_MARGIN)
    lo, hi = lo - BALANCE_MARGIN, hi + BALANCE_MARGIN
    latest = {"y": (start, body.q_full, com, zmp)}

    def evaluate(y: np.ndarray, index: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        rows = slice(None) if index is None else index
        points = {k: v[rows] for k, v in body.points.items()}
        q = robot.whole_body(points, t[rows], q_planar[rows], y[rows])
        part_com, part_zmp = multibody_zmp_xy(model, q, t[rows], points, contact[:, rows])
        if index is None:
            latest["y"] = (y.copy(), q, part_com, part_zmp)
        return part_zmp[:, 1], part_com[:, 2] - plane[rows]

    limits = LegLimits(ctx.feet, ctx.legs, motion.hip[:, 1], robot.ankle_height, robot.joint_geometry)
    reach = LateralReach(limits, motion.hip[:, 0], _hip_offsets(ctx, body.q_full[0]))
    _, report = balance_hip(t, start, evaluate, reach, (lo, hi), zmp[:, 1], com[:, 2] - plane, reach.names, pinned=True)
    y, q, com, zmp = latest["y"]
    moved = replace(motion, lateral=y)
    moved_body = body._replace(q_full=q)
    return LateralBalance(moved, moved_body, com, zmp, report)


def _hip_offsets(ctx: PlanningContext, q: np.ndarray) -> np.ndarray:
    """(2,) each leg's hip joint y minus its ankle joint y [m] in the configuration ``q``
    (the hip at y = 0)."""
    model = ctx.robot.full_model
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    if not isinstance(ctx.robot, RealRobot):
        raise TypeError(f"{ctx.robot.name} is planar: it has no lateral balance")
    legs = ctx.robot.description.legs
    out = []
    for leg in legs:
        hip = data.oMi[model.getJointId(leg.hip)].translation
        ankle = data.oMi[model.getJointId(leg.ankle)].translation
        out.append(float(hip[1] - ankle[1]))
    return np.array(out)
