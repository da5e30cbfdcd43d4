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


def test_urdf_export_loads_into_pinocchio_with_identical_kinematics() -> None:
    params = BipedParameters(l1=0.45, l4=0.38, l7=0.06, m5=25.0)
    ours = BipedModel.build(params)
    urdf = pin.buildModelFromXML(to_urdf(params))
    assert pin.computeTotalMass(urdf) == pytest.approx(params.total_mass)
    rng = np.random.default_rng(7)
    names = ["base_x", "H", "torso", "hip1", "K1", "A1", "S1", "hip2", "K2", "A2", "S2"]
    for _ in range(20):
        q = rng.uniform(-2, 2, 11)
        q_urdf = np.zeros(urdf.nq)
        for i, name in enumerate(names):
            q_urdf[urdf.joints[urdf.getJointId(name)].idx_q] = q[i]
        data = urdf.createData()
        pin.framesForwardKinematics(urdf, data, q_urdf)
        mine = ours.points(q[None])[0]
        for i, point in enumerate(POINTS):
            np.testing.assert_allclose(data.oMf[urdf.getFrameId(point)].translation[[0, 2]], mine[i], atol=1e-12)


def test_bad_link_length_names_the_parameter() -> None:
    with pytest.raises(InvalidParameter) as err:
        BipedParameters(l3=0.0)
    assert str(err.value) == "l3: must be in (0, 2] m, got 0.0"
    with pytest.raises(InvalidParameter, match=r"^m2: "):
        BipedParameters(m2=float("nan"))
