"""Real bipeds of example-robot-data: loading and the sagittal geometry derived from them."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from stairs.exceptions import InvalidRobotModel
from stairs.robot.catalogue import REAL_ROBOTS, ROBOT_NAMES
from stairs.robot.real_robot import RealRobot
from stairs.robot.robot_description import LegChain, RobotDescription

EXAMPLES = Path(__file__).resolve().parents[2] / "docs" / "examples"


@pytest.mark.parametrize("name", list(REAL_ROBOTS))
def test_geometry_is_the_models_own_forward_kinematics(name: str) -> None:
    robot = RealRobot.load(name)
    model, g = robot.model, robot.geometry
    data = model.createData()
    q = pin.neutral(model)
    # Independent of the derivation: bend the knee and check the thigh and shank lengths as
    # distances that stay constant, from a second FK of a different pose.
    leg = robot.description.legs[0]
    q[model.joints[model.getJointId(leg.knee)].idx_q] = 0.5 * g.knee_limit
    pin.forwardKinematics(model, data, q)
    hip, knee, ankle = (data.oMi[model.getJointId(j)].translation for j in (leg.hip, leg.knee, leg.ankle))
    assert np.linalg.norm((knee - hip)[[0, 2]]) == pytest.approx(g.thigh, abs=1e-6)
    assert np.linalg.norm((ankle - knee)[[0, 2]]) == pytest.approx(g.shank, abs=1e-6)
    # Standing straight the hip is the leg plus the ankle height above the soles.
    assert g.hip_height_max == pytest.approx(g.thigh + g.shank + g.ankle_height, abs=2e-3)
    assert 0.0 < g.ankle_height < 0.15
    assert 0.05 < g.foot_front < 0.25
    assert g.hip_height_min < g.hip_height_max
    assert g.leg_y[0] > 0.0 > g.leg_y[1]  # leg 1 is the left leg


@pytest.mark.parametrize("name", list(REAL_ROBOTS))
def test_planar_parameters_follow_the_geometry(name: str) -> None:
    robot = RealRobot.load(name)
    p, g = robot.parameters, robot.geometry
    assert (p.l1, p.l3) == (g.thigh, g.thigh)
    assert p.l2 == pytest.approx(g.shank + g.ankle_height)
    assert p.l6 + p.l7 == pytest.approx(g.foot_front)
    # The segment masses add up to the model's mass.
    assert p.total_mass == pytest.approx(pin.computeTotalMass(robot.model), rel=1e-9)


def test_the_robots_differ_in_size() -> None:
    legs = sorted(RealRobot.load(n).geometry.thigh + RealRobot.load(n).geometry.shank for n in REAL_ROBOTS)
    assert len(legs) >= 3
    assert legs[-1] - legs[0] > 0.05


def test_unknown_robot_lists_the_choices() -> None:
    with pytest.raises(InvalidRobotModel) as err:
        RealRobot.load("atlas")
    assert str(err.value) == "name: unknown robot 'atlas'; valid choices: talos_legs, romeo, g1, human"
    assert err.value.choices == tuple(REAL_ROBOTS)
    assert ROBOT_NAMES == ("paper_toe_foot", "talos_legs", "romeo", "g1", "human", "urdf")


@pytest.mark.parametrize("name", list(REAL_ROBOTS))
def test_the_crouch_flexes_every_leg_the_human_way(name: str) -> None:
    # The flexion signs come from FK; check their effect, on each leg: the knee ahead of the hip,
    # the ankle behind the knee, and the toes lifted relative to the shank (dorsiflexion).
    from stairs.robot.whole_body_ik import WholeBodyIK

    robot = RealRobot.load(name)
    model, data = robot.model, robot.model.createData()
    q = WholeBodyIK(robot).crouch()
    pin.framesForwardKinematics(model, data, q)
    for leg, chain in enumerate(robot.description.legs):
        hip, knee, ankle = (data.oMi[model.getJointId(j)].translation for j in (chain.hip, chain.knee, chain.ankle))
        assert knee[0] > hip[0] + 0.01
        assert ankle[0] < knee[0] - 0.01
        shank = (knee - ankle)[[0, 2]]
        toes = data.oMf[robot.sole_ids[leg]].rotation @ np.linalg.solve(_neutral_sole(robot, leg), [1.0, 0, 0])
        # Angle from the toes' direction to the shank: under pi/2 once the ankle dorsiflexes.
        cos = float(np.dot(toes[[0, 2]], shank) / np.linalg.norm(toes[[0, 2]]) / np.linalg.norm(shank))
        assert cos > 0.05


def _neutral_sole(robot: RealRobot, leg: int) -> np.ndarray:
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, robot.neutral())
    return np.array(data.oMf[robot.sole_ids[leg]].rotation)


def _box_description() -> RobotDescription:
    legs = json.loads((EXAMPLES / "box_biped_legs.json").read_text())
    left, right = (LegChain(tuple(g["joints"]), g["hip"], g["knee"], g["ankle"], g["sole"]) for g in legs)
    return RobotDescription("urdf", "the box biped", (left, right), toe_off=0.5)


def test_a_urdf_robot_measures_what_its_urdf_was_built_with() -> None:
    """The box biped's numbers, as its file's comment states them (thigh and shank 0.36 m, ankle
    0.065 m above the sole, foot 0.16 m ahead of and 0.06 m behind the ankle, hips 0.2 m apart)."""
    robot = RealRobot.from_urdf((EXAMPLES / "box_biped.urdf").read_text(), _box_description())
    g = robot.geometry
    assert (g.thigh, g.shank) == (pytest.approx(0.36, abs=1e-12), pytest.approx(0.36, abs=1e-12))
    assert g.ankle_height == pytest.approx(0.065, abs=1e-12)
    assert (g.foot_front, g.foot_back) == (pytest.approx(0.16, abs=1e-12), pytest.approx(0.06, abs=1e-12))
    assert g.leg_y == (pytest.approx(0.1), pytest.approx(-0.1))
    assert g.hip_height_max == pytest.approx(0.36 + 0.36 + 0.065, abs=1e-12)
    assert g.knee_limit == 2.4
    assert (g.ankle_dorsiflexion, g.ankle_plantarflexion) == (1.2, 0.9)  # its toes lift with negative pitch
    assert robot.flexion == ((-1.0, 1.0, -1.0), (-1.0, 1.0, -1.0))
    assert robot.masses == pytest.approx({"thigh": 5.0, "shank": 2.5, "foot": 0.8, "torso": 16.0})
    assert pin.computeTotalMass(robot.model) == pytest.approx(32.6)
    p = robot.parameters
    assert (p.l2, p.l6 + p.l7) == (pytest.approx(0.425), pytest.approx(0.16))
    assert robot.model.joints[1].nq == 7  # on a free-flying base, as the catalogue's robots
    assert robot.urdf_path is None
    assert robot.urdf_text is not None


@pytest.mark.parametrize(
    ("change", "part", "reason"),
    [
        ({"knee": "left_kneee"}, "legs.0.knee", "'left_kneee' is not one of the leg's joints"),
        ({"joints": ["left_hip_yaw", "left_hip_pitch"]}, "legs.0.joints.1", "joint 'left_hip_pitch' is not a child"),
        ({"sole": "left_toe"}, "legs.0.sole", "the model has no frame 'left_toe'"),
        ({"joints": ["left_hip_yaw", "nope"]}, "legs.0.joints.1", "the model has no joint 'nope'"),
    ],
)
def test_legs_that_do_not_fit_the_urdf_name_their_part(change: dict[str, object], part: str, reason: str) -> None:
    d = _box_description()
    left = d.legs[0]
    fields = {"joints": left.joints, "hip": left.hip, "knee": left.knee, "ankle": left.ankle, "sole": left.sole}
    fields.update({k: tuple(v) if isinstance(v, list) else v for k, v in change.items()})
    if "joints" in change:
        fields.update(hip=fields["joints"][0], knee=fields["joints"][0], ankle=fields["joints"][0])
    bad = RobotDescription(d.name, d.summary, (LegChain(**fields), d.legs[1]), d.toe_off)  # type: ignore[arg-type]
    with pytest.raises(InvalidRobotModel) as err:
        RealRobot.from_urdf((EXAMPLES / "box_biped.urdf").read_text(), bad)
    assert err.value.part == part
    assert err.value.reason.startswith(reason)
    if part != "legs.0.joints.1" or "no joint" in reason:
        assert err.value.choices  # the valid names come with it


def test_a_foot_with_only_mesh_geometry_is_refused_by_name() -> None:
    text = (EXAMPLES / "box_biped.urdf").read_text()
    text = text.replace('<box size="0.22 0.1 0.03"/>', '<mesh filename="foot.stl"/>', 2)  # the left foot's
    with pytest.raises(InvalidRobotModel) as err:
        RealRobot.from_urdf(text, _box_description())
    assert str(err.value) == (
        "legs.0.joints: the foot joint 'left_ankle_roll' carries no geometry (a box, cylinder or sphere; a "
        "request's URDF has its meshes left out)"
    )


def test_pinocchio_refusing_the_urdf_is_a_urdf_error() -> None:
    text = (EXAMPLES / "box_biped.urdf").read_text().replace('<parent link="left_thigh"/>', '<parent link="nowhere"/>')
    with pytest.raises(InvalidRobotModel) as err:
        RealRobot.from_urdf(text, _box_description())
    assert err.value.part == "urdf"
    assert err.value.reason.startswith("Pinocchio cannot read it")


def _with_left(**change: object) -> RobotDescription:
    d = _box_description()
    left = d.legs[0]
    fields = {"joints": left.joints, "hip": left.hip, "knee": left.knee, "ankle": left.ankle, "sole": left.sole}
    fields.update(change)
    return RobotDescription(d.name, d.summary, (LegChain(**fields), d.legs[1]), d.toe_off)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("description", "part", "reason"),
    [
        (lambda: _with_left(hip="left_ankle_pitch", ankle="left_hip_pitch"), "legs.0",
         "the hip, knee and ankle must follow each other down the leg"),
        (lambda: _with_left(sole="right_sole"), "legs.0.sole", "frame 'right_sole' is not on the foot"),
        (lambda: _with_left(sole="pelvis"), "legs.0.sole", "frame 'pelvis' is not on the foot"),
        (lambda: RobotDescription("urdf", "", (_box_description().legs[0],) * 2, 0.5), "legs.1.joints",
         "the legs share joints"),
    ],
)  # fmt: skip
def test_legs_that_make_no_biped_are_refused(description: object, part: str, reason: str) -> None:
    with pytest.raises(InvalidRobotModel) as err:
        RealRobot.from_urdf((EXAMPLES / "box_biped.urdf").read_text(), description())  # type: ignore[operator]
    assert err.value.part == part
    assert err.value.reason.startswith(reason)


def test_a_prismatic_knee_unbounded_joint_or_bad_mass_is_refused_by_part() -> None:
    text = (EXAMPLES / "box_biped.urdf").read_text()
    prismatic = text.replace('<joint name="left_knee" type="revolute">', '<joint name="left_knee" type="prismatic">')
    with pytest.raises(InvalidRobotModel) as err:
        RealRobot.from_urdf(prismatic, _box_description())
    assert (err.value.part, err.value.reason) == (
        "legs.0.joints.3",
        "joint 'left_knee' is not a revolute 1-DoF joint (JointModelPY)",
    )
    unbounded = text.replace('<limit lower="0" upper="2.4"', '<limit lower="0" upper="1e308"', 1)
    with pytest.raises(InvalidRobotModel) as err:
        RealRobot.from_urdf(unbounded, _box_description())
    assert err.value.part == "legs.0.joints.3"
    assert "needs finite limits within 10 rad" in err.value.reason
    massless = text.replace('<mass value="16"/>', '<mass value="-5"/>')
    with pytest.raises(InvalidRobotModel) as err:
        RealRobot.from_urdf(massless, _box_description())
    assert err.value.part == "urdf"
    assert err.value.reason.startswith("the planar biped measured from it has m5 = ")
