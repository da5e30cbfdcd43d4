"""Pinocchio model of the paper's biped: forward kinematics against eq. 1-2 and 26-27."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stairs.exceptions import InvalidParameter
from stairs.robot import POINTS, BipedModel, BipedParameters, to_urdf
from stairs.robot.model import JOINT_NAMES

angles = st.floats(-math.pi, math.pi, allow_nan=False)
lengths = st.floats(0.05, 1.0)


def _paper_points(hip: np.ndarray, th: np.ndarray, p: BipedParameters) -> dict[str, np.ndarray]:
    """Points from the paper's formulas, written out independently of the model."""

    def down(angle: float, length: float) -> np.ndarray:
        return length * np.array([math.cos(angle), -math.sin(angle)])

    out = {"H": hip, "U": hip + np.array([p.l5 * math.cos(th[4]), p.l5 * math.sin(th[4])])}
    for leg, (a, b, s, t, lt, ls, la, lo) in {
        1: (0, 1, 5, 6, p.l1, p.l2, p.l6, p.l7),
        2: (2, 3, 7, 8, p.l3, p.l4, p.l8, p.l9),
    }.items():
        knee = hip + down(th[a], lt)
        ankle = knee + down(th[a] + th[b], ls)  # eq. 26-27
        sole = ankle + down(th[s], la)  # eq. 1-2, absolute foot link angles
        out[f"K{leg}"], out[f"A{leg}"], out[f"S{leg}"] = knee, ankle, sole
        out[f"T{leg}"] = sole + down(th[t], lo)
    return out


@settings(max_examples=60, deadline=None)
@given(st.lists(angles, min_size=9, max_size=9), st.floats(-2, 2), st.floats(-2, 2))
def test_forward_kinematics_matches_paper_equations(th: list[float], x: float, z: float) -> None:
    model = BipedModel.build()
    joints = np.array([th])
    hip = np.array([[x, z]])
    got = model.points(model.configuration(hip, joints))[0]
    want = _paper_points(hip[0], np.array(th), model.parameters)
    for i, name in enumerate(POINTS):
        np.testing.assert_allclose(got[i], want[name], atol=1e-12, err_msg=name)


@settings(max_examples=30, deadline=None)
@given(st.lists(lengths, min_size=9, max_size=9), st.lists(angles, min_size=9, max_size=9))
def test_link_lengths_are_the_parameters(ls: list[float], th: list[float]) -> None:
    params = BipedParameters(**{f"l{i + 1}": v for i, v in enumerate(ls)})
    model = BipedModel.build(params)
    pts = dict(zip(POINTS, model.points(model.configuration(np.zeros((1, 2)), np.array([th])))[0], strict=True))
    pairs = {
        "l1": ("H", "K1"), "l2": ("K1", "A1"), "l6": ("A1", "S1"), "l7": ("S1", "T1"),
        "l3": ("H", "K2"), "l4": ("K2", "A2"), "l8": ("A2", "S2"), "l9": ("S2", "T2"), "l5": ("H", "U"),
    }  # fmt: skip
    for name, (a, b) in pairs.items():
        assert np.linalg.norm(pts[a] - pts[b]) == pytest.approx(getattr(params, name), abs=1e-12), name


def test_total_mass_is_the_sum_of_table_one() -> None:
    model = BipedModel.build()
    assert pin.computeTotalMass(model.model) == pytest.approx(
        sum(getattr(model.parameters, f"m{i}") for i in range(1, 10))
    )
    assert model.parameters.total_mass == pytest.approx(51.7)


def test_the_model_is_its_urdf_with_thin_rod_links() -> None:
    """One description: the model is Pinocchio's reading of ``to_urdf``, and every link is a
    thin rod (mass, centre at mid-length, I = m l^2 / 12 across it), written out here."""
    params = BipedParameters(l1=0.45, l4=0.38, l7=0.06, m5=25.0)
    ours = BipedModel.build(params)
    urdf = pin.buildModelFromXML(to_urdf(params))
    assert [urdf.names[j] for j in range(urdf.njoints)] == list(ours.model.names)
    assert [f.name for f in urdf.frames] == [f.name for f in ours.model.frames]
    rods = {
        "torso": (params.m5, params.l5, 2),
        "hip1": (params.m1, params.l1, 0), "K1": (params.m2, params.l2, 0),
        "A1": (params.m6, params.l6, 0), "S1": (params.m7, params.l7, 0),
        "hip2": (params.m3, params.l3, 0), "K2": (params.m4, params.l4, 0),
        "A2": (params.m8, params.l8, 0), "S2": (params.m9, params.l9, 0),
    }  # fmt: skip
    for joint, (mass, length, axis) in rods.items():
        inertia = ours.model.inertias[ours.model.getJointId(joint)]
        assert inertia.mass == pytest.approx(mass), joint
        lever = np.zeros(3)
        lever[axis] = 0.5 * length
        np.testing.assert_allclose(inertia.lever, lever, atol=1e-12, err_msg=joint)
        across = [k for k in range(3) if k != axis]
        np.testing.assert_allclose(np.diag(inertia.inertia)[across], mass * length**2 / 12.0, rtol=1e-9)
    for joint in ("base_x", "H"):
        assert ours.model.inertias[ours.model.getJointId(joint)].mass == 0.0


def test_configuration_columns_follow_the_joint_names() -> None:
    model = BipedModel.build()
    th = np.arange(1.0, 10.0) / 10.0
    q = model.configuration(np.array([[0.3, 0.9]]), th[None])[0]
    by_name = {name: q[model.model.joints[model.model.getJointId(name)].idx_q] for name in JOINT_NAMES}
    assert by_name["base_x"] == 0.3
    assert by_name["H"] == 0.9
    assert by_name["torso"] == pytest.approx(0.5 * math.pi - th[4])
    assert by_name["K2"] == th[3]
    assert by_name["S1"] == pytest.approx(th[6] - th[5])


def test_bad_link_length_names_the_parameter() -> None:
    with pytest.raises(InvalidParameter) as err:
        BipedParameters(l3=0.0)
    assert str(err.value) == "l3: must be in (0, 2] m, got 0.0"
    with pytest.raises(InvalidParameter, match=r"^m2: "):
        BipedParameters(m2=float("nan"))


@settings(max_examples=20, deadline=None)
@given(st.lists(lengths, min_size=9, max_size=9), st.integers(0, 2**32 - 1))
def test_batched_points_equal_pinocchio_frame_by_frame(ls: list[float], seed: int) -> None:
    """All samples at once in numpy, against Pinocchio's own framesForwardKinematics per sample."""
    model = BipedModel.build(BipedParameters(**{f"l{i + 1}": v for i, v in enumerate(ls)}))
    q = np.random.default_rng(seed).uniform(-4.0, 4.0, (50, model.model.nq))
    batched = model.points(q)
    data = model.model.createData()
    for i in range(q.shape[0]):
        pin.framesForwardKinematics(model.model, data, q[i])
        for k, fid in enumerate(model.frame_ids):
            np.testing.assert_allclose(batched[i, k], data.oMf[fid].translation[[0, 2]], atol=1e-12)
