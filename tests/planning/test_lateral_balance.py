"""The lateral balance: a 3-D robot's hip sways over its stance sole, and its plan holds in 3-D."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.planning.balance import BALANCE_MARGIN
from stairs.planning.full_model import multibody_zmp_xy
from stairs.planning.plan_result import Plan
from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.simulation.checks.contact_wrench import HELP_TOLERANCE
from stairs.simulation.physics_report import PhysicsReport
from tests.planning.centroidal_zmp import centroidal_zmp, centroidal_zmp_y

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def talos_3d() -> Plan:
    """TALOS on the default stairs balanced in 3-D, at 200 Hz, one strategy."""
    request = {
        "robot": {"name": "talos_legs"}, "rate_hz": 200.0, "strategies": ["brachistochrone"], "balance": "multibody_3d",
    }  # fmt: skip
    return plan(parse_request(request).to_config())


def test_the_multibody_zmp_recomputed_from_the_configuration_is_a_centimetre_inside_the_soles(
    talos_3d: Plan,
) -> None:
    """The 3-D checks, independent of the balance (contact points from the collision meshes,
    a contact QP per sample): the ZMP of the returned motion is at least BALANCE_MARGIN inside
    the hull of the touching points at every sample checked, and no sample needs outside help;
    without the sway the same stairs needed 4-5 % of the weight from outside."""
    sp = talos_3d.plans["brachistochrone"]
    report = PhysicsReport.of(talos_3d.robot, sp.configuration, sp.t, talos_3d.feet.contact, talos_3d.stairs)
    d = report.dynamics
    assert float(d.support_margin.min()) >= BALANCE_MARGIN - 1e-4
    assert float(d.help_ratio.max()) <= HELP_TOLERANCE
    assert float(d.torque_ratio.max()) <= 1.0


def test_the_hip_sways_over_each_stance_sole_and_rests_at_both_ends(talos_3d: Plan) -> None:
    sp = talos_3d.plans["brachistochrone"]
    y = sp.configuration[:, 1]
    sole_y = talos_3d.robot.geometry.leg_y
    # Single support: the hip is on the stance sole's side of the middle.
    stance_1 = (talos_3d.feet.contact[0] == 0) & (talos_3d.feet.contact[1] == 3)
    stance_2 = (talos_3d.feet.contact[1] == 0) & (talos_3d.feet.contact[0] == 3)
    assert np.all(np.sign(y[stance_1]) == np.sign(sole_y[0]))
    assert np.all(np.sign(y[stance_2]) == np.sign(sole_y[1]))
    assert float(np.abs(y).max()) > 0.03
    # At rest to third order: in the spline's last knot interval the sway is c tau^3, tau the
    # time to the end, so it grows eightfold from one sample to two (and likewise at the start).
    for ends in (y[[0, 1, 2]], y[[-1, -2, -3]]):
        assert abs(ends[0]) < 1e-9
        assert ends[2] == pytest.approx(8.0 * ends[1], rel=1e-6)


def test_the_multibody_zmp_in_x_and_y_agrees_with_the_centroidal_momentum(talos_3d: Plan) -> None:
    """Two ways to the ZMP of a swaying robot: RNEA's base wrench (the planner's) and
    Pinocchio's centroidal momentum differenced (independent), on the same plane."""
    sp = talos_3d.plans["brachistochrone"]
    model = talos_3d.robot.full_model
    rows = slice(0, sp.t.size, 7)
    q, t = sp.configuration[rows], sp.t[rows]
    points = {k: v[rows] for k, v in sp.points.items()}
    _, zmp = multibody_zmp_xy(model, q, t, points, talos_3d.feet.contact[:, rows])
    plane = sp.zmp_plane_z[rows]
    inner = slice(2, -2)
    assert zmp[inner, 0] == pytest.approx(centroidal_zmp(model, t, q, plane)[inner], abs=1e-3)
    assert zmp[inner, 1] == pytest.approx(centroidal_zmp_y(model, t, q, plane)[inner], abs=1e-3)
