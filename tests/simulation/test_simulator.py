"""Plans played in MuJoCo: the verdicts of the physics audit, reproduced; the same run twice, the same."""

from __future__ import annotations

import numpy as np
import pytest

from stairs.planning.plan_result import Plan
from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.simulation.plan_dynamics import PlanDynamics
from stairs.simulation.simulator import Simulator

pytest.importorskip("mujoco")

pytestmark = pytest.mark.slow  # each plays a whole descent, 1.5-3 s of CPU


def _plan(request: dict[str, object]) -> Plan:
    return plan(parse_request({"rate_hz": 200, "strategies": ["brachistochrone"], **request}).to_config())


@pytest.fixture(scope="module")
def paper_balanced() -> Plan:
    return _plan({"balance": "multibody"})


@pytest.fixture(scope="module")
def talos() -> Plan:
    """TALOS's sagittal plan (``multibody``: its CoM never moves sideways)."""
    return _plan({"robot": {"name": "talos_legs"}, "balance": "multibody"})


def test_the_paper_robots_balanced_plan_reaches_the_bottom_in_its_planar_model(paper_balanced: Plan) -> None:
    report = Simulator().run(paper_balanced, "brachistochrone")
    assert report.planar
    assert report.standing
    assert report.fall_time is None
    assert report.base_error_end < 0.05
    assert report.tilt_error < 0.05
    assert report.saturation == 0.0
    # Its 3-D check passes too: every sample feasible, nothing missing.
    sp = paper_balanced.plans["brachistochrone"]
    assert sp.configuration is not None
    dynamics = PlanDynamics.of(paper_balanced.robot, sp.configuration, sp.t, paper_balanced.feet.contact,
                               paper_balanced.stairs, 0.5)  # fmt: skip
    assert dynamics.help_ratio.max() < 1e-3


def test_the_paper_robots_one_mass_plan_tips_over_its_toe_as_the_other_foot_lifts() -> None:
    """The paper's own plan, whose multibody ZMP the 2-D checks flag: it falls, and early."""
    one_mass = _plan({"balance": "lipm"})
    report = Simulator().run(one_mass, "brachistochrone")
    assert not report.standing
    assert report.fall_time is not None
    assert report.fall_time < 3.0
    assert any("multibody ZMP" in w for w in one_mass.warnings)


def test_talos_on_the_soles_the_planner_draws_holds_in_the_plane_and_falls_sideways_in_3d(talos: Plan) -> None:
    """The audit's verdicts: the sagittal plan holds in a planar TALOS (to a centimetre), and in
    3-D it falls about a second after its first lift-off, the CoM never having moved sideways.
    The 3-D check flags the same plan (outside help needed)."""
    planar = Simulator(planar=True, box_feet=True).run(talos, "brachistochrone")
    assert planar.standing
    assert planar.base_error < 0.02
    free = Simulator(box_feet=True).run(talos, "brachistochrone")
    assert not free.standing
    assert free.fall_time is not None
    lift_off = min(e.time for e in talos.feet.events if e.name.startswith("swing"))  # the toe leaves
    assert lift_off < free.fall_time < lift_off + 2.0
    sideways = free.root[-1] - free.root_ref[-1]
    assert abs(sideways[1]) > 0.05  # it fell over a side, not forward
    sp = talos.plans["brachistochrone"]
    assert sp.configuration is not None
    dynamics = PlanDynamics.of(talos.robot, sp.configuration, sp.t, talos.feet.contact, talos.stairs, 0.5)
    assert dynamics.help_ratio.max() > 0.005


def test_a_simulation_is_the_same_twice(paper_balanced: Plan) -> None:
    first = Simulator().run(paper_balanced, "brachistochrone")
    second = Simulator().run(paper_balanced, "brachistochrone")
    assert first.as_dict() == second.as_dict()
    np.testing.assert_array_equal(first.root, second.root)


def test_pd_alone_is_weaker_than_pd_with_the_plans_inverse_dynamics(paper_balanced: Plan) -> None:
    alone = Simulator(feed_forward=False).run(paper_balanced, "brachistochrone")
    assert not alone.standing


def test_a_plan_whose_last_instant_falls_between_two_steps_is_played_to_it() -> None:
    """At 999 Hz the plan ends between two 0.5 ms steps: the run goes on to it, and stands."""
    odd = plan(parse_request({"rate_hz": 999, "strategies": ["circular"], "stairs": {"steps": 1},
                              "balance": "multibody"}).to_config())  # fmt: skip
    report = Simulator().run(odd, "circular")
    assert report.t[-1] >= odd.plans["circular"].t[-1] - 1e-9
    assert report.standing


def test_no_foot_starts_inside_a_tread(paper_balanced: Plan, talos: Plan) -> None:
    """The first instant, as planned: every contact MuJoCo finds is on a tread's surface, none
    inside it (the paper robot's line feet once began a tenth of a millimetre inside and were
    kicked up with 29 weights)."""
    import mujoco

    from stairs.simulation.mujoco_model import SimModel

    for result in (paper_balanced, talos):
        sp = next(iter(result.plans.values()))
        assert sp.configuration is not None
        sim = SimModel.build(result.robot, result.stairs, False, sp.configuration[0])
        data = mujoco.MjData(sim.model)
        data.qpos[:] = sim.state(result.robot, sp.configuration[0], np.zeros(result.robot.full_model.nv))[0]
        mujoco.mj_forward(sim.model, data)
        tread = sim.model.geom("tread0").id
        feet = [g for g in range(sim.model.ngeom) if sim.model.geom_bodyid[g] in sum(sim.feet, ())]
        gaps = [mujoco.mj_geomDistance(sim.model, data, g, tread, 0.05, None) for g in feet]
        assert min(gaps) > -1e-6  # none inside
        assert min(gaps) < 1e-4  # and the soles on it


def test_motors_too_weak_for_the_plan_saturate(paper_balanced: Plan) -> None:
    model = paper_balanced.robot.full_model
    saved = model.effortLimit.copy()
    try:
        model.effortLimit[:] = 5.0  # [N m]: far under what a stance knee needs
        report = Simulator().run(paper_balanced, "brachistochrone")
    finally:
        model.effortLimit[:] = saved
    assert report.saturation > 0.5
    assert not report.standing


def test_talos_balanced_in_3d_stands_on_its_meshes_where_the_sagittal_plan_falls(talos: Plan) -> None:
    """``multibody_3d`` sways the hip over each stance sole: the 3-D TALOS on its own collision
    meshes then walks the plan down to the bottom (within 3 cm of its end), where the sagittal
    plan falls over a side."""
    swayed = _plan({"robot": {"name": "talos_legs"}})  # its default: balanced in 3-D
    report = Simulator().run(swayed, "brachistochrone")
    assert report.standing
    assert report.base_error_end < 0.03
    assert not Simulator().run(talos, "brachistochrone").standing


def test_the_box_biped_balanced_in_3d_stands_every_strategy(box_biped_robot: dict[str, object]) -> None:
    request = {"robot": box_biped_robot, "rate_hz": 200, "balance": "multibody_3d"}
    swayed = plan(parse_request(request).to_config())
    for name in swayed.plans:
        report = Simulator().run(swayed, name)
        assert report.standing, name
        assert report.base_error_end < 0.01
