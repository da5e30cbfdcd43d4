"""The swing solved for its stair: Table III kept where it clears, the nearest clear shape otherwise."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from stairs.exceptions import InfeasiblePlan, StairsError
from stairs.planning.feet import AIRBORNE
from stairs.planning.gait_parameters import FootParameters
from stairs.planning.planar_clearance import foot_clearance
from stairs.planning.planner import PlannerConfig, plan
from stairs.planning.stairs import Stairs
from stairs.planning.swing import SwingPath, foot_points, lift_off, swing_angles
from stairs.planning.swing_fit import CLEARANCE_MARGIN, _travel, fit_swing, swing_clearance
from stairs.robot.paper_robot import PaperRobot
from stairs.robot.parameters import BipedParameters

LEG = BipedParameters().leg(1)
CONFIG = PlannerConfig()


def _fit(rise: float, tread: float, treads: tuple[int, int]):
    stairs = Stairs(rise, tread, 3, LEG.foot)
    return fit_swing(stairs.ankle(treads[0]), stairs.ankle(treads[1]), LEG, CONFIG.foot, CONFIG.timing, stairs, treads)


def _angles() -> tuple[float, float]:
    """The foot's link angles [rad] through the swing (those it lifts off with)."""
    _, sole, toe = lift_off(np.array([CONFIG.timing.t2]), LEG, CONFIG.foot, CONFIG.timing)
    return float(sole[0]), float(toe[0])


def _first_swing_touches(stairs: Stairs) -> np.ndarray:
    """The outline segments the first swing (tread 0 to 1) touches by design."""
    ignore = np.zeros(stairs.profile().shape[0] - 1, dtype=bool)
    ignore[[0, 2]] = True
    return ignore


def test_table_three_is_kept_where_it_clears() -> None:
    shape = _fit(0.10, 0.36, (0, 1))
    assert shape.adapted == ()
    assert (shape.theta_c0, shape.radius) == (CONFIG.foot.theta_c0, 0.05)
    assert shape.clearance == shape.reference_clearance
    # The clearance bounds the whole swing to within 1 um (the bound's gap); its samples, the
    # swing at rest 1 cm behind the nosing, to rounding.
    assert shape.clearance >= CLEARANCE_MARGIN - 1e-6
    stairs = Stairs(0.10, 0.36, 3, LEG.foot)
    path = SwingPath.between(stairs.ankle(0), stairs.ankle(1), LEG, CONFIG.foot, CONFIG.timing)
    s = np.linspace(0.0, 1.0, 2001)
    sole, toe = _angles()
    feet = foot_points(path.ankle(s), np.full(s.size, sole), np.full(s.size, toe), LEG)
    mask = np.broadcast_to(_first_swing_touches(stairs), (s.size, stairs.profile().shape[0] - 1))
    assert foot_clearance(feet, stairs.profile(), stairs.surface(feet[..., 0]), mask).min() >= CLEARANCE_MARGIN - 1e-9


@pytest.mark.parametrize(("rise", "tread"), [(0.17, 0.29), (0.19, 0.26), (0.16, 0.26), (0.20, 0.30)])
def test_an_adapted_swing_is_the_nearest_one_that_clears(rise: float, tread: float) -> None:
    shape = _fit(rise, tread, (0, 1))
    assert shape.adapted  # Table III's leaves under 1 cm, or no room for the bridge, here
    assert shape.reference_clearance is None or shape.reference_clearance < CLEARANCE_MARGIN
    assert shape.clearance >= CLEARANCE_MARGIN - 1e-6
    assert math.pi <= shape.theta_c0 < 2 * math.pi
    # Nearest: no shape on a grid that clears the stairs with room to spare (1 mm, the NLP's own
    # slack between its samples is 0.5 mm) is nearer Table III's.
    c0_ref, r_ref = CONFIG.foot.theta_c0, 0.5 * rise
    stairs = Stairs(rise, tread, 3, LEG.foot)
    ignore = _first_swing_touches(stairs)
    cost = (shape.theta_c0 - c0_ref) ** 2 + ((shape.radius - r_ref) / r_ref) ** 2
    for c0 in np.linspace(math.pi, 2 * math.pi - 0.05, 20):
        for r in r_ref * np.linspace(0.5, 3.0, 20):
            if (c0 - c0_ref) ** 2 + ((r - r_ref) / r_ref) ** 2 >= cost:
                continue
            try:
                path = SwingPath.between(stairs.ankle(0), stairs.ankle(1), LEG, replace(CONFIG.foot, theta_c0=float(c0)),
                                         CONFIG.timing, radius=float(r))  # fmt: skip
            except InfeasiblePlan:
                continue  # no room for the bridge
            assert _clear_inside(path, stairs, ignore) < CLEARANCE_MARGIN + 1e-3, (c0, r)


def _clear_inside(path: SwingPath, stairs: Stairs, ignore: np.ndarray) -> float:
    """The least clearance away from the swing's two touches by design (its first and last 15 %)."""
    s = np.linspace(0.15 * path.blend, 1.0 - 0.15 * (1.0 - path.blend), 501)
    return swing_clearance(path, LEG, CONFIG.foot, stairs, ignore, s)


# A rigid foot that lands at another pitch than it lifts off with: it turns over the swing.
TURNING = FootParameters(theta_a=0.0, theta_b=0.9, rigid=True, theta_l=0.1, heel_hold=0.2)


@pytest.mark.slow
@pytest.mark.parametrize("foot", [CONFIG.foot, TURNING], ids=["toe-foot", "turning rigid foot"])
def test_the_clearance_bounds_the_whole_swing_not_only_its_samples(foot: FootParameters) -> None:
    """A shape on a refused steep stair whose 301 samples all keep 1 cm while its ankle cuts the
    nosing between two of them: the bound sees it. Over a spread of shapes the clearance from
    301 samples, where positive, is a lower bound of a 40,001-sample look, and within 10 um of it
    where the foot is clear; for a foot that turns over the swing too (its points move faster
    than its ankle), its angles here written out from the quintic, not from the planner."""
    stairs = Stairs(0.20, 0.22, 3, LEG.foot)
    ignore = _first_swing_touches(stairs)
    coarse, dense = np.linspace(0.0, 1.0, 301), np.linspace(0.0, 1.0, 40001)
    sole0, toe0 = (foot.theta_b if foot.rigid else 0.0), foot.theta_b
    sole1, toe1 = (foot.theta_l, foot.theta_l) if foot.theta_l is not None else (sole0, toe0)

    def sampled(path: SwingPath, s: np.ndarray) -> float:
        ankle = path.ankle(s)
        turn = 10 * s**3 - 15 * s**4 + 6 * s**5
        feet = foot_points(ankle, sole0 + (sole1 - sole0) * turn, toe0 + (toe1 - toe0) * turn, LEG)
        mask = np.broadcast_to(ignore, (s.size, ignore.size))
        return float(foot_clearance(feet, stairs.profile(), stairs.surface(feet[..., 0]), mask).min())

    def bound_of(path: SwingPath) -> float:
        return swing_clearance(path, LEG, foot, stairs, ignore, coarse)

    if foot is CONFIG.foot:
        cutting = SwingPath.between(stairs.ankle(0), stairs.ankle(1), LEG, replace(foot, theta_c0=6.2332),
                                    CONFIG.timing, radius=0.15)  # fmt: skip
        assert sampled(cutting, coarse) >= CLEARANCE_MARGIN - 1e-9  # what the samples alone said
        assert sampled(cutting, dense) < 0.0
        assert bound_of(cutting) < 0.0
    checked = 0
    for c0 in np.linspace(4.0, 6.2, 6):
        for r in (0.1, 0.2, 0.3, 0.45):
            if r * (2 * math.pi - c0 + math.sin(c0)) > 0.19:
                continue  # the cycloid alone would be longer than the swing
            try:
                path = SwingPath.between(stairs.ankle(0), stairs.ankle(1), LEG, replace(foot, theta_c0=float(c0)),
                                         CONFIG.timing, radius=r)  # fmt: skip
            except InfeasiblePlan:
                continue  # no room for the bridge
            checked += 1
            bound, look = bound_of(path), sampled(path, dense)
            if bound > 0.0:  # clear: by no more than the foot is (inside, both are negative depths)
                assert bound <= look + 1e-12, (c0, r)
            if look > 0.0:
                assert bound >= look - 1e-5, (c0, r)
    assert checked >= 10


# A sample of the envelope (rise 0.10-0.22 m, tread 0.22-0.36 m, 2 rise + tread 0.55-0.70 m);
# benchmark/stair_envelope.py sweeps it all.
ENVELOPE_SAMPLE = [
    (0.10, 0.36), (0.14, 0.30), (0.17, 0.29), (0.18, 0.28), (0.19, 0.26), (0.20, 0.26), (0.20, 0.22), (0.22, 0.26),
    (0.22, 0.22),
]  # fmt: skip


@pytest.mark.slow
@pytest.mark.parametrize(("rise", "tread"), ENVELOPE_SAMPLE)
def test_envelope_stairs_plan_every_strategy_with_the_foot_a_centimetre_clear(rise: float, tread: float) -> None:
    result = plan(PlannerConfig(rise=rise, tread=tread, rate_hz=100.0))
    assert list(result.plans) == ["brachistochrone", "circular", "virtual_slope"]
    # The default solver (the amortised network, then Gauss-Newton) is the closed form's answer.
    closed = plan(PlannerConfig(rise=rise, tread=tread, rate_hz=100.0, ik="analytic"))
    stairs = result.stairs
    for name, sp in result.plans.items():
        np.testing.assert_allclose(sp.joints, closed.plans[name].joints, rtol=0.0, atol=1e-9)
        assert sp.metrics.min_foot_clearance >= CLEARANCE_MARGIN - 1e-6
        assert sp.metrics.max_ik_error < 1e-9
        # Independently of the planar check: every foot link, sampled every millimetre, stays
        # above the stair surface.
        for leg in (1, 2):
            air = result.feet.contact[leg - 1] == AIRBORNE
            a, s, t = (sp.points[f"{p}{leg}"][air] for p in "AST")
            for p, q in ((a, s), (s, t)):
                for u in np.linspace(0.0, 1.0, 60):
                    point = p + u * (q - p)
                    assert np.all(point[:, 1] >= stairs.surface(point[:, 0]) - 1e-9)


@pytest.mark.slow
@pytest.mark.parametrize(("rise", "tread"), [(0.10, 0.36), (0.17, 0.29), (0.19, 0.26), (0.22, 0.26)])
def test_a_shorter_robot_plans_the_envelope(rise: float, tread: float) -> None:
    short = PaperRobot(BipedParameters(**{f"l{i}": 0.8 * getattr(BipedParameters(), f"l{i}") for i in range(1, 10)}))
    result = plan(PlannerConfig(robot=short, rise=rise, tread=tread, rate_hz=100.0))
    assert all(sp.metrics.min_foot_clearance >= CLEARANCE_MARGIN - 1e-6 for sp in result.plans.values())


@pytest.mark.slow
def test_a_taller_robot_plans_where_its_feet_fit_and_is_told_why_elsewhere() -> None:
    tall = PaperRobot(BipedParameters(**{f"l{i}": 1.25 * getattr(BipedParameters(), f"l{i}") for i in range(1, 10)}))
    result = plan(PlannerConfig(robot=tall, rise=0.17, tread=0.29, rate_hz=100.0))
    assert all(sp.metrics.min_foot_clearance >= CLEARANCE_MARGIN - 1e-6 for sp in result.plans.values())
    with pytest.raises(InfeasiblePlan) as err:  # its 0.2125 m foot on a 0.23 m tread under a 0.24 m rise
        plan(PlannerConfig(robot=tall, rise=0.24, tread=0.23, rate_hz=100.0, strategies=("circular",)))
    assert err.value.field == "stairs"
    assert err.value.reason.startswith("the swing of leg 1 from tread 0 to 1: no swing of theta_c0")
    with pytest.raises(StairsError) as short_tread:
        plan(PlannerConfig(robot=tall, rise=0.18, tread=0.22, rate_hz=100.0))
    assert short_tread.value.field == "stairs.tread"


@pytest.mark.parametrize("foot", [CONFIG.foot, TURNING], ids=["toe-foot", "turning rigid foot"])
def test_no_point_of_the_foot_moves_farther_between_samples_than_the_bound_allows(foot: FootParameters) -> None:
    """The bound's premise: between two path parameters every foot point (A, S, T) moves at
    most the travel the bound uses (the ankle's chord, plus each link's length times its turn);
    a turning foot's toe moves farther than its ankle."""
    stairs = Stairs(0.17, 0.29, 3, LEG.foot)
    path = SwingPath.between(
        stairs.ankle(0), stairs.ankle(1), LEG, replace(foot, theta_c0=5.0), CONFIG.timing, radius=0.1
    )
    s0 = np.random.default_rng(3).uniform(0.0, 1.0, 400)
    s1 = np.clip(s0 + np.random.default_rng(4).uniform(0.0, 0.05, 400), 0.0, 1.0)
    before = foot_points(path.ankle(s0), *swing_angles(s0, foot), LEG)
    after = foot_points(path.ankle(s1), *swing_angles(s1, foot), LEG)
    moved = np.linalg.norm(after - before, axis=-1)  # (n, 3): A, S, T
    travel = _travel(after[:, 0] - before[:, 0], s0, s1, LEG, foot)
    assert np.all(moved <= travel[:, None] + 1e-12)
    if foot.theta_l is not None:
        assert np.any(moved[:, 2] > moved[:, 0] + 1e-3)  # the toe outruns the ankle: the turn counts
