"""The hip's rest pose between steps, held inside a real robot's joint limits (CasADi, IPOPT)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from stairs.exceptions import RestPoseInfeasible
from stairs.planning.adaptive_height import KNEE_LIMIT, SQUAT_LIMIT
from stairs.planning.gait_parameters import FootParameters, Timing
from stairs.planning.hip_motion import HipPose
from stairs.planning.leg_limits import thigh_shank_angles
from stairs.planning.stairs import Stairs
from stairs.planning.swing import lift_off
from stairs.planning.touch_down import front_ankle, pose_com
from stairs.robot.parameters import LegGeometry
from stairs.robot.sagittal_geometry import SagittalGeometry
from stairs.robot.sagittal_mass import SagittalMass

__all__ = ["ANKLE_MARGIN", "BALANCED_FOOT_MARGIN", "FOOT_MARGIN", "highest_rest", "rest_pose"]

ANKLE_MARGIN = 0.05
"""[rad] the rest pose keeps the stance ankle this far inside its dorsiflexion limit (the
motion between rests moves the hip, and the whole-body IK needs room to follow)."""

FOOT_MARGIN = 0.02
"""[m] the hip at rest stays this far inside the stance foot's length (heel to toe), so that
the standing robot's weight is over its foot; in the wider problem, where no such hip fits, the
full model's CoM stays this far inside the heel instead."""

BALANCED_FOOT_MARGIN = 0.045
"""[m] where a real robot's plan is balanced for the full body (``multibody``), its hip at rest
stays this far inside the stance foot's heel and toe, even where the paper's rule holds the
ankle (its hip may rest ahead of the toe; the paper robot keeps its rule): at rest the
swinging leg, reaching for the next tread, carries the CoM ahead of the hip (3.1 cm on TALOS's
default stairs), and the ZMP must stay 1 cm inside.
TALOS's default stairs balance with it in 11 s, without it in 26 s and only with a steeper
lift-off (measured 2026-12-16)."""

_GRID = 0.002  # [m] spacing of the exhaustive grid over (forward, height) that IPOPT starts from


def rest_pose(
    rule: HipPose, stairs: Stairs, legs: tuple[LegGeometry, LegGeometry], foot: FootParameters, timing: Timing,
    geometry: SagittalGeometry | None, ceiling: float = math.inf, over_foot: float | None = None,
) -> HipPose:  # fmt: skip
    """The paper's adaptive rest pose ``rule`` where the robot's stance leg can hold it, else
    the pose nearest to it that the leg can.

    The paper's rule (:func:`~stairs.planning.adaptive_height.adaptive_pose`) knows the leg
    lengths and the knee's least bend only; a real ankle has a dorsiflexion limit, and a short
    leg on a high rise crouches past it (G1 and Romeo on the default stairs). Here, for a
    robot with ``geometry`` (None: the paper's robot, whose rule is kept), the rest pose is the
    solution of a small NLP (CasADi ``Opti``, IPOPT, started from the feasible pose of an
    exhaustive 2 mm grid nearest to the rule: the problem is not convex, and IPOPT alone may
    stop at a local infeasibility): hip forward ``f`` and height ``h`` as near the rule's as
    possible (least squares) under

    - the landing leg still reaching its touch-down ankle on the next tread with its knee bent
      :data:`~stairs.planning.adaptive_height.KNEE_LIMIT` at least (both legs, the rule's own
      constraint, now an inequality);
    - the stance leg, foot flat, as a thigh-shank chain from the real ankle: shank lean (the
      ankle's dorsiflexion) at most the limit less :data:`ANKLE_MARGIN`, knee bend between
      ``KNEE_LIMIT`` and the knee's limit;
    - the hip over the stance foot (:data:`FOOT_MARGIN` inside heel and toe), above the squat
      limit and at most ``ceiling`` [m] (where the strategy's path had to be lowered);
    - below a ceiling, where the rest is the touch-down pose itself, the landing leg's real
      chain reaching its real ankle (its toe on the next tread's setback, the foot at the
      landing pitch) with that ankle within its plantar flexion less :data:`ANKLE_MARGIN`; a
      rule that holds the stance ankle is kept only if it holds this too. (Without a ceiling
      the planar reach check stands for it: the strategy then lowers the path for the real
      legs' reach, and asks again.)

    With ``over_foot`` [m] (the ``multibody`` balance: :data:`BALANCED_FOOT_MARGIN`) the rule
    is kept only where its hip is that far inside the stance foot too, and the NLP keeps it so.

    Where that problem has no pose and the robot's mass is measured (``geometry.mass``), a wider
    one: the full model's CoM at the touch-down pose (:class:`~stairs.robot.sagittal_mass.SagittalMass`,
    closed form) the same margin inside the heel in place of the hip, the hip free to rest up to
    a thigh behind it, and the landing leg's real ankle at touch-down (its toe on the next
    tread's setback, the foot at the landing pitch) within its plantar flexion less
    :data:`ANKLE_MARGIN`. It holds the touch-down instant only; the step between rests is the
    whole-body IK's and the balance's to check.

    Raises RestPoseInfeasible where no pose of the grid meets them and IPOPT (from the rule)
    finds none either (in the wider problem too, where there is one), with its status and each
    constraint's value at the grid's least violating pose: the proof, to the grid's 2 mm, that
    this gait cannot hold the robot on these stairs.
    """
    if geometry is None:
        return rule
    margin = FOOT_MARGIN if over_foot is None else max(FOOT_MARGIN, over_foot)
    if rule.height <= ceiling and _holds(rule, geometry, over_foot):
        narrow = _RestProblem(stairs, legs, foot, timing, geometry, ceiling, margin)
        if not narrow.landing_ankle:
            return rule
        value, _, top = narrow.values(np.array(rule.forward), np.array(rule.height))[
            "landing ankle plantar flexion [rad]"
        ]
        if value <= top:  # False where the landing leg cannot reach (NaN)
            return rule
    wider = (False, True) if geometry.mass is not None else (False,)
    for behind_heel in wider:
        problem = _RestProblem(stairs, legs, foot, timing, geometry, ceiling, margin, behind_heel)
        start, worst = problem.grid_start(rule)
        pose, status = problem.solve(rule, start)
        if pose is not None:
            return pose
    raise RestPoseInfeasible(stairs.rise, stairs.tread, status, *problem.report(worst))


def highest_rest(
    stairs: Stairs, legs: tuple[LegGeometry, LegGeometry], foot: FootParameters, timing: Timing,
    geometry: SagittalGeometry, over_foot: float | None = None,
) -> float | None:  # fmt: skip
    """[m] the highest hip that either of :func:`rest_pose`'s problems holds (IPOPT from the
    highest feasible pose of its grid); None where neither holds one. Every pose those problems
    choose is at most this high; the rule, which :func:`rest_pose` keeps where it holds the
    stance ankle, is not bound by it (without ``over_foot`` it may rest past the toe, outside
    the problems: TALOS's, 0.650 m against 0.642)."""
    margin = FOOT_MARGIN if over_foot is None else max(FOOT_MARGIN, over_foot)
    wider = (False, True) if geometry.mass is not None else (False,)
    heights = [_RestProblem(stairs, legs, foot, timing, geometry, math.inf, margin, b).highest() for b in wider]
    found = [h for h in heights if h is not None]
    return max(found) if found else None


class _RestProblem:
    """The rest pose's constraints, in closed form (numpy, for a grid) and as an NLP (CasADi)."""

    def __init__(
        self, stairs: Stairs, legs: tuple[LegGeometry, LegGeometry], foot: FootParameters, timing: Timing,
        geometry: SagittalGeometry, ceiling: float, foot_margin: float, behind_heel: bool = False,
    ) -> None:  # fmt: skip
        self.g = geometry
        self.d, self.rise = stairs.tread, stairs.rise
        self.landing = []
        for leg in legs:
            offset = lift_off(np.array([timing.t2]), leg, foot.landing(), timing)[0][0]
            self.landing.append((float(offset[0]), float(offset[1]), leg.reach_at_knee(KNEE_LIMIT)))
        g = geometry
        # The landing leg's real ankle at touch-down, from the stance ankle (f = 0) and sole
        # (h = 0): its toe on the next tread's setback as the stance toe is on this one, the
        # foot pitched toes-down at the landing pitch (the hip holds still at touch-down).
        self.pitch = foot.landing().theta_b
        self.ankle = front_ankle(self.rise, self.d, g, self.pitch, math)
        # Behind the heel (the wider problem) the bound is on the CoM: the trunk and the legs
        # may carry it over the foot with the hip behind it (G1); the hip's own box then
        # reaches a thigh further back, for the grid, and the landing ankle, which a hip far
        # behind stretches, is a constraint of its own.
        self.mass = g.mass if behind_heel else None  # the wider problem's, where the mass is measured
        # The landing ankle binds in the wider problem, and wherever the rest is the touch-down
        # pose itself: below a ceiling (the strategy's path lowered for the legs' real reach;
        # above it the planar reach check, then that lowering, stand for it).
        self.landing_ankle = behind_heel or math.isfinite(ceiling)
        self.heel = -g.foot_back + foot_margin
        self.forward = (self.heel - (g.thigh if self.mass is not None else 0.0), g.foot_front - foot_margin)
        self.height = (SQUAT_LIMIT * min(leg.reach for leg in legs), min(ceiling, geometry.hip_height_max))

    def values(self, f: np.ndarray, h: np.ndarray) -> dict[str, tuple[np.ndarray, float, float]]:
        """Each constraint's value and bounds at poses (f, h) [m] (closed form: the stance leg
        by the law of cosines; NaN where it cannot reach)."""
        g = self.g
        out: dict[str, tuple[np.ndarray, float, float]] = {}
        for i, (ox, oz, reach) in enumerate(self.landing, start=1):
            out[f"leg {i} reaches the next tread [m^2]"] = (
                (f - self.d - ox) ** 2 + (h + self.rise - oz) ** 2,
                0.0,
                reach**2,
            )
        lean, knee = thigh_shank_angles(f, h - g.ankle_height, g)
        out["stance ankle dorsiflexion [rad]"] = (lean, -g.ankle_plantarflexion, g.ankle_dorsiflexion - ANKLE_MARGIN)
        out["stance knee bend [rad]"] = (knee, KNEE_LIMIT, g.knee_limit)
        out["hip over the stance foot [m]"] = (f, *self.forward)
        # The landing leg's real chain at touch-down (NaN where it cannot reach its real ankle).
        lean_l, _ = thigh_shank_angles(f - self.ankle[0], h - self.ankle[1], g)
        if self.landing_ankle:
            plantar = g.ankle_plantarflexion - ANKLE_MARGIN
            out["landing ankle plantar flexion [rad]"] = (self.pitch - lean_l, -np.inf, plantar)
        if self.mass is not None:
            com = self._com(self.mass, f, h, lean, lean_l, np)
            out["CoM ahead of the stance heel [m]"] = (com, self.heel, np.inf)
        out["hip height [m]"] = (h, *self.height)
        return out

    def _com(self, mass: SagittalMass, f: Any, h: Any, lean: Any, lean_l: Any, ops: Any) -> Any:
        """The full model's CoM x [m] from the stance ankle at the touch-down pose: the hip at
        (f, h), the stance and landing shanks leaning ``lean``, ``lean_l`` [rad] from their
        ankles (numbers with ``ops`` = numpy, CasADi expressions with ``ops`` = casadi)."""
        return pose_com(self.g, mass, (f, h), (lean, lean_l), self.ankle, self.pitch, ops)

    def violation(self, f: np.ndarray, h: np.ndarray) -> np.ndarray:
        """The largest violation of any constraint (inf where the stance leg cannot reach)."""
        worst = np.zeros(np.broadcast(f, h).shape)
        for value, lo, hi in self.values(f, h).values():
            worst = np.maximum(worst, np.nan_to_num(np.maximum(lo - value, value - hi), nan=np.inf))
        return worst

    def grid_start(self, rule: HipPose) -> tuple[HipPose | None, HipPose]:
        """The feasible pose of a 2 mm grid nearest to ``rule`` (None: no grid pose is
        feasible), and the grid pose that violates the constraints least."""
        ff, hh = self._mesh()
        if ff.size == 0:  # the bounds alone leave no pose (a ceiling under the squat limit)
            return None, HipPose(float(np.clip(rule.forward, *self.forward)), float(self.height[0]))
        worst = self.violation(ff, hh)
        least = np.unravel_index(int(np.argmin(worst)), worst.shape)
        closest = HipPose(float(ff[least]), float(hh[least]))
        if not np.any(worst <= 0.0):
            return None, closest
        distance = np.where(worst <= 0.0, (ff - rule.forward) ** 2 + (hh - rule.height) ** 2, np.inf)
        best = np.unravel_index(int(np.argmin(distance)), distance.shape)
        return HipPose(float(ff[best]), float(hh[best])), closest

    def highest(self) -> float | None:
        """[m] the highest hip that meets the constraints: IPOPT's, from the grid's highest
        feasible pose (None: the grid has none)."""
        ff, hh = self._mesh()
        ok = self.violation(ff, hh) <= 0.0
        if not ok.any():
            return None
        i = np.argmax(np.where(ok, hh, -np.inf))
        start = HipPose(float(ff.flat[i]), float(hh.flat[i]))
        pose, _ = self.solve(start, start, upward=True)
        return max(start.height, pose.height if pose is not None else -math.inf)

    def _mesh(self) -> tuple[np.ndarray, np.ndarray]:
        """The grid's hip poses (f, h) [m] inside the bounds, each (n_f, n_h)."""
        f = np.arange(self.forward[0], self.forward[1] + 1e-9, _GRID)
        h = np.arange(self.height[0], self.height[1] + 1e-9, _GRID)  # finite: hip_height_max caps it
        ff, hh = np.meshgrid(f, h, indexing="ij")
        return ff, hh

    def solve(self, rule: HipPose, start: HipPose | None, upward: bool = False) -> tuple[HipPose | None, str]:
        """IPOPT's pose nearest to ``rule`` (``upward``: the highest) from ``start`` (or from the
        rule where the grid has none), and its status; None where it finds none that meets
        every constraint."""
        import casadi as ca

        g = self.g
        begin = start or rule
        opti = ca.Opti()
        f, h = opti.variable(), opti.variable()
        lean, back = opti.variable(), opti.variable()  # shank forward of vertical, thigh behind it [rad]
        opti.minimize(-h if upward else (f - rule.forward) ** 2 + (h - rule.height) ** 2)
        for ox, oz, reach in self.landing:
            opti.subject_to((f - self.d - ox) ** 2 + (h + self.rise - oz) ** 2 <= reach**2)
        if self.landing_ankle:
            # The landing leg's chain from its ankle at touch-down, as the stance leg's below.
            lean_l, back_l = opti.variable(), opti.variable()
            opti.subject_to(f - self.ankle[0] == g.shank * ca.sin(lean_l) - g.thigh * ca.sin(back_l))
            opti.subject_to(h - self.ankle[1] == g.shank * ca.cos(lean_l) + g.thigh * ca.cos(back_l))
            opti.subject_to(self.pitch - lean_l <= g.ankle_plantarflexion - ANKLE_MARGIN)
            # Its knee forward, as the law of cosines has it, within the joint's bend.
            opti.subject_to(opti.bounded(0.0, lean_l + back_l, g.knee_limit))
            guess_lean, guess_knee = thigh_shank_angles(
                np.array(begin.forward - self.ankle[0]), np.array(begin.height - self.ankle[1]), g, clip=True
            )
            opti.set_initial(lean_l, float(guess_lean))
            opti.set_initial(back_l, float(guess_knee - guess_lean))
        if self.mass is not None:
            opti.subject_to(self._com(self.mass, f, h, lean, lean_l, ca) >= self.heel)
        opti.subject_to(f == g.shank * ca.sin(lean) - g.thigh * ca.sin(back))
        opti.subject_to(h - g.ankle_height == g.shank * ca.cos(lean) + g.thigh * ca.cos(back))
        opti.subject_to(opti.bounded(-g.ankle_plantarflexion, lean, g.ankle_dorsiflexion - ANKLE_MARGIN))
        opti.subject_to(opti.bounded(KNEE_LIMIT, lean + back, g.knee_limit))
        opti.subject_to(opti.bounded(self.forward[0], f, self.forward[1]))
        opti.subject_to(opti.bounded(self.height[0], h, self.height[1]))
        ankle = float(
            self.values(np.array(begin.forward), np.array(begin.height))["stance ankle dorsiflexion [rad]"][0]
        )
        knee = float(self.values(np.array(begin.forward), np.array(begin.height))["stance knee bend [rad]"][0])
        opti.set_initial(f, begin.forward)
        opti.set_initial(h, begin.height)
        opti.set_initial(lean, ankle if math.isfinite(ankle) else 0.5)
        opti.set_initial(back, knee - ankle if math.isfinite(knee) and math.isfinite(ankle) else 0.5)
        opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes"})
        try:
            solution = opti.solve()
        except RuntimeError:
            return start, str(opti.stats().get("return_status", "failed"))  # the grid's pose, if any
        pose = HipPose(float(solution.value(f)), float(solution.value(h)))
        status = str(opti.stats().get("return_status", ""))
        if self.violation(np.array(pose.forward), np.array(pose.height)) > 1e-6:
            return start, status
        return pose, status

    def report(self, pose: HipPose) -> tuple[dict[str, float], dict[str, tuple[float, float]]]:
        """Each constraint's value and bounds at ``pose``."""
        values = self.values(np.array(pose.forward), np.array(pose.height))
        return {k: float(v) for k, (v, _, _) in values.items()}, {k: (lo, hi) for k, (_, lo, hi) in values.items()}


def _holds(pose: HipPose, g: SagittalGeometry, inside: float | None) -> bool:
    """Whether the stance leg holds ``pose`` with its ankle ANKLE_MARGIN inside dorsiflexion:
    the one constraint the paper's rule does not know (it meets the landing reach and the knee
    by construction; its hip may rest ahead of the toe, the one-mass pendulum's dynamic rest,
    which a moved pose is not allowed); with ``inside`` [m], also whether its hip is that far
    inside the stance foot."""
    if inside is not None and not -g.foot_back + inside <= pose.forward <= g.foot_front - inside:
        return False
    lean, _ = thigh_shank_angles(np.array(pose.forward), np.array(pose.height - g.ankle_height), g)
    return bool(lean <= g.ankle_dorsiflexion - ANKLE_MARGIN)  # False where the leg cannot reach (NaN)
