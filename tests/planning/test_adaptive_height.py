"""Adaptive initial hip height: the landing toe just reaches the next tread."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.planning.adaptive_height import KNEE_LIMIT, adaptive_pose
from stairs.planning.gait_parameters import FootParameters, Timing
from stairs.planning.planner import PlannerConfig, plan
from stairs.planning.stairs import Stairs
from stairs.planning.swing import lift_off
from stairs.robot.paper_robot import PaperRobot
from stairs.robot.parameters import BipedParameters, LegGeometry

TIMING, FOOT = Timing(), FootParameters()


def _height(thigh: float, shank: float, rise: float) -> float:
    leg = LegGeometry(thigh, shank, 0.12, 0.05)
    return adaptive_pose(Stairs(rise, 0.29, 3, leg.foot), (leg, leg), FOOT, TIMING).height


def test_grows_with_leg_length() -> None:
    heights = [_height(s * 0.4, s * 0.4, 0.17) for s in (0.8, 0.9, 1.0, 1.1, 1.25)]
    assert np.all(np.diff(heights) > 0.0)


def test_falls_with_rise() -> None:
    heights = [_height(0.4, 0.4, rise) for rise in (0.12, 0.15, 0.17, 0.19, 0.21)]
    assert np.all(np.diff(heights) < 0.0)


def test_landing_leg_reaches_its_toe_down_ankle_at_the_knee_limit() -> None:
    leg = LegGeometry(0.4, 0.4, 0.12, 0.05)
    stairs = Stairs(0.17, 0.29, 3, leg.foot)
    pose = adaptive_pose(stairs, (leg, leg), FOOT, TIMING)
    offset = lift_off(np.array([TIMING.t2]), leg, FOOT, TIMING)[0][0]
    hip = stairs.ankle(1) + np.array([pose.forward, pose.height])  # stance on tread 1 at the end of step 2
    touch = stairs.ankle(2) + offset  # leg landing on tread 2, toe on the tread
    assert np.linalg.norm(hip - touch) == pytest.approx(leg.reach_at_knee(KNEE_LIMIT), abs=1e-12)
    assert leg.reach_at_knee(KNEE_LIMIT) < leg.reach


@pytest.mark.slow
def test_longer_legs_plan_higher_hips_end_to_end() -> None:
    low = plan(PlannerConfig(strategies=("brachistochrone",), steps=1, rate_hz=100.0))
    tall = plan(
        PlannerConfig(
            robot=PaperRobot(BipedParameters(l1=0.5, l2=0.5, l3=0.5, l4=0.5)),
            strategies=("brachistochrone",),
            steps=1,
            rate_hz=100.0,
        )
    )
    assert tall.plans["brachistochrone"].pose.height > low.plans["brachistochrone"].pose.height + 0.15
