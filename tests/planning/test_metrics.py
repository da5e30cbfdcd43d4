"""Support polygon of the feet in contact."""

from __future__ import annotations

import numpy as np

from stairs.planning.feet import AIRBORNE, FLAT, SOLE_PIVOT, TOE_PIVOT
from stairs.planning.metrics import support_interval


def _points() -> dict[str, np.ndarray]:
    # Foot 1: A at 0.0, S at 0.1, T at 0.15; foot 2 one tread ahead.
    pts = {}
    for leg, x in ((1, 0.0), (2, 0.29)):
        for name, dx in (("A", 0.0), ("S", 0.1), ("T", 0.15)):
            pts[f"{name}{leg}"] = np.tile([x + dx, 0.0], (4, 1))
    return pts


def test_a_flat_real_foot_supports_from_its_heel_the_paper_foot_from_its_ankle() -> None:
    contact = np.array([[FLAT, SOLE_PIVOT, TOE_PIVOT, FLAT], [AIRBORNE] * 4])
    lo, hi = support_interval(_points(), contact)
    np.testing.assert_allclose(lo, [0.0, 0.1, 0.15, 0.0])
    lo, hi = support_interval(_points(), contact, heel=0.06)
    np.testing.assert_allclose(lo, [-0.06, 0.1, 0.15, -0.06])  # the heel only counts when flat
    np.testing.assert_allclose(hi, 0.15)
    both = np.array([[TOE_PIVOT] * 4, [FLAT] * 4])
    lo, hi = support_interval(_points(), both, heel=0.06)
    np.testing.assert_allclose(lo, 0.15)  # the rear toe tip, ahead of the front heel at 0.23
    np.testing.assert_allclose(hi, 0.44)
