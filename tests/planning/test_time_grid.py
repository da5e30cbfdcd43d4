"""The sample grid: one rule for the planner, its caps and the service's limits."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from stairs.planning.gait_parameters import Timing
from stairs.planning.planner import planning_context
from stairs.planning.request import parse_request
from stairs.planning.time_grid import descent_duration, sample_count, sample_times
from stairs.service.limits import ServiceLimits


@settings(max_examples=200, deadline=None)
@given(
    steps=st.integers(1, 20),
    t2=st.floats(0.2, 3.0),
    swing=st.floats(0.2, 3.0),
    rate=st.floats(10.0, 2000.0),
)
def test_the_grid_spans_the_descent_at_the_rate(steps: int, t2: float, swing: float, rate: float) -> None:
    timing = Timing(t1=0.4 * t2, tp=0.6 * t2, t2=t2, t_stop=t2 + 0.8 * swing, t3=t2 + swing)
    t = sample_times(steps, timing, rate)
    assert t.size == sample_count(steps, timing, rate)
    assert t[0] == 0.0
    np.testing.assert_allclose(np.diff(t), 1.0 / rate, rtol=1e-9)
    # The last sample is the descent's end, to the nearest sample.
    assert abs(t[-1] - descent_duration(steps, timing)) <= 0.5 / rate + 1e-9


def test_the_service_counts_the_samples_the_planner_plans() -> None:
    # 2.624 s of descent at 30 Hz is 78.72 sample spacings: the planner rounds to 79 (80
    # samples), and so must the limits: a floor would count 79.
    data = {"stairs": {"steps": 1}, "timing": {"t1": 0.2, "tp": 0.4, "t2": 0.6, "t_stop": 0.812, "t3": 1.012},
            "rate_hz": 30, "strategies": ["circular", "virtual_slope"]}  # fmt: skip
    request = parse_request(data)
    ctx = planning_context(request.to_config())
    assert ServiceLimits.duration(request) == descent_duration(1, ctx.config.timing)
    assert ctx.t.size == 80
    assert ServiceLimits.samples(request) == ctx.t.size * 2
