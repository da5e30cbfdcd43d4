"""Where a foot touches: its collision geometry's lowest points, flat or on its toe."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from stairs.robot.paper_robot import PaperRobot
from stairs.simulation.foot_contacts import CONTACT_TOLERANCE, MAX_POINTS, FootContacts


@pytest.fixture(scope="module")
def talos() -> tuple[object, FootContacts]:
    from stairs.robot.real_robot import RealRobot

    robot = RealRobot.load("talos_legs")
    return robot, FootContacts.of(robot)


def _kinematics(robot: object, q: np.ndarray) -> pin.Data:
    model = robot.full_model  # type: ignore[attr-defined]
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    return data


def test_a_flat_sole_touches_with_its_flat_face_inside_the_planners_box(talos: tuple) -> None:
    """TALOS standing: the touching points lie on one plane within the tolerance, inside the
    box the planner draws the sole as; the mesh is rounded at the toe, so its flat face ends
    short of the box's front (where the physics issue's toe pivot floats)."""
    robot, feet = talos
    data = _kinematics(robot, robot.neutral())
    for leg in (0, 1):
        points, owners = feet.touching(data, leg)
        assert 3 <= points.shape[0] <= MAX_POINTS
        assert np.ptp(points[:, 2]) <= CONTACT_TOLERANCE
        ankle = data.oMi[int(owners[0])].translation
        forward = points[:, 0] - ankle[0]
        geometry = robot.joint_geometry
        assert forward.min() >= -geometry.foot_back - 1e-9
        assert forward.max() <= geometry.foot_front + 1e-9
        assert forward.max() < geometry.foot_front - 0.005  # the toe's rounding (1.2 cm of TALOS's box)


@pytest.mark.parametrize(("pitch", "side"), [(0.4, 1.0), (-0.4, -1.0)])
def test_a_foot_pitched_onto_its_toe_or_heel_touches_there_along_an_edge(
    talos: tuple, pitch: float, side: float
) -> None:
    robot, feet = talos
    model = robot.full_model
    q = robot.neutral().copy()
    q[model.joints[model.getJointId("leg_left_5_joint")].idx_q] += pitch  # ankle pitch [rad]
    data = _kinematics(robot, q)
    points, owners = feet.touching(data, 0)
    ankle = data.oMi[int(owners[0])].translation
    flat = feet.touching(_kinematics(robot, robot.neutral()), 0)[0]
    assert np.all(side * (points[:, 0] - ankle[0]) > 0.03)  # the toe ahead of the ankle, the heel behind
    assert np.ptp(points[:, 0]) < 0.1 * np.ptp(flat[:, 0])  # an edge across the foot, not its face
    assert np.ptp(points[:, 1]) > 0.5 * np.ptp(flat[:, 1])


def test_the_paper_robots_feet_are_a_foot_and_a_toe_each() -> None:
    robot = PaperRobot()
    feet = FootContacts.of(robot)
    model = robot.full_model
    for leg, names in enumerate((("A1", "S1"), ("A2", "S2"))):
        assert [model.names[j] for j, _ in feet.parts[leg]] == list(names)
    data = _kinematics(robot, pin.neutral(model))
    _, owners = feet.touching(data, 0)
    assert {model.names[int(j)] for j in owners} <= {"A1", "S1"}
