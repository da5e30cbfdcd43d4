"""Foot-to-stairs distances with coal against hand computations and the planar clearance."""

from __future__ import annotations

import math

import numpy as np
import pytest

from stairs.planning.coal_collision import SLAB, FootDistance, StairsCollision
from stairs.planning.feet import AIRBORNE
from stairs.planning.plan_result import Plan
from stairs.planning.planner_config import PlannerConfig
from stairs.planning.stairs import Stairs
from stairs.planning.strategy_planner import COAL_BROAD_PHASE
from stairs.robot.paper_robot import PaperRobot

ROBOT = PaperRobot()
MODEL = ROBOT.planar
STAIRS = Stairs(0.17, 0.29, 2, MODEL.parameters.leg(1).foot)


def _pose(ankle: tuple[float, float], foot_angle: float = 0.0) -> np.ndarray:
    """A configuration with foot 1 flat (or turned by ``foot_angle``, toe down) at ``ankle``;
    leg 2 folded high out of the way."""
    hip = np.array([[ankle[0] - 0.1, ankle[1] + 0.7]])
    joints = np.zeros((1, 9))
    # Leg 1: reach the ankle with the closed form (thigh and shank 0.4 m).
    d = np.array(ankle) - hip[0]
    u, v = d[0], -d[1]
    knee = math.acos((u * u + v * v - 0.32) / 0.32)
    joints[0, 0] = math.atan2(v, u) - math.atan2(0.4 * math.sin(knee), 0.4 + 0.4 * math.cos(knee))
    joints[0, 1] = knee
    joints[0, 2], joints[0, 3] = -0.5, 2.5  # leg 2 folded up behind
    joints[0, 4] = 0.5 * math.pi
    joints[0, 5] = joints[0, 6] = foot_angle
    joints[0, 7] = joints[0, 8] = 0.0
    return MODEL.configuration(hip, joints)


def _foot(q: np.ndarray) -> FootDistance:
    collision = StairsCollision.for_robot(ROBOT, STAIRS)
    check = np.array([[True], [False]])
    ignore = np.zeros((2, 1, collision.segments), dtype=bool)
    return collision.distances(q, check, ignore)[0]


def _distance(q: np.ndarray) -> float:
    foot = _foot(q)
    assert foot.depth[0] == pytest.approx(0.0, abs=2 * SLAB)  # outside the stairs
    return foot.minimum


def test_a_flat_foot_above_the_landing_is_its_height_away() -> None:
    assert _distance(_pose((-0.1, 0.05))) == pytest.approx(0.05, abs=2 * SLAB)


def test_a_foot_in_front_of_a_riser_is_its_horizontal_gap_away() -> None:
    # The heel (ankle A) is the rearmost foot point, 0.03 m ahead of the landing's riser face
    # at x = nosing(0) and 0.06 m above tread 1: the riser is the nearest surface.
    x = STAIRS.nosing(0) + 0.03
    z = -STAIRS.rise + 0.06  # 6 cm above tread 1, so the riser (3 cm) is nearer
    assert _distance(_pose((x, z))) == pytest.approx(0.03, abs=2 * SLAB)


def test_a_foot_through_a_tread_is_inside_the_stairs_by_its_depth() -> None:
    foot = _foot(_pose((-0.1, -0.02)))
    assert foot.depth[0] == pytest.approx(0.02, abs=2 * SLAB)
    assert foot.minimum >= 0.0  # the surface distance is never negative


def test_a_toe_down_foot_is_nearest_by_its_toe_tip() -> None:
    angle = 0.5
    z = 0.1
    leg = MODEL.parameters.leg(1)
    toe_height = z - leg.foot * math.sin(angle)
    assert _distance(_pose((-0.3, z), foot_angle=angle)) == pytest.approx(toe_height, abs=2 * SLAB)


def test_coal_agrees_with_the_planar_clearance_wherever_a_swinging_foot_is_near(
    default_plan: Plan, default_config: PlannerConfig
) -> None:
    # The paper robot's feet are segments, so the planner takes their distances from the exact
    # planar clearance; coal, measuring the same configurations on its own, must agree.
    from stairs.planning.gait import step_sequence
    from stairs.planning.swing_checks import ignore_masks

    airborne = default_plan.feet.contact == AIRBORNE
    collision = StairsCollision.for_robot(ROBOT, default_plan.stairs)
    for sp in default_plan.plans.values():
        steps = step_sequence(default_config.steps)
        ignore = ignore_masks(default_plan.feet, steps, sp.t, default_config.timing.t3, collision.segments)
        near = airborne & (sp.clearance < COAL_BROAD_PHASE)
        measured = collision.distances(MODEL.configuration(sp.points["H"], sp.joints), near, ignore)
        for leg in (0, 1):
            checked = np.isfinite(sp.foot_distance[leg].distance)
            np.testing.assert_array_equal(checked, near[leg])  # the broad phase, no more, no less
            assert near[leg].sum() > 1000
            np.testing.assert_allclose(measured[leg].distance[near[leg]], sp.clearance[leg][near[leg]], atol=2 * SLAB)
            np.testing.assert_allclose(sp.foot_distance[leg].distance, measured[leg].distance, atol=2 * SLAB)
            np.testing.assert_allclose(sp.foot_distance[leg].depth, measured[leg].depth, atol=2 * SLAB)
            planar = sp.clearance[leg][airborne[leg]]
            assert sp.foot_distance[leg].minimum == pytest.approx(float(planar.min()), abs=2 * SLAB)
            assert sp.foot_distance[leg].minimum == pytest.approx(measured[leg].minimum, abs=2 * SLAB)
            assert airborne[leg, sp.foot_distance[leg].index]


@pytest.mark.parametrize("lift", [0.04, -0.01])
def test_a_real_foot_is_its_lowest_hull_point_above_the_landing(lift: float) -> None:
    # TALOS standing straight, its soles lifted ``lift`` above the landing (or pushed into it):
    # the distance (or depth) is the height of the lowest vertex of the foot's hull, computed
    # here from the hull's points and Pinocchio's placement, without coal.
    import pinocchio as pin

    from stairs.robot.real_robot import RealRobot

    robot = RealRobot.load("talos_legs")
    stairs = Stairs(0.17, 0.29, 2, robot.geometry.foot_front)
    collision = StairsCollision.for_robot(robot, stairs)
    q = robot.neutral()
    q[2] = robot.geometry.hip_height_max - robot.geometry.hip_offset[1] + lift  # soles at z = lift
    q[0] = 0.05  # the whole foot over the landing, clear of its nosing
    data, gdata = robot.model.createData(), collision.geometry.createData()
    pin.updateGeometryPlacements(robot.model, data, collision.geometry, gdata, q)
    _, gid = next((leg, gid) for leg, gid in collision.links if leg == 1)
    pts = np.array(collision.geometry.geometryObjects[gid].geometry.points())
    lowest = float((pts @ gdata.oMg[gid].rotation.T + gdata.oMg[gid].translation)[:, 2].min())
    assert lowest == pytest.approx(lift, abs=1e-9)  # the geometry's own sole height
    check = np.array([[True], [True]])
    foot = collision.distances(q[None], check, np.zeros((2, 1, collision.segments), dtype=bool))[0]
    if lift > 0:
        assert foot.minimum == pytest.approx(lowest, abs=2 * SLAB)
        assert foot.depth[0] == 0.0
    else:
        assert foot.minimum == 0.0
        assert foot.depth[0] == pytest.approx(-lowest, abs=2 * SLAB)


def test_the_pruned_search_equals_every_pair_at_every_sample() -> None:
    # The planner's distances (per run of samples only the pairs whose x gap can matter, read
    # in one pass, minima over all samples at once) against a plain loop: every pair, every
    # sample, each pair's distance taken where its leg is checked. Five steps, so that most
    # boxes are far from the foot.
    import pinocchio as pin

    from stairs.robot.real_robot import RealRobot

    robot = RealRobot.load("talos_legs")
    stairs = Stairs(0.17, 0.29, 5, robot.geometry.foot_front)
    collision = StairsCollision.for_robot(robot, stairs)
    rng = np.random.default_rng(3)
    n = 60
    q = np.tile(robot.neutral(), (n, 1))
    # Runs of samples moving down the flight (the pruning works per run), some far apart.
    q[:, 0] = np.sort(rng.uniform(-0.1, 1.0, n))
    q[:, 2] = robot.geometry.hip_height_max - robot.geometry.hip_offset[1] - 0.5 * q[:, 0] + rng.uniform(-0.1, 0.1, n)
    check = np.repeat(rng.random((2, n // 6)) < 0.7, 6, axis=1)
    ignore = rng.random((2, n, collision.segments)) < 0.3
    got = collision.distances(q, check, ignore)
    data, gdata = robot.model.createData(), collision.geometry.createData()
    want = np.full((2, n), np.inf)
    depth = np.zeros((2, n))
    for i in range(n):
        pin.updateGeometryPlacements(robot.model, data, collision.geometry, gdata, q[i])
        for (gid, k), pair in collision.pairs.items():
            leg = next(leg for leg, g in collision.links if g == gid)
            if not check[leg - 1, i]:
                continue
            d = pin.computeDistance(collision.geometry, gdata, pair).min_distance + collision.padding
            if k in collision.solids:
                depth[leg - 1, i] = max(depth[leg - 1, i], -d)
            elif not ignore[leg - 1, i, k]:
                want[leg - 1, i] = min(want[leg - 1, i], max(d, 0.0))
    assert np.isfinite(want).sum() > n // 2
    # coal's GJK answers to its own tolerance (gjk_tolerance) and starts from the support of
    # its previous query on the pair, so the same pair measured after other queries than here
    # differs within it; a pruned box that mattered would be off by centimetres.
    tolerance = gdata.distanceRequests[0].gjk_tolerance
    assert tolerance <= 1e-6
    for leg in (0, 1):
        np.testing.assert_allclose(got[leg].distance, want[leg], rtol=0.0, atol=tolerance)
        np.testing.assert_allclose(got[leg].depth, depth[leg], rtol=0.0, atol=tolerance)
        assert got[leg].minimum == pytest.approx(float(want[leg].min()), abs=tolerance)
