"""The closed-form sagittal CoM against Pinocchio's, on poses the legs reach by their own joints."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from stairs.robot.catalogue import REAL_ROBOTS
from stairs.robot.real_robot import RealRobot


def _pitch_joints(robot: RealRobot, leg: int) -> list[int]:
    """q indices of the leg's hip, knee and ankle pitch joints."""
    model, chain = robot.model, robot.description.legs[leg]
    return [model.joints[model.getJointId(j)].idx_q for j in (chain.hip, chain.knee, chain.ankle)]


@pytest.mark.parametrize("name", list(REAL_ROBOTS))
def test_the_sagittal_com_is_pinocchios_for_any_pitch_of_the_legs(name: str) -> None:
    """Random hip, knee and ankle pitches of both legs within their joint limits, the base at
    rest and upright: the closed form from the segments' positions equals Pinocchio's CoM x
    (the mass model is measured once at the neutral pose, so a pose it was not built from is
    an independent check of the segment frames)."""
    robot = RealRobot.load(name)
    model, mass = robot.model, robot.geometry.mass
    assert mass is not None
    assert mass.total == pytest.approx(pin.computeTotalMass(model), rel=1e-12)
    data = model.createData()
    q0 = robot.neutral()
    pin.framesForwardKinematics(model, data, q0)
    neutral_feet = [data.oMi[model.getJointId(leg.ankle)].rotation.copy() for leg in robot.description.legs]
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(20):
        q = q0.copy()
        for leg in (0, 1):
            for idx in _pitch_joints(robot, leg):
                q[idx] = rng.uniform(model.lowerPositionLimit[idx], model.upperPositionLimit[idx])
        pin.framesForwardKinematics(model, data, q)
        legs = []
        for leg, neutral in zip(robot.description.legs, neutral_feet, strict=True):
            knee, ankle = (data.oMi[model.getJointId(j)].translation[[0, 2]] for j in (leg.knee, leg.ankle))
            turn = data.oMi[model.getJointId(leg.ankle)].rotation @ neutral.T  # R_y(pitch), toes down positive
            legs.append((knee, ankle, float(np.arctan2(turn[0, 2], turn[0, 0]))))
        hip = np.mean(
            [data.oMi[model.getJointId(leg.hip)].translation[[0, 2]] for leg in robot.description.legs], axis=0
        )
        expected = pin.centerOfMass(model, data, q)[0]
        worst = max(worst, abs(mass.com_x(hip, legs) - expected))
    assert worst < 1e-9
