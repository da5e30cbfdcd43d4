"""The double-support pose's closed forms against the planner's own feet."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stairs.planning.full_model import real_ankles
from stairs.planning.planner import planning_context
from stairs.planning.request import parse_request
from stairs.planning.touch_down import front_ankle


@pytest.mark.parametrize(("name", "foot"), [("talos_legs", {}), ("g1", {"theta_l": 0.0}), ("human", {})])
def test_the_front_ankle_is_where_the_planner_lands_the_foot(name: str, foot: dict) -> None:
    """At the touch-down of step 2 (t = 2 t3) the landing foot's real ankle, from the planner's
    feet, relative to the stance foot's ankle and sole, is the closed form's at its pitch."""
    ctx = planning_context(parse_request({"robot": {"name": name}, "foot": foot, "rate_hz": 100}).to_config())
    g, timing = ctx.robot.joint_geometry, ctx.config.timing
    i = round(2 * timing.t3 / ctx.dt)
    feet = ctx.feet
    real = real_ankles(feet.ankle[:, i : i + 1], feet.sole[:, i : i + 1], g.ankle_height)[:, 0]
    front, rear = (0, 1) if real[0, 0] > real[1, 0] else (1, 0)
    assert feet.sole[rear, i] == 0.0  # the stance foot flat
    pitch = float(feet.sole[front, i])
    assert pitch == pytest.approx(ctx.config.foot.landing().theta_b)
    expected = front_ankle(ctx.stairs.rise, ctx.stairs.tread, g, pitch, math)
    np.testing.assert_allclose(real[front] - feet.ankle[rear, i], expected, atol=1e-9)
