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
from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from tests.planning.test_swing_fit import ENVELOPE_SAMPLE

RATE_HZ = 50.0
# [rad] the most any joint may move between two samples: a turn's jump is 2 pi; the planned
# joints move at most 0.25 rad per sample (12.3 rad/s, G1's planar knee, measured).
MAX_STEP = 0.5
# [m] each solver's own accuracy: exact, refined to 1e-9, the paper's stopping rule.
ACCURACY = {"analytic": 1e-12, "neural-amortised": 1e-9, "neural": 1e-5, "neural-paper": 1e-5}
BRANCH_MATCH = 0.01  # [rad] far under a turn, far over any solver's own error
ROBOTS = ("paper_toe_foot", "talos_legs", "human", "g1", "urdf")
REAL_STAIRS = [(0.17, 0.29)]
"""The real robots' stairs: their default (each plans it one-mass)."""


def _rows(solver: str, n: int, turn: int) -> np.ndarray:
    """The samples each solver is given: the closed form and the amortised network every one,
    the batched per-instant networks (one network each) every 20th, the paper's sequential ones
    (each warm-started from the instant before) 50 consecutive samples from the second step's
    lift-off (1 s of the swing, where the leg moves most), for one strategy of each stair in
    turn (``turn`` 0)."""
    if solver == "neural":
        return np.arange(0, n, 20)
    if solver == "neural-paper":
        start = int(5.0 * RATE_HZ)
        return np.arange(start, min(n, start + 50)) if turn == 0 else np.arange(0)
    return np.arange(n)


def _targets(robot: dict[str, object], rise: float, tread: float) -> list[tuple[np.ndarray, ...]] | None:
    """Per strategy, both legs' hip-relative ankle targets (n, 2) [m]: what the plan gave its leg
    IK (the one-mass plan's, a real robot's swings refitted where they are); None where the
    robot cannot descend these stairs."""
    request = {"robot": robot, "stairs": {"rise": rise, "tread": tread}, "rate_hz": RATE_HZ, "balance": "lipm",
               "ik": "analytic"}  # fmt: skip
    try:
        result = plan(parse_request(request).to_config())
    except StairsError:
        return None
    return [tuple(sp.targets[f"A{leg}"] - sp.points["H"] for leg in (1, 2)) for sp in result.plans.values()]


@pytest.fixture(scope="module", params=ROBOTS)
def envelope(request: pytest.FixtureRequest, box_biped_robot: dict[str, object]) -> tuple[str, list, tuple]:
    """(robot, [(stairs, targets per strategy)], its two legs): the paper robot over the envelope
    sample, the real robots on :data:`REAL_STAIRS`."""
    robot = box_biped_robot if request.param == "urdf" else {"name": request.param}
    stairs = ENVELOPE_SAMPLE if request.param == "paper_toe_foot" else REAL_STAIRS
    found = [(s, t) for s in stairs if (t := _targets(robot, *s)) is not None]
    config = parse_request({"robot": robot}).to_config()
    return request.param, found, (config.robot.parameters.leg(1), config.robot.parameters.leg(2))


@pytest.mark.slow
@pytest.mark.parametrize("solver_name", sorted(SOLVERS))
def test_every_solver_stays_on_one_branch_over_the_envelope(envelope: tuple, solver_name: str) -> None:
    robot, found, legs = envelope
    assert len(found) == (len(ENVELOPE_SAMPLE) if robot == "paper_toe_foot" else len(REAL_STAIRS)), found
    solver = make_solver(solver_name)
    closed = make_solver("analytic")
    for turn, (stairs, per_strategy) in enumerate(found):
        for s, both in enumerate(per_strategy):
            for leg, (targets, geometry) in enumerate(zip(both, legs, strict=True), start=1):
                where = (robot, stairs, s, leg)
                rows = _rows(solver_name, targets.shape[0], (s + turn) % len(per_strategy))
                if rows.size == 0:
                    continue
                exact = closed.solve(targets[rows], geometry, leg)
                sol = solver.solve(targets[rows], geometry, leg)
                assert np.all((sol.hip >= HIP_BRANCH[0]) & (sol.hip < HIP_BRANCH[1])), where
                assert np.all((sol.knee >= 0.0) & (sol.knee <= math.pi)), where
                reached = IKSolver.forward(sol.hip, sol.knee, geometry)
                assert np.max(np.linalg.norm(reached - targets[rows], axis=1)) <= ACCURACY[solver_name], where
                # Continuous in time: no jump between neighbouring samples given (at their spacing;
                # at a spacing of 20 a turn would pass this, and the range and branch checks
                # catch it).
                spacing = np.diff(rows)[:, None]
                steps = np.abs(np.diff(np.stack([sol.hip, sol.knee], axis=1), axis=0)) / spacing
                assert steps.max(initial=0.0) <= MAX_STEP, (where, float(steps.max(initial=0.0)))
                # One branch: the closed form's angles, not a turn apart (the per-instant networks'
                # 1e-5 m leaves ~1e-4 rad near a straight knee).
                for mine, theirs in ((sol.hip, exact.hip), (sol.knee, exact.knee)):
                    np.testing.assert_allclose(mine, theirs, rtol=0.0, atol=BRANCH_MATCH, err_msg=str(where))


def test_the_branch_is_half_open_to_the_last_bit() -> None:
    """Rounding gave +pi for the angle just below -pi; every angle must land in [-pi, pi)."""
    angles = np.array([np.nextafter(-math.pi, -4.0), -math.pi, math.pi, np.nextafter(math.pi, 4.0), 7.0, -7.0])
    wrapped = IKSolver.wrap(angles)
    assert np.all((wrapped >= HIP_BRANCH[0]) & (wrapped < HIP_BRANCH[1]))
    np.testing.assert_allclose(np.remainder(wrapped - angles + math.pi, 2 * math.pi) - math.pi, 0.0, atol=1e-12)
