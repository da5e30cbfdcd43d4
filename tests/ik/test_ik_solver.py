"""Every solver's angles on one branch, over the stair envelope, for every robot that plans it.

A closed form that returned the thigh angle as a difference of two atan2 jumped by a full turn
and back where the thigh crossed atan2's cut (paper robot, rise 0.20 x tread 0.22 m): the
series must be continuous, on the documented branch, and reach the targets.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from stairs.exceptions import StairsError
from stairs.ik import SOLVERS, make_solver
from stairs.ik.ik_solver import HIP_BRANCH, IKSolver
from stairs.planning.planner import planning_context
from stairs.planning.request import parse_request
from stairs.planning.strategy_body import hip_path
from tests.planning.test_swing_fit import ENVELOPE_SAMPLE

RATE_HZ = 50.0
# [rad/s] no planned joint turns faster (measured: 4.3 at most, paper robot 0.22 x 0.22 m); a
# turn's jump between two samples is 2 pi * RATE_HZ = 314 rad/s.
MAX_RATE = 10.0
# [m] each solver's own accuracy: exact, refined to 1e-9, the paper's stopping rule.
ACCURACY = {"analytic": 1e-12, "neural-amortised": 1e-9, "neural": 1e-5, "neural-paper": 1e-5}
# The per-instant networks train one network per target: every STRIDE-th sample of them.
STRIDE = {"neural": 5, "neural-paper": 40}
ROBOTS = ("paper_toe_foot", "talos_legs", "human", "g1", "urdf")


def _targets(robot: dict[str, object], rise: float, tread: float) -> dict[str, tuple[np.ndarray, np.ndarray]] | None:
    """Per strategy, both legs' hip-relative ankle targets (n, 2) [m] of the one-mass plan (the
    hip path before the balance, the targets the leg IK is given), None where refused."""
    request = {"robot": robot, "stairs": {"rise": rise, "tread": tread}, "rate_hz": RATE_HZ, "balance": "lipm"}
    try:
        ctx = planning_context(parse_request(request).to_config())
        out = {}
        for name in ctx.config.strategies:
            motion, _ = hip_path(name, ctx)
            out[name] = (ctx.feet.ankle[0] - motion.hip, ctx.feet.ankle[1] - motion.hip)
    except StairsError:
        return None  # the robot's feet or rest pose do not fit these stairs
    return out


@pytest.fixture(scope="module", params=ROBOTS)
def envelope(request: pytest.FixtureRequest, box_biped_robot: dict[str, object]) -> tuple[str, list, tuple]:
    """(robot, [(stairs, targets per strategy)] over the envelope sample, its two legs)."""
    robot = box_biped_robot if request.param == "urdf" else {"name": request.param}
    found = [(s, t) for s in ENVELOPE_SAMPLE if (t := _targets(robot, *s)) is not None]
    config = parse_request({"robot": robot}).to_config()
    legs = (config.robot.parameters.leg(1), config.robot.parameters.leg(2))
    return request.param, found, legs


@pytest.mark.slow
@pytest.mark.parametrize("solver_name", sorted(SOLVERS))
def test_every_solver_stays_on_one_branch_over_the_envelope(envelope: tuple, solver_name: str) -> None:
    robot, found, legs = envelope
    # The paper robot plans the whole sample; the real robots' feet and rest poses fit part of it.
    assert len(found) >= (len(ENVELOPE_SAMPLE) if robot == "paper_toe_foot" else 2), [s for s, _ in found]
    solver = make_solver(solver_name)
    stride = STRIDE.get(solver_name, 1)
    closed = make_solver("analytic")
    for stairs, per_strategy in found:
        for name, both in per_strategy.items():
            for leg, (targets, geometry) in enumerate(zip(both, legs, strict=True), start=1):
                where = (robot, stairs, name, leg)
                rows = targets[::stride]
                sol = solver.solve(rows, geometry, leg)
                assert np.all((sol.hip >= HIP_BRANCH[0]) & (sol.hip < HIP_BRANCH[1])), where
                assert np.all((sol.knee >= 0.0) & (sol.knee <= math.pi)), where
                reached = IKSolver.forward(sol.hip, sol.knee, geometry)
                assert np.max(np.linalg.norm(reached - rows, axis=1)) <= ACCURACY[solver_name], where
                # Continuous in time: no turn between neighbours (at the stride's own spacing).
                rate = np.abs(np.diff(np.stack([sol.hip, sol.knee], axis=1), axis=0)) * RATE_HZ / stride
                assert rate.max() <= MAX_RATE, (where, float(rate.max()))
                # One branch: the same angles as the closed form, not a turn apart.
                exact = closed.solve(rows, geometry, leg)
                np.testing.assert_allclose(sol.hip, exact.hip, rtol=0.0, atol=1e-4, err_msg=str(where))
