"""The multibody balance: the hip moved until the full model's ZMP is 1 cm inside the feet."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pinocchio as pin
import pytest

from stairs.exceptions import RequestError, RobotCannotFollow, TargetOutOfReach
from stairs.planning.balance import BALANCE_MARGIN, balance_hip
from stairs.planning.contact_forces import FRICTION, MIN_LOAD
from stairs.planning.full_model import GRAVITY, contact_wrench
from stairs.planning.plan_result import Plan
from stairs.planning.planner import PlannerConfig, plan, planning_context
from stairs.planning.request import parse_request
from stairs.planning.result_document import result_document
from stairs.planning.strategy_body import hip_path, strategy_body
from stairs.robot.parameters import BipedParameters
from stairs.robot.urdf import to_urdf
from tests.planning.centroidal_zmp import centroidal_force, centroidal_zmp
from tests.planning.exact_cone import contact_points, in_cone


def _cart_table(t: np.ndarray, height: float) -> object:
    """A point mass at the hip: its ZMP is x - h x'' / g, exactly what the QP's model says."""

    def evaluate(x: np.ndarray, index: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        # On the samples asked only, as the planner evaluates its model (coarse samples
        # difference differently: the balance must correct for that).
        tt, xx = (t, x) if index is None else (t[index], x[index])
        acc = np.gradient(np.gradient(xx, tt), tt)
        return xx - height * acc / GRAVITY, np.full(tt.size, height)

    return evaluate


_NAMES = ("leg 1 reach", "leg 2 reach")


def _free_reach(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return np.zeros((2, x.size)), np.ones((2, x.size))


def _standing() -> tuple[np.ndarray, np.ndarray, Any, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A cart-table walker standing at x = 0.1 m whose ZMP must move 3-5 cm forward: times,
    hip x, its evaluation, ZMP, height, and the support band (lo, hi)."""
    t = np.arange(0.0, 2.0, 0.005)
    x = np.full(t.size, 0.1)
    cart = _cart_table(t, 0.8)
    zmp, h = cart(x)
    return t, x, cart, zmp, h, x + 0.02, x + 0.06


def test_a_cart_table_walker_is_brought_inside_its_support_with_the_margin() -> None:
    t = np.arange(0.0, 4.0, 0.005)
    x = 0.3 * (1 - np.cos(np.pi * t / 4.0)) / 2  # rest to rest over 0.3 m
    height = 0.8
    evaluate = _cart_table(t, height)
    zmp, h = evaluate(x)
    # A support band that the one-mass path leaves: 4 cm wide, centred 3 cm behind it.
    lo, hi = x - 0.05, x - 0.01
    assert float(np.min(np.minimum(zmp - lo, hi - zmp))) < 0.0
    moved, report = balance_hip(t, x, evaluate, _free_reach, (lo, hi), zmp, h, _NAMES)
    final, _ = evaluate(moved)
    assert report.limit == ""
    assert report.evaluations >= 2  # accepted on every sample, not on the coarse ones
    margin = np.minimum(final - lo, hi - final)
    assert float(margin.min()) >= BALANCE_MARGIN
    assert report.residual == 0.0
    assert report.margin == pytest.approx(float(margin.min()), abs=1e-12)
    assert 1 <= report.iterations <= 3  # the model is exact here: one step, maybe a polish
    assert report.shift == pytest.approx(float(np.abs(moved - x).max()), abs=1e-12)
    # At rest at both ends: the shift's velocity is zero there (to the differences' O(dt^2)),
    # against millimetres per second in between.
    v = np.gradient(moved - x, t, edge_order=2)
    peak = float(np.abs(v).max())
    assert peak > 1e-3
    assert abs(v[0]) < 0.01 * peak
    assert abs(v[-1]) < 0.01 * peak


def test_a_support_too_narrow_for_the_margin_is_reported_short() -> None:
    t = np.arange(0.0, 2.0, 0.005)
    x = np.full(t.size, 0.1)
    evaluate = _cart_table(t, 0.8)
    zmp, h = evaluate(x)
    lo, hi = x - 0.008, x + 0.008  # 16 mm wide: no point is 10 mm inside
    _, report = balance_hip(t, x, evaluate, _free_reach, (lo, hi), zmp, h, _NAMES)
    assert report.residual == pytest.approx(BALANCE_MARGIN - report.margin)
    assert report.residual > 0.0
    assert report.limit == "support"


def test_a_path_that_passes_a_limit_the_rows_did_not_see_is_refused_naming_it() -> None:
    t, x, evaluate, zmp, h, lo, hi = _standing()  # the ZMP must move 3-5 cm forward

    def hidden(moved: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # Leg 2 may move 5 mm forward at most, but its linearisation says it does not care.
        room = np.ones((2, moved.size))
        room[1] = 0.005 - (moved - x)
        return np.zeros((2, moved.size)), room

    _, report = balance_hip(t, x, evaluate, hidden, (lo, hi), zmp, h, _NAMES)
    assert report.margin >= BALANCE_MARGIN  # the margin was met ...
    assert report.residual == np.inf  # ... on a path that is refused
    assert report.limit == "leg 2 reach"
    assert t[report.index] > 0.0


def test_a_leg_at_its_reach_that_holds_the_hip_back_is_named() -> None:
    t, x, evaluate, zmp, h, lo, hi = _standing()  # the ZMP must move 3-5 cm forward ...

    def leg_one_straight(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # ... but leg 1 (its ankle behind the hip) may not stretch: dx <= 0 where t > 0.5 s.
        slope = np.zeros((2, x.size))
        slope[0] = 1.0
        room = np.ones((2, x.size))
        room[0, t > 0.5] = 0.0
        return slope, room

    moved, report = balance_hip(t, x, evaluate, leg_one_straight, (lo, hi), zmp, h, _NAMES)
    assert report.residual > 0.0
    assert report.limit == "leg 1 reach"
    assert float(np.max((moved - x)[t > 0.5])) <= 1e-9  # the hard row held
    # Its one step stands still (the leg leaves it no way) while centimetres short: that ends
    # the iteration, with the one evaluation on every sample that a result needs (without
    # the rule: 6 steps and 4 evaluations to the same margin).
    assert (report.iterations, report.evaluations) == (1, 2)


def test_a_step_the_legs_cannot_follow_is_shortened_and_the_path_they_follow_returned() -> None:
    t, x, cart, zmp, h, lo, hi = _standing()  # the ZMP must move 3-5 cm forward ...
    tried: list[float] = []

    def evaluate(moved: np.ndarray, index: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        # ... but a leg the rows do not know of stops the hip 2 cm ahead (the IK says so).
        ahead = float(np.max(moved - x))
        tried.append(ahead)
        if ahead > 0.02:
            raise TargetOutOfReach(1, int(np.argmax(moved - x)), 0.8 + ahead, 0.82)
        return cart(moved, index)

    moved, report = balance_hip(t, x, evaluate, _free_reach, (lo, hi), zmp, h, _NAMES)
    assert float(np.max(moved - x)) <= 0.02  # the returned path is one the legs follow
    assert float(np.max(moved - x)) > 0.005  # after a shortened step, not the plan as it was
    assert any(a > 0.02 for a in tried)  # a full step was tried and refused
    final, _ = cart(moved)
    assert report.margin == pytest.approx(float(np.min(np.minimum(final - lo, hi - final))), abs=1e-12)
    assert report.residual > 0.0  # the margin needs 3 cm: short, and said so ...
    assert report.limit == "leg 1 reach (the IK)"  # ... naming what stopped it


@pytest.mark.parametrize("own", [True, False], ids=["its own evaluation given", "its own not evaluated yet"])
def test_a_path_the_legs_follow_on_the_coarse_samples_only_is_not_returned(own: bool) -> None:
    """The balanced path passes the coarse samples but not every sample: the plan's own is the
    answer, its margin the one reported. Where the caller saved the plan's own full evaluation
    (a real robot's balance does), the plan's own is evaluated on every sample then."""
    t, x, cart, zmp, h, lo, hi = _standing()
    full: list[float] = []

    def evaluate(moved: np.ndarray, index: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        # The coarse samples never see the leg that cannot follow; every sample does.
        if index is None:
            full.append(float(np.max(moved - x)))
            if full[-1] > 0.02:
                raise TargetOutOfReach(2, int(np.argmax(moved - x)), 0.8 + full[-1], 0.82)
        return cart(moved, index)

    given = (zmp, h) if own else (None, None)
    moved, report = balance_hip(t, x, evaluate, _free_reach, (lo, hi), *given, _NAMES)
    assert full[0] > 0.02  # the balanced path was evaluated on every sample, and refused there
    if not own:
        assert full[-1] == 0.0  # ... then the plan's own, there
    np.testing.assert_array_equal(moved, x)  # the last path followed on every sample: the plan's own
    assert report.evaluations == 1
    assert report.margin == pytest.approx(float(np.min(np.minimum(zmp - lo, hi - zmp))), abs=1e-12)
    assert report.limit == "leg 2 reach (the IK)"


def test_a_plan_not_yet_evaluated_on_every_sample_is_accepted_only_after_one_such_evaluation() -> None:
    """The caller saves the one-mass plan's own full evaluation (a real robot's whole body):
    the steps start from the coarse samples, and the path they accept is evaluated on every
    sample before it is returned; ``evaluations`` counts exactly those evaluations."""
    t, x, cart, _, _, lo, hi = _standing()  # the ZMP must move 3-5 cm forward
    full: list[np.ndarray] = []

    def evaluate(moved: np.ndarray, index: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        if index is None:
            full.append(moved.copy())
        return cart(moved, index)

    moved, report = balance_hip(t, x, evaluate, _free_reach, (lo, hi), None, None, _NAMES)
    assert report.residual == 0.0
    assert report.evaluations == len(full) >= 1
    np.testing.assert_array_equal(full[-1], moved)  # the answer is the path last evaluated on every sample
    final, _ = cart(moved)
    assert float(np.min(np.minimum(final - lo, hi - final))) >= BALANCE_MARGIN
    assert report.margin == pytest.approx(float(np.min(np.minimum(final - lo, hi - final))), abs=1e-12)


def test_a_plan_the_legs_cannot_follow_on_every_sample_is_refused_with_the_iks_words() -> None:
    """Without the plan's own full evaluation, the plan as it is meets the margin on the coarse
    samples; on every sample its legs cannot follow it: that refusal is raised, once."""
    t, x, cart, _, _, lo, hi = _standing()
    lo, hi = x - 0.03, x + 0.03  # the plan as it is stands 3 cm inside
    full: list[np.ndarray] = []

    def evaluate(moved: np.ndarray, index: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        if index is None:
            full.append(moved.copy())
            raise TargetOutOfReach(1, 7, 0.9, 0.82)
        return cart(moved, index)

    with pytest.raises(TargetOutOfReach) as err:
        balance_hip(t, x, evaluate, _free_reach, (lo, hi), None, None, _NAMES)
    assert (err.value.leg, err.value.index) == (1, 7)
    assert len(full) == 1  # evaluated on every sample once, not again for the report
    np.testing.assert_array_equal(full[0], x)


BALANCED_REQUEST = {
    "balance": "multibody",
    "strategies": ["circular"],
    "rate_hz": 250,
    "outputs": {"zmp": True, "configuration": True},
}


@pytest.fixture(scope="module")
def balanced() -> Plan:
    return plan(parse_request(BALANCED_REQUEST).to_config())


def test_the_paper_robot_balanced_keeps_its_full_zmp_a_centimetre_inside_its_feet(balanced: Plan) -> None:
    sp = balanced.plans["circular"]
    assert sp.balance is not None
    assert sp.balance.residual == 0.0
    assert sp.balance.limit == ""
    lo, hi = sp.support
    assert float(np.min(np.minimum(sp.zmp_x_multibody - lo, hi - sp.zmp_x_multibody))) >= BALANCE_MARGIN
    assert sp.metrics.zmp_margin_multibody >= BALANCE_MARGIN
    # and exactly: the contact wrench inside the cone of its soles' (1 cm inside) friction cones
    wrench = contact_wrench(balanced.robot.full_model, sp.configuration, sp.t)[:, [0, 2, 4]]
    for i in range(0, sp.t.size, 5):
        contacts = contact_points(sp.points, balanced.feet.contact, balanced.robot.heel, i, BALANCE_MARGIN)
        assert in_cone(wrench[i], contacts, FRICTION), f"t = {sp.t[i]:.3f} s"


def test_the_returned_configuration_gives_the_returned_multibody_zmp_to_anyone(balanced: Plan) -> None:
    """Independently, from the result document alone: the paper robot's model rebuilt from its
    URDF, the ZMP from Pinocchio's centroidal momentum of the returned configuration."""
    doc = result_document(parse_request(BALANCED_REQUEST), balanced)["plans"]["circular"]
    t = np.asarray(doc["t"])
    q = np.asarray(doc["configuration"])
    model = pin.buildModelFromXML(to_urdf(BipedParameters()))
    assert q.shape == (t.size, model.nq)
    plane = np.asarray(doc["zmp"]["plane_z"])
    zmp = centroidal_zmp(model, t, q, plane)
    inner = slice(3, -3)  # the one-sided differences at the ends are first order
    np.testing.assert_allclose(zmp[inner], np.asarray(doc["zmp"]["multibody_x"])[inner], atol=5e-3)
    lo, hi = np.asarray(doc["support_x"]["min"]), np.asarray(doc["support_x"]["max"])
    assert float(np.min(np.minimum(zmp - lo, hi - zmp)[inner])) >= BALANCE_MARGIN
    assert doc["balance"]["mode"] == "multibody"
    assert doc["balance"]["residual"] == 0.0
    assert doc["balance"]["evaluations"] >= 2


@pytest.mark.slow
@pytest.mark.parametrize(
    ("robot", "strategy", "stairs"),
    [
        ("human", "circular", {}),
        ("talos_legs", "virtual_slope", {}),
        ("g1", "virtual_slope", {"rise": 0.10, "tread": 0.25}),
    ],
)
def test_a_real_robot_balanced_gives_anyone_its_zmp_from_its_configuration(
    robot: str, strategy: str, stairs: dict
) -> None:
    """The human and TALOS on the default stairs, G1 on 0.10 x 0.25 m (its default stairs have no
    balanced hand-over, tests/planning/test_weight_transfer.py), at 1 kHz, their ZMP recomputed
    from the result document with the model example-robot-data loads (TALOS was 26 mm short
    before its rigid feet held their heels down as the other foot lands, and landed at their
    own pitch)."""
    import example_robot_data

    request = {**BALANCED_REQUEST, "rate_hz": 1000, "robot": {"name": robot}, "strategies": [strategy]}
    if stairs:
        request["stairs"] = stairs
    result = plan(parse_request(request).to_config())
    doc = result_document(parse_request(request), result)["plans"][strategy]
    assert doc["balance"]["residual"] == 0.0
    t, q = np.asarray(doc["t"]), np.asarray(doc["configuration"])
    model = example_robot_data.load(robot).model
    assert q.shape == (t.size, model.nq)  # base position, quaternion, then every joint
    zmp = centroidal_zmp(model, t, q, np.asarray(doc["zmp"]["plane_z"]))
    inner = slice(3, -3)
    np.testing.assert_allclose(zmp[inner], np.asarray(doc["zmp"]["multibody_x"])[inner], atol=5e-3)
    lo, hi = np.asarray(doc["support_x"]["min"]), np.asarray(doc["support_x"]["max"])
    assert float(np.min(np.minimum(zmp - lo, hi - zmp)[inner])) >= BALANCE_MARGIN
    assert doc["metrics"]["max_ik_error"] < 1e-9
    assert doc["metrics"]["min_foot_clearance"] > 0.0
    # The contact force by Newton's law on the same configuration: loaded feet, inside the cone.
    force = centroidal_force(model, t, q)[inner]
    load = force[:, 2] / (pin.computeTotalMass(model) * GRAVITY)
    friction = np.hypot(force[:, 0], force[:, 1]) / force[:, 2]
    assert doc["metrics"]["min_normal_load"] == pytest.approx(load.min(), abs=0.01)
    assert doc["metrics"]["max_friction_ratio"] == pytest.approx(friction.max(), abs=0.01)
    assert load.min() >= MIN_LOAD
    assert friction.max() <= FRICTION
    # Exactly, where the feet stand on two treads too: the contact wrench (RNEA's) is a sum of
    # forces at the soles' ends (1 cm inside) in their friction cones, every 10th sample.
    wrench = contact_wrench(result.robot.full_model, q, t)[:, [0, 2, 4]]
    sp = result.plans[strategy]
    for i in range(0, t.size, 10):
        contacts = contact_points(sp.points, result.feet.contact, result.robot.heel, i, BALANCE_MARGIN)
        assert in_cone(wrench[i], contacts, FRICTION), f"t = {t[i]:.3f} s"


def test_a_balance_that_needs_a_lower_rest_lowers_it_and_keeps_every_knee_bent() -> None:
    from stairs.planning.adaptive_height import KNEE_LIMIT

    stairs = {"rise": 0.16, "tread": 0.35}
    request = {"balance": "multibody", "strategies": ["brachistochrone"], "rate_hz": 250, "stairs": stairs}
    balanced = plan(parse_request(request).to_config()).plans["brachistochrone"]
    one = plan(parse_request({**request, "balance": "lipm"}).to_config()).plans["brachistochrone"]
    assert balanced.pose.height < one.pose.height - 0.01  # the first rest could not be balanced
    assert balanced.balance is not None
    assert balanced.balance.residual == 0.0
    assert balanced.metrics.zmp_margin_multibody >= BALANCE_MARGIN
    # The legs' reach held on every sample of the accepted path: no knee straighter than the
    # planner's least bend (theta2, theta4 are the knees).
    assert float(np.min(np.abs(balanced.joints[:, [1, 3]]))) >= KNEE_LIMIT - 1e-6


@pytest.mark.slow
def test_a_one_mass_plan_the_legs_cannot_follow_is_refused_in_the_whole_body_iks_words(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The balance skips the one-mass plan's own whole body: where the legs cannot follow that
    plan (TALOS's rear ankle at its dorsiflexion limit after lift-off, on 0.20 x 0.35 m, with
    its swings as fitted to the stairs: the refit, which would refuse first, left out), the
    refusal is still the whole-body IK's on every sample, the same leg, sample and instant."""
    import stairs.planning.strategy_planner as strategy_planner
    from stairs.planning.swing_refit import Refit

    monkeypatch.setattr(strategy_planner, "refit_swings", lambda ctx, hip, name: Refit(ctx.feet, [], []))
    request = {"robot": {"name": "talos_legs"}, "strategies": ["brachistochrone"], "rate_hz": 250,
               "stairs": {"rise": 0.20, "tread": 0.35}, "foot": {"theta_b_alternatives": []},
               "balance": "multibody"}  # fmt: skip
    config = parse_request(request).to_config()
    ctx = planning_context(config)
    motion, _ = hip_path("brachistochrone", ctx)
    with pytest.raises(RobotCannotFollow) as own:
        strategy_body("brachistochrone", ctx, motion)
    with pytest.raises(RobotCannotFollow) as err:
        plan(config)
    assert (err.value.leg, err.value.index, err.value.time) == (own.value.leg, own.value.index, own.value.time)
    assert err.value.code == "infeasible"


def test_where_the_coarse_start_fails_the_balance_starts_again_from_the_whole_body(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Where the legs cannot follow the one-mass plan on the coarse samples, its whole body is
    evaluated on every sample; where that passes (the coarse samples' own failure), the balance
    runs from it, the plan's own evaluation counted."""
    import stairs.planning.strategy_balance as strategy_balance

    original = strategy_balance._balance
    given: list[bool] = []

    def coarse_fails(*args: Any) -> Any:
        given.append(args[3] is not None)  # the body of the one-mass plan, on every sample
        if args[3] is None:
            raise TargetOutOfReach(1, 0, 1.0, 0.9)
        return original(*args)

    monkeypatch.setattr(strategy_balance, "_balance", coarse_fails)
    sp = plan(parse_request(BALANCED_REQUEST).to_config()).plans["circular"]
    assert given[:2] == [False, True]  # the coarse start, then the one-mass plan's whole body ...
    assert all(given[1:])  # ... as every lower rest's attempt has its own
    assert sp.balance is not None
    assert sp.balance.residual == 0.0
    assert sp.balance.evaluations >= 2  # the plan's own, then the accepted path's
    assert sp.metrics.zmp_margin_multibody >= BALANCE_MARGIN


def test_balancing_moves_only_the_hip_along_x_and_keeps_the_feet(balanced: Plan) -> None:
    config = dataclasses.replace(PlannerConfig(strategies=("circular",), rate_hz=250), balance="lipm")
    lipm = plan(config)
    sp, one = balanced.plans["circular"], lipm.plans["circular"]
    for name in ("A1", "S1", "T1", "A2", "S2", "T2"):
        np.testing.assert_allclose(sp.points[name], one.points[name], atol=1e-9)
    if sp.pose.height == one.pose.height:  # the strategy's curve kept, unless the rest was lowered
        np.testing.assert_allclose(sp.points["H"][:, 1], one.points["H"][:, 1], atol=1e-12)
    assert sp.metrics.max_ik_error < 1e-9
    assert sp.metrics.min_foot_clearance > 0.0
    assert one.balance is None


def test_an_unknown_balance_mode_is_a_schema_error_naming_the_field() -> None:
    with pytest.raises(RequestError) as err:
        parse_request({"balance": "sideways"})
    assert err.value.field == "balance"
    with pytest.raises(RequestError) as err:
        PlannerConfig(balance="sideways")
    assert err.value.field == "balance"
    assert "lipm, multibody" in err.value.reason
