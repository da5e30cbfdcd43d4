"""A plan's 3-D dynamics: forces that make the motion, torques by virtual work, TALOS flagged."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from stairs.planning.contact_forces import FRICTION
from stairs.planning.full_model import GRAVITY
from stairs.planning.plan_result import Plan
from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.simulation.plan_dynamics import PlanDynamics, root_dofs


def _static(p: Plan, sample: int) -> PlanDynamics:
    """The pose of ``sample`` held still for three samples."""
    sp = next(iter(p.plans.values()))
    assert sp.configuration is not None
    q = np.tile(sp.configuration[sample], (3, 1))
    contact = np.tile(p.feet.contact[:, [sample]], (1, 3))
    return PlanDynamics.of(p.robot, q, sp.t[:3], contact, p.stairs, FRICTION)


def test_a_held_pose_is_carried_by_the_weight_and_its_torques_are_its_virtual_work(default_plan: Plan) -> None:
    """The paper robot standing in its first pose: the feet carry exactly its weight, nothing is
    missing, the root needs nothing more, and each joint torque is the derivative of the
    potential energy less the contact wrenches' work, both by finite differences of the
    kinematics (not Pinocchio's RNEA or Jacobians)."""
    dynamics = _static(default_plan, 0)
    model = default_plan.robot.full_model
    np.testing.assert_allclose(dynamics.missing, 0.0, atol=1e-3)
    np.testing.assert_allclose(dynamics.root_residual, 0.0, atol=1e-3)
    np.testing.assert_allclose(dynamics.foot_forces[:, :, 2].sum(axis=1), dynamics.weight, rtol=1e-6)
    sp = next(iter(default_plan.plans.values()))
    assert sp.configuration is not None
    q0 = sp.configuration[0]
    data = model.createData()
    mass = pin.computeTotalMass(model)

    def placements(q: np.ndarray) -> tuple[float, list[pin.SE3]]:
        com = pin.centerOfMass(model, data, q)
        return float(com[2]), [data.oMi[model.getJointId(name)].copy() for name in dynamics.parts]

    root, h = root_dofs(model), 1e-6
    for j in range(root, model.nv):
        step = np.zeros(model.nq)
        step[j] = h
        (z_plus, plus), (z_minus, minus) = placements(q0 + step), placements(q0 - step)
        work = mass * GRAVITY * (z_plus - z_minus) / (2 * h)
        for wrench, a, b in zip(dynamics.part_wrenches[0], plus, minus, strict=True):
            velocity = (a.translation - b.translation) / (2 * h)
            spin = pin.log3(a.rotation @ b.rotation.T) / (2 * h)
            work -= wrench[:3] @ velocity + wrench[3:] @ spin
        assert dynamics.torques[0, j - root] == pytest.approx(work, abs=1e-4 * mass * GRAVITY * 0.01 + 1e-6)


@pytest.fixture(scope="module")
def talos_plan() -> Plan:
    return plan(parse_request({"robot": {"name": "talos_legs"}, "rate_hz": 100, "balance": "multibody"}).to_config())


@pytest.mark.slow
def test_todays_talos_plan_is_flagged_in_three_dimensions_not_in_torque(talos_plan: Plan) -> None:
    """The balanced sagittal plan of TALOS: its CoM never moves sideways, so in single support
    the stance sole (|y| 0.02-0.15 m) cannot hold it: outside help is needed at some samples
    (and none at others), while every torque and speed stays within the model's limits."""
    for sp in talos_plan.plans.values():
        assert sp.configuration is not None
        dynamics = PlanDynamics.of(talos_plan.robot, sp.configuration, sp.t, talos_plan.feet.contact,
                                   talos_plan.stairs, FRICTION)  # fmt: skip
        needs_help = dynamics.help_ratio > 1e-3
        assert 0.1 < needs_help.mean() < 0.9
        assert dynamics.help_ratio.max() > 0.005
        single = (talos_plan.feet.contact[:, dynamics.index] == 3).any(axis=0)  # one foot in the air
        assert needs_help[single].mean() > needs_help[~single].mean()
        assert dynamics.torque_ratio.max() < 1.0
        assert dynamics.speed_ratio.max() < 1.0
        # Where help is needed, its moment is about the x axis (sideways), not y.
        worst = int(np.argmax(dynamics.help_ratio))
        assert abs(dynamics.missing[worst, 3]) > abs(dynamics.missing[worst, 4])


def test_a_held_poses_zmp_is_its_centre_of_mass_over_the_soles(default_plan: Plan) -> None:
    """Still, the ZMP is the CoM's ground projection; inside the feet by the margin the support
    polygon gives it."""
    from stairs.simulation.foot_contacts import FootContacts
    from stairs.simulation.support_polygon import margin

    dynamics = _static(default_plan, 0)
    sp = next(iter(default_plan.plans.values()))
    assert sp.configuration is not None
    model = default_plan.robot.full_model
    data = model.createData()
    com = pin.centerOfMass(model, data, sp.configuration[0])
    np.testing.assert_allclose(dynamics.zmp[0], com[:2], atol=1e-9)
    feet = FootContacts.of(default_plan.robot)
    pin.forwardKinematics(model, data, sp.configuration[0])
    points = np.concatenate([feet.touching(data, leg)[0] for leg in (0, 1)
                             if default_plan.feet.contact[leg, 0] != 3])  # fmt: skip
    assert dynamics.support_margin[0] == pytest.approx(margin(points[:, :2], com[:2]))
    assert dynamics.support_margin[0] > 0.0
