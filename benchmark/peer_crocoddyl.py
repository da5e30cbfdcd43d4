"""The Crocoddyl peer of the TALOS stair descent (run by bench_crocoddyl.py in a venv of its own).

Crocoddyl 3.2.0 with pin 3.9.0 (crocoddyl 3.2.1 needs cmeel-boost 1.90, which pin 3.9 does
not take, and crashes beside pin 4.1): the library's biped gait problem
(``crocoddyl.utils.biped.SimpleBipedGaitProblem``: contact dynamics, CoM and swing-foot
tracking costs, wrench cones, impulses at touch-down) over our gait on our stairs, every foot
target a cost, solved by FDDP. Its solution is then measured as we measure ours where we
can: the combined ZMP from the base rows of RNEA (finite differences of the solved
velocities) on the lowest sole in contact, its margin inside the span of the soles in
contact; the swinging soles' clearance from the stairs and how far a standing sole sinks
below its tread from the sole's bottom edge, its pitch included (a line in the sagittal plane,
where ours measures the whole foot with coal). Prints one JSON object.

Set up (example-robot-data 5's loaders need pin 4, so the URDF and SRDF are read directly):

    python3 -m venv /tmp/croc
    /tmp/croc/bin/pip install pin==3.9.0 crocoddyl==3.2.0 'cmeel-urdfdom<5' 'cmeel-tinyxml2<11'
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import time
from pathlib import Path

import crocoddyl
import example_robot_data
import numpy as np
import pinocchio as pin
from crocoddyl.utils.biped import SimpleBipedGaitProblem

LEG_JOINTS = 14  # universe, root and the 12 leg joints of talos_reduced.urdf: example-robot-data's talos_legs
SOLE_FRONT, SOLE_BACK = 0.1046, 0.1163  # [m] TALOS's sole ahead of and behind its frame (our measure)
TOE_SETBACK = 0.01  # [m] the toe behind the nosing of its tread, as our planner puts it


def talos_legs() -> pin.Model:
    """TALOS's legs and pelvis as example-robot-data's ``talos_legs`` builds them, from its files."""
    share = Path(example_robot_data.getModelPath("talos_data/robots/talos_reduced.urdf"))
    urdf = share / "talos_data/robots/talos_reduced.urdf"
    full = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    model = pin.Model()
    for j in range(1, LEG_JOINTS):
        joint = full.joints[j]
        jid = model.addJoint(full.parents[j], full.joints[j], full.jointPlacements[j], full.names[j])
        src = slice(joint.idx_q, joint.idx_q + joint.nq)
        dst = slice(model.joints[jid].idx_q, model.joints[jid].idx_q + joint.nq)
        model.lowerPositionLimit[dst] = full.lowerPositionLimit[src]
        model.upperPositionLimit[dst] = full.upperPositionLimit[src]
        model.appendBodyToJoint(jid, full.inertias[j], pin.SE3.Identity())
    for frame in full.frames:
        if frame.parentJoint < LEG_JOINTS:
            model.addFrame(frame)
    pin.loadReferenceConfigurations(model, str(share / "talos_data/srdf/talos.srdf"), False)
    return model


def smoothstep(s: np.ndarray | float) -> np.ndarray | float:
    s = np.clip(s, 0.0, 1.0)
    return s * s * s * (10.0 + s * (-15.0 + 6.0 * s))


class StairDescent(SimpleBipedGaitProblem):
    """The library's gait problem with the swing going down ``treads`` treads: down a rise each
    time its heel has passed a nosing, with a lift of ``lift`` [m] on the way."""

    def footstep(self, com, foot, treads, tread, rise, lift, dt, knots, support, swing):
        share = 0.5
        length, models = treads * tread, []
        # The sole moves forward on a smoothstep (slow at both ends) and drops one rise once
        # its heel is 2 cm past each nosing it crosses, until the next (the last until touch-down).
        passes = [j * tread + SOLE_BACK + SOLE_FRONT + TOE_SETBACK + 0.02 for j in range(treads)] + [length]
        for k in range(knots):
            s = (k + 1) / knots
            x = length * smoothstep(s)
            drop = sum(rise * smoothstep((x - a) / (b - a)) for a, b in itertools.pairwise(passes))
            target = foot + np.array([x, 0.0, lift * math.sin(math.pi * s) - drop])
            task = [[swing, pin.SE3(np.eye(3), target)]]
            com_task = com + np.array([length * s, 0.0, -treads * rise * s]) * share
            models.append(self.createSwingFootModel(dt, [support], comTask=com_task, swingFootTask=task))
        models.append(self.createFootSwitchModel([support, swing], task))
        com += np.array([length, 0.0, -treads * rise]) * share
        foot += np.array([length, 0.0, -treads * rise])
        return models


def solve(
    rise: float, tread: float, steps: int, dt: float, step_knots: int, support_knots: int, lift: float, iterations: int
) -> dict:
    model = talos_legs()
    data = model.createData()
    q0 = model.referenceConfigurations["half_sitting"].copy()
    x0 = np.concatenate([q0, np.zeros(model.nv)])
    problem_builder = StairDescent(model, "right_sole_link", "left_sole_link")
    pin.forwardKinematics(model, data, q0)
    pin.updateFramePlacements(model, data)
    right = data.oMf[problem_builder.rfId].translation.copy()
    left = data.oMf[problem_builder.lfId].translation.copy()
    com = (right + left) / 2
    com[2] = pin.centerOfMass(model, data, q0)[2]
    origin = right[0]  # the feet's ankles (sole frames) start at x = 0 on the landing
    rf, lf = problem_builder.rfId, problem_builder.lfId
    feet = {rf: right, lf: left}
    # Our gait: the first foot one tread down, then each foot two, the last closing up.
    seq, down = [], []
    for k in range(steps + 1):
        swing, support = (rf, lf) if k % 2 == 0 else (lf, rf)
        treads = 1 if k in (0, steps) else 2
        seq += [problem_builder.createSwingFootModel(dt, [rf, lf]) for _ in range(support_knots)]
        down += [{rf, lf}] * support_knots
        seq += problem_builder.footstep(com, feet[swing], treads, tread, rise, lift, dt, step_knots, support, swing)
        down += [{support}] * step_knots + [None]  # None: the impulse at touch-down
    seq += [problem_builder.createSwingFootModel(dt, [rf, lf]) for _ in range(support_knots)]
    down += [{rf, lf}] * support_knots
    problem = crocoddyl.ShootingProblem(x0, seq[:-1], seq[-1])
    solver = crocoddyl.SolverFDDP(problem)
    xs_init = [x0] * (problem.T + 1)
    us_init = problem.quasiStatic([x0] * problem.T)
    start = time.perf_counter()
    converged = solver.solve(xs_init, us_init, iterations, False)
    seconds = time.perf_counter() - start
    xs = np.array(solver.xs)
    return {"seconds": seconds, "iterations": solver.iter, "converged": bool(converged), "knots": problem.T,
            **measure(model, xs, dt, rise, tread, steps, origin, down)}  # fmt: skip


def measure(model, xs, dt, rise, tread, steps, origin, down) -> dict:
    data = model.createData()
    nq = model.nq
    q, v = xs[:, :nq], xs[:, nq:]
    rf, lf = model.getFrameId("right_sole_link"), model.getFrameId("left_sole_link")
    nosings = [origin + k * tread + SOLE_FRONT + TOE_SETBACK for k in range(steps)]

    def surface(x: float) -> float:
        return -rise * sum(1 for n in nosings if x > n)

    margins, clearances, sinks = [], [], []
    for k, feet_down in enumerate(down[: len(xs) - 1]):  # the terminal state has no acceleration
        if feet_down is None:
            continue  # an impulse: no acceleration to difference
        a = (v[k + 1] - v[k]) / dt
        tau = pin.rnea(model, data, q[k], v[k], a)
        pin.forwardKinematics(model, data, q[k])  # rnea of pin 3.9 leaves data.oMi as it was
        pin.updateFramePlacements(model, data)
        wrench = data.oMi[1].act(pin.Force(tau[:6]))
        soles = {f: data.oMf[f].translation.copy() for f in (rf, lf)}
        plane = min(soles[f][2] for f in feet_down)
        zmp = (plane * wrench.linear[0] - wrench.angular[1]) / wrench.linear[2]
        lo = min(soles[f][0] - SOLE_BACK for f in feet_down)
        hi = max(soles[f][0] + SOLE_FRONT for f in feet_down)
        margins.append(min(zmp - lo, hi - zmp))
        for f in (rf, lf):
            # The sole's bottom edge, heel to toe, its pitch included: below the surface it is
            # in the stairs (its depth, negative); a swinging sole's clearance is else its
            # exact distance from the nearest nosing (the treads it leaves and lands on are no
            # obstacle). A line in the sagittal plane, not coal's whole foot as ours.
            edge = [data.oMf[f].act(np.array([dx, 0.0, 0.0])) for dx in np.linspace(-SOLE_BACK, SOLE_FRONT, 41)]
            depth = min(p[2] - surface(p[0]) for p in edge)
            if f in feet_down:
                sinks.append(depth)
                continue
            heel, toe = np.array([edge[0][0], edge[0][2]]), np.array([edge[-1][0], edge[-1][2]])
            nosing = min(_to_segment(np.array([n, -rise * i]), heel, toe) for i, n in enumerate(nosings))
            clearances.append(depth if depth < 0 else nosing)
    return {"zmp_margin_m": float(np.min(margins)), "swing_clearance_m": float(np.min(clearances)),
            "deepest_sink_m": float(-min(0.0, np.min(sinks)))}  # fmt: skip


def _to_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Distance [m] from point ``p`` to the segment ``a``-``b`` (2-D)."""
    ab = b - a
    u = float(np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + u * ab)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rise", type=float, default=0.17)
    parser.add_argument("--tread", type=float, default=0.29)
    parser.add_argument("--steps", type=int, default=3)
    parser.add_argument("--dt", type=float, default=0.03, help="[s] per knot")
    parser.add_argument("--step-knots", type=int, default=25)
    parser.add_argument("--support-knots", type=int, default=5)
    parser.add_argument("--lift", type=float, default=0.1, help="[m] the swing's lift")
    parser.add_argument("--iterations", type=int, default=100)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    shape = (args.rise, args.tread, args.steps, args.dt, args.step_knots, args.support_knots, args.lift)
    runs = [solve(*shape, args.iterations) for _ in range(args.repeat)]
    best = min(runs, key=lambda r: r["seconds"])
    best["seconds_all"] = [r["seconds"] for r in runs]
    best["versions"] = {"crocoddyl": crocoddyl.__version__, "pinocchio": pin.__version__}
    print(json.dumps(best))


if __name__ == "__main__":
    main()
