"""The swinging foot's pitch held inside its ankle's limits: the clamp of the ankle's angle."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.planning.swing_pitch import ankle_clamp


@pytest.mark.parametrize("bands", [(0.03, 0.15), (0.1, 0.1)])
def test_the_ankle_clamp_is_the_identity_inside_its_bands_and_saturates_smoothly(bands: tuple[float, float]) -> None:
    lo, hi = -0.5, 0.8
    x = np.linspace(-1.5, 2.0, 70001)
    y = ankle_clamp(x, lo, hi, bands)
    inside = (x >= lo + bands[0]) & (x <= hi - bands[1])
    np.testing.assert_array_equal(y[inside], x[inside])
    assert y.min() == pytest.approx(lo + 0.5 * bands[0], abs=1e-12)
    assert y.max() == pytest.approx(hi - 0.5 * bands[1], abs=1e-12)
    assert np.all(np.diff(y) >= 0.0)
    # C2 and more: the curvature changes by a small fraction of its largest between neighbours
    # (a jump in slope or curvature would show as a step of its own size).
    h = x[1] - x[0]
    curvature = np.diff(y, 2) / h**2
    assert np.abs(curvature).max() == pytest.approx(1.875 / min(bands), rel=1e-3)  # the smoothstep's steepest
    assert np.abs(np.diff(curvature)).max() < 1e-2 * np.abs(curvature).max()
