"""The contact wrench inside the cone of the feet's friction cones: the planner's faces against an exact test."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.planning.contact_cone import cone_slack, contact_points
from stairs.planning.contact_forces import FRICTION, ContactForces
from stairs.planning.feet import AIRBORNE
from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from tests.planning.exact_cone import contact_points as exact_points
from tests.planning.exact_cone import in_cone


def test_the_exact_cone_test_tells_a_standing_robot_from_one_outside_its_feet() -> None:
    """The test helper the balanced plans are checked with (tests/planning/exact_cone.py):
    its weight over a flat foot is held, a hair beyond the heel or toe is not, a push past the
    friction is not; two feet on two treads hold what neither holds alone."""
    weight, heel, toe = 300.0, (-0.1, 0.0), (0.1, 0.0)
    for x, held in ((0.0, True), (0.099, True), (0.101, False), (-0.101, False)):
        assert in_cone(np.array([0.0, weight, -x * weight]), [heel, toe], FRICTION) is held
    assert in_cone(np.array([0.4 * weight, weight, 0.0]), [heel, toe], FRICTION)
    assert not in_cone(np.array([0.6 * weight, weight, 0.0]), [heel, toe], FRICTION)
    # the CoM over the gap between a foot on a tread and one on the tread below, ahead
    upper, lower = [(-0.1, 0.0), (0.1, 0.0)], [(0.19, -0.17), (0.39, -0.17)]
    gap = np.array([0.0, weight, -0.15 * weight])
    assert not in_cone(gap, upper, FRICTION)
    assert not in_cone(gap, lower, FRICTION)
    assert in_cone(gap, upper + lower, FRICTION)


@pytest.mark.slow
def test_the_planners_cone_agrees_with_the_exact_test_where_feet_stand_on_two_treads() -> None:
    """TALOS's one-mass plan (its full model's ZMP leaves its feet): the planner's vectorised
    cone test (the faces of the cone) and the test helper's (Caratheodory's least squares) give
    the same verdict at every tenth sample with both feet down, some of them outside; the plan
    is answered with the warning naming the first, worst such sample."""
    request = {"robot": {"name": "talos_legs"}, "strategies": ["circular"], "balance": "lipm", "rate_hz": 200}
    result = plan(parse_request(request | {"outputs": {"configuration": True}}).to_config())
    sp, contact = result.plans["circular"], result.feet.contact
    forces = ContactForces.of(result.robot.full_model, sp.configuration, sp.t)
    rows = np.flatnonzero(np.all(contact != AIRBORNE, axis=0))[::10]
    found, used = contact_points({k: v[rows] for k, v in sp.points.items()}, contact[:, rows], result.robot.heel, 0.0)
    slack = cone_slack(forces.planar[rows], found, used, FRICTION)
    exact = [
        in_cone(forces.planar[i], exact_points(sp.points, contact, result.robot.heel, i, 0.0), FRICTION) for i in rows
    ]
    assert list(slack >= -1e-9) == exact
    assert 0 < int(np.sum(slack < 0.0)) < rows.size  # both verdicts are there
    unheld = forces.unheld("circular", sp.t, sp.points, contact, result.robot.heel)
    assert unheld is not None
    assert unheld.constraint == "contact wrench cone"
    assert f"circular: the contact force leaves its bounds: {unheld.what}" in result.warnings


def test_the_planners_faces_give_the_same_verdicts_on_the_same_cases() -> None:
    """cone_slack on the cases above, four contacts a sample (unused ones masked)."""
    weight = 300.0
    cases = [  # wrench, contacts, held
        ((0.0, weight, -0.099 * weight), [(-0.1, 0.0), (0.1, 0.0)], True),
        ((0.0, weight, -0.101 * weight), [(-0.1, 0.0), (0.1, 0.0)], False),
        ((0.6 * weight, weight, 0.0), [(-0.1, 0.0), (0.1, 0.0)], False),
        ((0.0, weight, -0.15 * weight), [(-0.1, 0.0), (0.1, 0.0)], False),
        ((0.0, weight, -0.15 * weight), [(-0.1, 0.0), (0.1, 0.0), (0.19, -0.17), (0.39, -0.17)], True),
        ((0.0, weight, -0.15 * weight), [(-0.1, 0.0), (0.1, 0.0), (0.39, -0.17)], True),
        # where the lower sole's height counts (horizontal forces: a projection onto one plane
        # would refuse the first and hold the second)
        ((30.0, weight, 27.9), [(-0.1, 0.0), (0.1, 0.0), (0.19, -0.17), (0.39, -0.17)], True),
        ((-30.0, weight, -114.9), [(-0.1, 0.0), (0.1, 0.0), (0.19, -0.17), (0.39, -0.17)], False),
        # contacts at one point: a flat cone, no verdict
        ((0.0, weight, 0.0), [(0.0, 0.0), (0.0, 0.0)], None),
    ]
    contacts = np.zeros((len(cases), 4, 2))
    used = np.zeros((len(cases), 4), dtype=bool)
    for k, (_, points, _) in enumerate(cases):
        contacts[k, : len(points)] = points
        used[k, : len(points)] = True
    wrench = np.array([c[0] for c in cases])
    slack = cone_slack(wrench, contacts, used, FRICTION)
    assert list(slack >= 0.0) == [c[2] is True for c in cases]
    assert slack[-1] == -np.inf
    assert all(in_cone(np.array(c[0]), c[1], FRICTION) is c[2] for c in cases[:-1])
    # the world origin does not matter: the same feet and wrench 3 m further on
    moved = contacts + np.array([3.0, 0.0])
    shifted = wrench.copy()
    shifted[:, 2] -= 3.0 * wrench[:, 1]  # the forces moved by d = (3, 0): n_y + (d_z f_x - d_x f_z)
    np.testing.assert_allclose(cone_slack(shifted, moved, used, FRICTION)[:-1], slack[:-1], atol=1e-12)
    single = cone_slack(wrench[:1], contacts[:1], np.array([[True, False, False, False]]), FRICTION)
    assert single[0] == -np.inf  # one contact: a wedge, no faces


@pytest.mark.slow
def test_the_contacts_are_the_exact_tests_at_every_sample() -> None:
    """The planner's contact points (vectorised) against the test helper's, at every sample of
    the paper robot's plan (its feet turn about S) and of TALOS's (flat, with a heel)."""
    for request in ({}, {"robot": {"name": "talos_legs"}}):
        result = plan(parse_request({**request, "strategies": ["circular"], "rate_hz": 100}).to_config())
        sp, contact, heel = result.plans["circular"], result.feet.contact, result.robot.heel
        found, used = contact_points(sp.points, contact, heel, 0.01)
        for i in range(sp.t.size):
            expected = exact_points(sp.points, contact, heel, i, 0.01)
            assert [tuple(p) for p in found[i][used[i]]] == [tuple(p) for p in expected]
