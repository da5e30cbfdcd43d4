"""Whole-descent properties of the default plan: kinematics, contacts, clearance, reach."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stairs.planning.feet import AIRBORNE
from stairs.planning.gait import step_sequence
from stairs.planning.gait_parameters import Timing
from stairs.planning.plan_result import Plan
from stairs.planning.planner import PlannerConfig, plan
from stairs.robot import POINTS

TIMING = Timing()


def _each(default_plan: Plan):
    return default_plan.plans.values()


def _tol(plan: Plan) -> float:
    """How close the ankles are to their targets: the IK solver's own residual, in [m]."""
    return 1e-12 + max(float(sp.ik_residual.max()) for sp in plan.plans.values())


def test_every_strategy_is_planned_in_order(default_plan: Plan) -> None:
    assert list(default_plan.plans) == ["brachistochrone", "circular", "virtual_slope"]
    for sp in _each(default_plan):
        assert sp.t[0] == 0.0
        assert sp.t[-1] == pytest.approx(4 * TIMING.t3 + TIMING.t2)
        np.testing.assert_allclose(np.diff(sp.t), 1e-3)


@pytest.mark.slow
def test_points_are_forward_kinematics_of_the_joints(any_plan: Plan) -> None:
    p = any_plan.robot.parameters
    for sp in _each(any_plan):
        th, hip = sp.joints, sp.points["H"]
        for leg, (a, b, la, lb) in {1: (0, 1, p.l1, p.l2), 2: (2, 3, p.l3, p.l4)}.items():
            ankle = hip + np.stack(
                [
                    la * np.cos(th[:, a]) + lb * np.cos(th[:, a] + th[:, b]),
                    -(la * np.sin(th[:, a]) + lb * np.sin(th[:, a] + th[:, b])),
                ],
                axis=1,
            )
            np.testing.assert_allclose(sp.points[f"A{leg}"], ankle, atol=1e-12)
        np.testing.assert_allclose(th[:, 4], 0.5 * math.pi)
        np.testing.assert_allclose(sp.points["U"] - hip, np.tile([0.0, p.l5], (hip.shape[0], 1)), atol=1e-12)


@pytest.mark.slow
def test_link_lengths_stay_constant(any_plan: Plan) -> None:
    p = any_plan.robot.parameters
    pairs = {("H", "K1"): p.l1, ("K1", "A1"): p.l2, ("A1", "S1"): p.l6, ("S1", "T1"): p.l7,
             ("H", "K2"): p.l3, ("K2", "A2"): p.l4, ("A2", "S2"): p.l8, ("S2", "T2"): p.l9}  # fmt: skip
    for sp in _each(any_plan):
        for (a, b), length in pairs.items():
            np.testing.assert_allclose(np.linalg.norm(sp.points[a] - sp.points[b], axis=1), length, atol=1e-12)


def test_ik_reaches_the_planned_ankles(any_plan: Plan) -> None:
    tol = _tol(any_plan)
    assert tol <= 1e-5 + 1e-12  # closed form: rounding; neural: the paper's threshold
    for sp in _each(any_plan):
        worst = 0.0
        for leg, name in ((1, "A1"), (2, "A2")):
            error = np.linalg.norm(sp.points[name] - sp.targets[name], axis=1)
            # Pinocchio's ankle agrees with the solver's own residual report, sample by sample.
            np.testing.assert_allclose(error, sp.ik_residual[leg - 1], atol=1e-12)
            worst = max(worst, float(error.max()))
        assert sp.metrics.max_ik_error == pytest.approx(worst, abs=1e-15)


def test_every_pose_is_within_reach(any_plan: Plan) -> None:
    p = any_plan.robot.parameters
    for sp in _each(any_plan):
        for leg, reach in ((1, p.l1 + p.l2), (2, p.l3 + p.l4)):
            assert np.all(np.linalg.norm(sp.points["H"] - sp.points[f"A{leg}"], axis=1) <= reach)
        # Knee limit, human branch; the networks' 1e-5 m ankle error moves a knee by < 1e-3 rad.
        assert np.all(sp.joints[:, [1, 3]] >= 0.2 - (1e-9 if _tol(any_plan) < 1e-9 else 1e-3))


def test_stance_foot_does_not_move_in_single_support(any_plan: Plan) -> None:
    steps = step_sequence(3)
    for sp in _each(any_plan):
        for step in steps:
            t0 = (step.index - 1) * TIMING.t3
            rows = (sp.t >= t0 + TIMING.t2) & (sp.t <= t0 + TIMING.t3)
            for name in ("A", "S", "T"):
                pts = sp.points[f"{name}{step.stance_leg}"][rows]
                assert np.ptp(pts, axis=0).max() < 2.0 * _tol(any_plan)


def test_swing_foot_lands_flat_on_its_tread(any_plan: Plan) -> None:
    stairs = any_plan.stairs
    for sp in _each(any_plan):
        for step in step_sequence(3):
            # After the landing double support of the next step the foot is flat on its tread.
            i = int(np.searchsorted(sp.t, step.index * TIMING.t3 + TIMING.t2 - 1e-9))
            leg = step.swing_leg
            ankle = stairs.ankle(step.swing_to)
            np.testing.assert_allclose(sp.points[f"A{leg}"][i], ankle, atol=_tol(any_plan))
            np.testing.assert_allclose(
                sp.points[f"T{leg}"][i],
                ankle + np.array([any_plan.robot.parameters.leg(leg).foot, 0.0]),
                atol=_tol(any_plan),
            )
            # The whole foot is on that tread, in front of its riser and behind its nosing.
            assert stairs.nosing(step.swing_to - 1) < ankle[0]
            if step.swing_to < stairs.steps:
                assert ankle[0] + 0.17 < stairs.nosing(step.swing_to)


def test_feet_never_penetrate_the_stairs(any_plan: Plan) -> None:
    # Independent of the clearance code: points every millimetre along each foot link.
    stairs = any_plan.stairs
    u = np.linspace(0.0, 1.0, 121)[None, :, None]
    for sp in _each(any_plan):
        for leg in (1, 2):
            for a, b in (("A", "S"), ("S", "T")):
                pa, pb = sp.points[f"{a}{leg}"][:, None, :], sp.points[f"{b}{leg}"][:, None, :]
                pts = pa + u * (pb - pa)
                assert np.all(pts[..., 1] >= stairs.surface(pts[..., 0]) - 1e-9 - _tol(any_plan))
        assert np.all(sp.clearance[any_plan.feet.contact == AIRBORNE] >= -_tol(any_plan))
        assert sp.metrics.min_foot_clearance > -_tol(any_plan)  # a lifting foot sits within its IK error


def test_starts_and_ends_standing(any_plan: Plan) -> None:
    stairs = any_plan.stairs
    for sp in _each(any_plan):
        for leg in (1, 2):
            np.testing.assert_allclose(sp.points[f"A{leg}"][0], [0.0, 0.0], atol=_tol(any_plan))
            np.testing.assert_allclose(sp.points[f"A{leg}"][-1], stairs.ankle(3), atol=_tol(any_plan))
        # At rest: the quintic start moves ~1e-9 m in the first millisecond; any motion that does
        # not start from rest would move ~1e-4 m.
        # Each neural sample may sit anywhere within its residual of the target: allow twice that.
        dt = sp.t[1] - sp.t[0]
        still = 1e-4 + 2.0 * (_tol(any_plan) - 1e-12) / dt
        for name in POINTS:
            assert np.linalg.norm(sp.points[name][1] - sp.points[name][0]) / dt < still
            assert np.linalg.norm(sp.points[name][-1] - sp.points[name][-2]) / dt < still


def test_legs_alternate_and_numbers_stay_with_the_leg(any_plan: Plan) -> None:
    sp = any_plan.plans["brachistochrone"]
    for step in step_sequence(3):
        t0 = (step.index - 1) * TIMING.t3
        rows = (sp.t > t0 + TIMING.t2) & (sp.t < t0 + TIMING.t3)
        moving, still = (1, 2) if step.swing_leg == 1 else (2, 1)
        assert np.ptp(sp.points[f"A{moving}"][rows, 0]) > 0.2
        assert np.ptp(sp.points[f"A{still}"][rows, 0]) < 2.0 * _tol(any_plan)
    assert [s.swing_leg for s in step_sequence(3)] == [1, 2, 1, 2]


def test_zmp_stays_in_the_support_polygon(any_plan: Plan) -> None:
    for sp in _each(any_plan):
        assert sp.metrics.zmp_margin > 0.0
        assert np.all(sp.support[0] <= sp.zmp_x + 1e-12)
        assert np.all(sp.zmp_x <= sp.support[1] + 1e-12)


def test_hip_follows_its_curve_between_rest_poses(any_plan: Plan) -> None:
    stairs = any_plan.stairs
    for sp in _each(any_plan):
        for step in step_sequence(3)[1:]:
            i = round(((step.index - 1) * TIMING.t3 + TIMING.t_stop) * 1000)
            want = stairs.ankle(step.stance_tread) + np.array([sp.pose.forward, sp.pose.height])
            np.testing.assert_allclose(sp.points["H"][i], want, atol=1e-9)


def test_strategy_subset_and_rate() -> None:
    result = plan(PlannerConfig(strategies=("virtual_slope",), steps=1, rate_hz=100.0))
    assert list(result.plans) == ["virtual_slope"]
    sp = result.plans["virtual_slope"]
    assert sp.t.size == round((2 * TIMING.t3 + TIMING.t2) * 100) + 1
    stages = {"setup", "sampling", "curves", "ik", "kinematics", "whole_body", "metrics"}
    assert set(result.timing) == stages | {"balance"}  # the default, multibody, balances
    lipm = plan(PlannerConfig(strategies=("virtual_slope",), steps=1, rate_hz=100.0, balance="lipm"))
    assert set(lipm.timing) == stages


def test_steps_repeat_exactly_at_a_rate_that_does_not_divide_the_step() -> None:
    from stairs.planning.zmp import PendulumSegment

    result = plan(PlannerConfig(strategies=("circular",), steps=3, rate_hz=37.0, balance="lipm"))
    sp = result.plans["circular"]
    # The paper's plan (the balance moves the hip off its pendulum): step 3 moves the hip from rest over tread 1 to rest over tread 2: compare with its own pendulum.
    pose, d, h = sp.pose, result.stairs.tread, result.stairs.rise
    seg = PendulumSegment.rest_to_rest(0.0, d, pose.height + h, TIMING.t_stop)
    rows = (sp.t >= 2 * TIMING.t3) & (sp.t < 2 * TIMING.t3 + TIMING.t_stop)
    want = d + pose.forward + seg.position(sp.t[rows] - 2 * TIMING.t3)
    np.testing.assert_allclose(sp.points["H"][rows, 0], want, atol=1e-12)


# TALOS on a short tread, where its own lift-off pitch puts a heel into the stairs (since its
# swings are refitted to its hip, the 0.35 m treads that once needed 0.9 rad plan at 0.6).
_SHORT_TREADS = {"robot": {"name": "talos_legs"}, "strategies": ["circular"], "rate_hz": 250,
                 "stairs": {"rise": 0.17, "tread": 0.25}, "balance": "multibody"}  # fmt: skip


@pytest.mark.slow
def test_a_refused_lift_off_pitch_gives_way_to_the_first_alternative_that_plans() -> None:
    """TALOS on 0.17 x 0.25 m: at its 0.6 rad lift-off a heel enters the stairs (coal); left to
    the robot, the lift-off pitch becomes its first alternative (0.9 rad), and the plan says so
    and is balanced, its feet lifting off at that pitch."""
    from stairs.exceptions import CollisionError
    from stairs.planning.request import parse_request
    from stairs.planning.result_document import result_document

    with pytest.raises(CollisionError) as asked:
        plan(parse_request({**_SHORT_TREADS, "foot": {"theta_b": 0.6}}).to_config())
    request = parse_request(_SHORT_TREADS)
    config = request.to_config()
    assert (config.foot.theta_b, config.theta_b_alternatives[0]) == (0.6, 0.9)
    result = plan(config)
    assert result.foot is not None
    assert result.foot.theta_b == 0.9
    assert result.warnings[0].startswith("foot.theta_b: planned at 0.9 rad of foot.theta_b_alternatives; at 0.6 rad")
    assert str(asked.value) in result.warnings[0]  # the refusal it gave way to, word for word
    assert result.timing["refused_lift_off"] > 0.0  # its time counted
    sp = result.plans["circular"]
    assert sp.balance is not None
    assert sp.balance.residual == 0.0
    assert sp.metrics.zmp_margin_multibody >= 0.01
    # The rigid feet turn about their toes up to the pitch planned (joints 6 and 8: the soles).
    assert float(np.max(sp.joints[:, [5, 7]])) == pytest.approx(0.9, abs=1e-9)
    doc = result_document(request, result)
    assert doc["foot"]["theta_b"] == 0.9  # what was planned ...
    assert doc["request"]["foot"]["theta_b"] == 0.6  # ... beside what was asked, replayable
    assert doc["request"]["foot"]["theta_b_alternatives"] == [0.9, 0.75]


@pytest.mark.slow
def test_where_every_lift_off_pitch_is_refused_the_refusal_is_the_asked_ones_naming_the_others() -> None:
    from stairs.exceptions import InfeasiblePlan
    from stairs.planning.request import parse_request

    # TALOS on 0.20 x 0.25 m: at every pitch its rear ankle passes its dorsiflexion limit after
    # lift-off, and no refit of that swing holds it (the refusal says so after the IK's words).
    request = {**_SHORT_TREADS, "stairs": {"rise": 0.20, "tread": 0.25}}
    with pytest.raises(InfeasiblePlan) as asked:
        plan(parse_request({**request, "foot": {"theta_b": 0.6}}).to_config())
    assert asked.value.field == "robot.name"
    assert "(its dorsiflexion limit: " in asked.value.reason
    assert "; circular: the swing of leg 2 (step 2, tread 0 to 2) cannot keep its knee" in asked.value.reason
    with pytest.raises(InfeasiblePlan) as err:
        plan(parse_request({**request, "foot": {"theta_b": 0.6, "theta_b_alternatives": [0.9]}}).to_config())
    assert (type(err.value), err.value.field) == (type(asked.value), asked.value.field)
    # Each alternative refused is named with what stopped it: its reason's first clause.
    note = (
        "; at foot.theta_b_alternatives: 0.9 rad refused (infeasible on robot.name: solver 'whole-body' failed for leg "
    )
    assert err.value.reason.startswith(asked.value.reason + note)
    assert err.value.reason.endswith(" after 50 iterations)")
    # With no time left for another plan, none is tried, and the refusal says so.
    both = {"theta_b": 0.6, "theta_b_alternatives": [0.9, 0.75]}
    with pytest.raises(InfeasiblePlan) as hurried:
        plan(parse_request({**request, "foot": both}).to_config(), retry_budget_s=0.0)
    assert hurried.value.reason.startswith(
        asked.value.reason + "; at foot.theta_b_alternatives: 0.9, 0.75 rad not tried"
    )


@pytest.mark.slow
def test_g1s_pitched_landing_gives_way_to_its_flat_one_on_its_default_stairs() -> None:
    """G1's own landing pitch (0.3 rad) leaves it no rest pose on the default stairs (IPOPT's
    proof, tests/planning/test_rest_pose.py); its own alternative, landing flat, plans them
    (one-mass: its balanced plan has no hand-over, tests/planning/test_weight_transfer.py), and
    the plan and its document say so. Where no time is left for it, the refusal says that."""
    from stairs.exceptions import RestPoseInfeasible
    from stairs.planning.request import parse_request
    from stairs.planning.result_document import result_document

    base = {"robot": {"name": "g1"}, "strategies": ["virtual_slope"], "balance": "lipm", "rate_hz": 200}
    with pytest.raises(RestPoseInfeasible) as asked:
        plan(parse_request({**base, "foot": {"theta_l": 0.3}}).to_config())
    request = parse_request(base)
    result = plan(request.to_config())
    assert result.foot is not None
    assert (result.foot.theta_l, result.foot.theta_b) == (0.0, 0.8)
    assert (
        result.warnings[0] == f"foot.theta_l: planned at 0 rad of foot.theta_l_alternatives; at 0.3 rad: {asked.value}"
    )
    assert result.timing["refused_landing"] > 0.0
    sp = result.plans["virtual_slope"]
    assert sp.metrics.min_foot_clearance >= 0.01 - 1e-9
    doc = result_document(request, result)
    assert (doc["foot"]["theta_l"], doc["request"]["foot"]["theta_l"]) == (0.0, 0.3)
    assert doc["request"]["foot"]["theta_l_alternatives"] == [0.0]
    assert doc["request"]["timing"]["t_lower"] == 1.5  # its hip held until lift-off
    with pytest.raises(RestPoseInfeasible) as hurried:
        plan(request.to_config(), retry_budget_s=0.0)
    assert str(hurried.value).startswith(
        f"{asked.value}; at foot.theta_l_alternatives: 0 rad not tried (the refusals took "
    )


def test_a_refused_alternative_is_quoted_by_its_first_clause_and_its_explanation(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """G1's flat landing, where every plan is refused: the flat landing's refusal is quoted by
    what stopped it and the proof that nothing could pass (the weight transfer's, for a
    balance), not by the clauses between (what the balance tried)."""
    from stairs.exceptions import InfeasiblePlan
    from stairs.planning import planner
    from stairs.planning.request import parse_request

    config = parse_request({"robot": {"name": "g1"}, "balance": "multibody"}).to_config()

    def stub(c: object) -> object:
        if c.foot.theta_l == 0.0:
            err = InfeasiblePlan("balance", "the ZMP stays 131 mm out")
            err.extend("least at t = 10.9 s")
            err.explain("the weight cannot be handed over")
            raise err
        raise InfeasiblePlan("stairs.rise", "no rest; the landing ankle")

    monkeypatch.setattr(planner, "_plan", stub)
    with pytest.raises(InfeasiblePlan) as refused:
        planner.plan(config)
    assert refused.value.reason == (
        "no rest; the landing ankle; at foot.theta_l_alternatives: 0 rad refused (infeasible on balance: the ZMP "
        "stays 131 mm out; the weight cannot be handed over)"
    )


def test_a_landing_alternative_names_what_was_asked_and_what_was_refused_before_it(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Romeo lands at its lift-off pitch (no theta_l of its own); a plan stubbed to refuse all but
    one landing pitch: the warning names the asked landing as the lift-off pitch and the lift-off
    alternative refused on the way."""
    from types import SimpleNamespace

    from stairs.exceptions import InfeasiblePlan
    from stairs.planning import planner
    from stairs.planning.request import parse_request

    foot = {"theta_b": 0.3, "theta_b_alternatives": [0.5], "theta_l_alternatives": [0.1]}
    config = parse_request({"robot": {"name": "romeo"}, "foot": foot}).to_config()
    assert config.foot.theta_l is None
    tried = []

    def stub(c: object) -> object:
        tried.append((c.foot.theta_b, c.foot.theta_l))
        if c.foot.theta_l != 0.1:
            raise InfeasiblePlan("stairs.rise", "no rest")
        return SimpleNamespace(warnings=[], timing={})

    monkeypatch.setattr(planner, "_plan", stub)
    result = planner.plan(config)
    assert tried == [(0.3, None), (0.5, None), (0.3, 0.1)]
    assert result.warnings == [
        "foot.theta_l: planned at 0.1 rad of foot.theta_l_alternatives (at foot.theta_b_alternatives: 0.5 rad "
        "refused (infeasible on stairs.rise: no rest)); at its lift-off pitch (0.3 rad): stairs.rise: no rest"
    ]
    assert result.timing["refused_landing"] >= 0.0


def test_the_balances_own_work_is_its_stage_not_the_ik(monkeypatch: pytest.MonkeyPatch) -> None:
    """The stage clock books what the balance does between two bodies (its QPs) as ``balance``:
    here each QP step is made to take 100 s of the clock's time, and none of it is IK's."""
    import time

    import stairs.planning.stage_clock as stage_clock
    import stairs.planning.strategy_balance as strategy_balance
    from stairs.planning.request import parse_request

    spent = [0.0]
    monkeypatch.setattr(stage_clock.time, "perf_counter", lambda: time.monotonic() + spent[0])
    balance_hip = strategy_balance.balance_hip

    def slow(*args: object, **kwargs: object) -> object:
        spent[0] += 100.0
        return balance_hip(*args, **kwargs)

    monkeypatch.setattr(strategy_balance, "balance_hip", slow)
    result = plan(parse_request({"strategies": ["circular"], "rate_hz": 100, "stairs": {"steps": 1}}).to_config())
    assert result.plans["circular"].balance is not None
    steps = spent[0] / 100.0
    assert steps >= 1
    assert result.timing["balance"] >= 100.0 * steps
    assert result.timing["ik"] < 100.0
