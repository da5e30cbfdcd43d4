"""The legs' sideways reach as linear rows in the hip's shift: exact, both ways."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.planning.lateral_reach import LateralReach


class _Limits:
    """A leg limit stand-in: ankles at (0, 0), hip at height ``z``, longest leg ``longest``."""

    def __init__(self, z: float, longest: float, n: int) -> None:
        self.ankles = np.zeros((2, n, 2))
        self.hip_z = np.full(n, z)
        self.longest = np.array([longest, longest])


def test_rows_hold_exactly_while_the_hip_ankle_distance_is_under_the_longest() -> None:
    n = 7
    limits = _Limits(0.6, 0.7, n)
    reach = LateralReach(limits, np.zeros(n), np.array([0.01, -0.02]))  # type: ignore[arg-type]
    y = np.linspace(-0.5, 0.5, n)
    for dy in np.linspace(-0.4, 0.4, 17):
        slope, room = reach(y)
        holds = np.all(slope * dy <= room, axis=0)
        shifted = y + dy
        distance = np.sqrt(0.6**2 + (np.array([0.01, -0.02])[:, None] + shifted[None]) ** 2)
        assert holds.tolist() == np.all(distance <= 0.7 - 1e-4 + 1e-12, axis=0).tolist()


def test_a_stretched_leg_leaves_no_sideways_room() -> None:
    limits = _Limits(0.8, 0.7, 3)
    _, room = LateralReach(limits, np.zeros(3), np.zeros(2))(np.zeros(3))  # type: ignore[arg-type]
    assert np.all(room == pytest.approx(0.0))
