"""The contact forces' QP: the wrench made exactly where it can be, each force in its pyramid."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.simulation.contact_qp import ContactQP

MU = 0.5
WEIGHT = 500.0  # [N]
TOL = 1e-6 * WEIGHT  # [N] DAQP's precision on these problems (its forces weigh 1e-10 against the wrench)


def _sole(x0: float, x1: float, y0: float, y1: float, z: float = 0.0) -> np.ndarray:
    return np.array([[x, y, z] for x in (x0, x1) for y in (y0, y1)])


def _wrench(force: np.ndarray, cop: np.ndarray) -> np.ndarray:
    """A force [N] through the point ``cop`` [m]: its moment about the origin."""
    return np.concatenate([force, np.cross(cop, force)])


def _assert_in_pyramids(forces: np.ndarray) -> None:
    assert np.all(forces[:, 2] >= -TOL)
    assert np.all(np.abs(forces[:, :2]) <= MU * forces[:, 2:3] + TOL)


@pytest.mark.parametrize("cop", [(0.0, 0.0, 0.0), (0.09, -0.04, 0.0), (-0.11, 0.05, 0.0)])
def test_a_wrench_inside_the_sole_is_made_exactly(cop: tuple[float, float, float]) -> None:
    points = _sole(-0.12, 0.10, -0.06, 0.06)
    wrench = _wrench(np.array([30.0, -20.0, WEIGHT]), np.array(cop))
    split = ContactQP(MU).split(points, wrench)
    np.testing.assert_allclose(split.missing, 0.0, atol=TOL)
    np.testing.assert_allclose(split.forces.sum(axis=0), wrench[:3], atol=TOL)
    np.testing.assert_allclose(np.cross(points, split.forces).sum(axis=0), wrench[3:], atol=TOL)
    _assert_in_pyramids(split.forces)


def test_two_soles_on_two_treads_share_a_centre_of_pressure_between_them() -> None:
    rear, front = _sole(-0.1, 0.1, 0.0, 0.1), _sole(0.2, 0.4, -0.1, 0.0, z=-0.15)
    points = np.concatenate([rear, front])
    wrench = _wrench(np.array([0.0, 0.0, WEIGHT]), np.array([0.15, 0.0, 0.0]))
    split = ContactQP(MU).split(points, wrench)
    np.testing.assert_allclose(split.missing, 0.0, atol=TOL)
    assert split.forces[:4, 2].sum() > 0.1 * WEIGHT  # each foot carries a share
    assert split.forces[4:, 2].sum() > 0.1 * WEIGHT


def test_a_sole_away_from_the_origin_lacks_only_the_moment_not_a_force() -> None:
    """Pressure 1 cm past the toe of a sole 3 m from the origin: all the weight can still be
    carried, what is missing is a moment (the weight over about the centimetre), and not a force
    weighed by its distance from the origin."""
    points = _sole(2.9, 3.1, -0.05, 0.05)
    wrench = _wrench(np.array([0.0, 0.0, WEIGHT]), np.array([3.11, 0.0, 0.0]))
    split = ContactQP(MU).split(points, wrench)
    assert np.linalg.norm(split.missing[:3]) < 1e-3 * WEIGHT
    assert 0.5 * WEIGHT * 0.01 < np.linalg.norm(split.missing[3:]) <= WEIGHT * 0.01 * 1.0001


def test_a_centre_of_pressure_past_the_toe_needs_outside_help_of_the_moment_it_lacks() -> None:
    """1 cm past the toe: the forces can put the pressure at the toe edge at most, so the
    missing wrench is the weight's moment over that centimetre (within the QP's small force
    weight)."""
    points = _sole(-0.1, 0.1, -0.05, 0.05)
    wrench = _wrench(np.array([0.0, 0.0, WEIGHT]), np.array([0.11, 0.0, 0.0]))
    split = ContactQP(MU).split(points, wrench)
    _assert_in_pyramids(split.forces)
    # Equality holds with the missing part: forces + missing = asked.
    np.testing.assert_allclose(split.forces.sum(axis=0) + split.missing[:3], wrench[:3], atol=TOL)
    # The missing moment is about the points' centroid: what the asked one is about it.
    about_centre = wrench[3:] - np.cross(split.centre, wrench[:3])
    np.testing.assert_allclose(
        np.cross(points - split.centre, split.forces).sum(axis=0) + split.missing[3:], about_centre, atol=TOL
    )
    assert np.linalg.norm(split.missing) > 1.0  # no longer made: help is needed
    lacking = WEIGHT * 0.01  # [N m] about the toe edge
    assert np.linalg.norm(split.missing) <= lacking * 1.0001


def test_a_horizontal_force_beyond_friction_is_missing_by_its_excess() -> None:
    points = _sole(-0.1, 0.1, -0.05, 0.05)
    wrench = _wrench(np.array([0.7 * WEIGHT, 0.0, WEIGHT]), np.zeros(3))
    split = ContactQP(MU).split(points, wrench)
    _assert_in_pyramids(split.forces)
    excess = (0.7 - MU) * WEIGHT
    # The nearest wrench the pyramids make: the asked force projected on the cone's face.
    assert np.linalg.norm(split.missing) == pytest.approx(excess / np.sqrt(1 + MU**2), rel=1e-6)


def test_no_contact_leaves_the_whole_wrench_missing() -> None:
    wrench = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    split = ContactQP(MU).split(np.zeros((0, 3)), wrench)
    np.testing.assert_array_equal(split.missing, wrench)
    assert split.forces.shape == (0, 3)
