"""Swings refitted to a strategy's hip: kept where the leg holds them, else held inside the knee's
and ankle's limits and clear of the stairs, C2 where they join the lift-off and the landing."""

from __future__ import annotations

import re

import numpy as np
import pytest

from stairs.exceptions import InfeasiblePlan
from stairs.planning.feet import AIRBORNE
from stairs.planning.gait import step_sequence
from stairs.planning.leg_limits import ANKLE_ROOM
from stairs.planning.planner import plan, planning_context
from stairs.planning.planning_context import PlanningContext
from stairs.planning.request import parse_request
from stairs.planning.result_document import result_document
from stairs.planning.strategy_body import hip_path
from stairs.planning.swing import BRIDGE_LIFT
from stairs.planning.swing_fit import CLEARANCE_MARGIN
from stairs.planning.swing_refit import KNEE_ROOM, Refit, refit_swings

# G1 on its default stairs, as docs/robots.md gives it: landing flat, lifting off at 0.8 rad,
# the hip held at its height until lift-off.
G1 = {
    "robot": {"name": "g1"},
    "strategies": ["virtual_slope"],
    "balance": "lipm",
    "foot": {"theta_l": 0.0, "theta_b": 0.8},
    "timing": {"t_lower": 1.5},
    "rate_hz": 200,
}


def _refit(request: dict, strategy: str) -> tuple[PlanningContext, Refit]:
    ctx = planning_context(parse_request(request).to_config())
    motion, _ = hip_path(strategy, ctx)
    return ctx, refit_swings(ctx, motion.hip, strategy)


@pytest.mark.parametrize("request_", [{"robot": {"name": "talos_legs"}}, {"robot": {"name": "human"}}, {}])
def test_swings_the_legs_hold_are_kept(request_: dict) -> None:
    # TALOS and the human on their default stairs; the paper's robot has no joint limits.
    ctx, refit = _refit(request_ | {"rate_hz": 200}, "brachistochrone")
    assert refit.feet is ctx.feet
    assert (refit.notes, refit.misses) == ([], [])


@pytest.fixture(scope="module")
def g1_plan():  # type: ignore[no-untyped-def]
    return plan(parse_request(G1 | {"outputs": {"configuration": True}}).to_config())


def test_g1_plans_its_default_stairs_with_its_step_over_swings_refitted(g1_plan) -> None:  # type: ignore[no-untyped-def]
    refits = [w for w in g1_plan.warnings if "refitted to this hip" in w]
    assert [w.split("swing of step ")[1][:1] for w in refits] == ["2", "3", "4"]
    result = g1_plan.plans["virtual_slope"]
    assert result.metrics.min_foot_clearance >= CLEARANCE_MARGIN - 1e-6
    # The result says which swings the strategy planned with, the refitted ones' lift and pitch.
    document = result_document(parse_request(G1), g1_plan)
    swings = document["plans"]["virtual_slope"]["swings"]
    assert [s["step"] for s in swings if "pitch" in s["adapted"]] == [2, 3, 4]
    assert all(s["lift"] < BRIDGE_LIFT for s in swings if "lift" in s["adapted"])
    assert [s["theta_c0"] for s in document["swings"]] == [shape.theta_c0 for shape in g1_plan.feet.shapes]
    # Coal, on the robot's own collision spheres, finds every swinging foot clear of the steps.
    for distance in result.foot_distance:
        assert distance.minimum > 0.0
        assert np.all(distance.depth == 0.0)


def test_a_refitted_swings_cycloid_begins_at_its_own_shapes_instant(g1_plan, tmp_path) -> None:  # type: ignore[no-untyped-def]
    """The refitted swings' cycloid events move to where each new path's time law reaches its
    blend phase; every other event stays, and the document's strategy carries them."""
    from stairs.planning.feet import CYCLOID
    from stairs.planning.time_law import smoothstep

    ctx, refit = _refit(G1, "virtual_slope")
    timing, nominal = ctx.config.timing, ctx.feet.events
    changed = [k for k, (a, b) in enumerate(zip(ctx.feet.swings, refit.feet.swings, strict=True)) if a is not b]
    assert changed == [1, 2, 3]  # steps 2, 3, 4
    moved = set(refit.feet.events) - set(nominal)
    assert len(moved) == len(changed)
    assert len(set(nominal) - set(refit.feet.events)) == len(changed)
    for k in changed:
        step = ctx.steps[k]
        t0 = (step.index - 1) * timing.t3
        (event,) = [e for e in moved if e.leg == step.swing_leg and t0 < e.time < t0 + timing.t3]
        assert event.name == CYCLOID
        phase = smoothstep(np.array((event.time - t0 - timing.t2) / (timing.t3 - timing.t2)))
        assert float(phase) == pytest.approx(refit.feet.swings[k].blend, abs=1e-6)
        assert abs(refit.feet.swings[k].blend - ctx.feet.swings[k].blend) > 1e-3  # a new instant indeed
    assert g1_plan.plans["virtual_slope"].events == refit.feet.events
    document = result_document(parse_request(G1), g1_plan)
    ours = document["plans"]["virtual_slope"]["events"]
    assert ours == [{"t": e.time, "leg": e.leg, "phase": e.name} for e in refit.feet.events]
    assert document["events"] == [{"t": e.time, "leg": e.leg, "phase": e.name} for e in nominal]
    # The recording's phases are the strategy's own too.
    from rerun.chunk import RrdReader

    from stairs.service.recording import build_recording

    path = tmp_path / "g1.rrd"
    path.write_bytes(build_recording(g1_plan))
    texts = [
        row[0]
        for chunk in RrdReader(path).store().stream().to_chunks()
        if str(chunk.entity_path) == "/virtual_slope/events" and "TextLog:text" in chunk.to_record_batch().schema.names
        for row in chunk.to_record_batch().column("TextLog:text").to_pylist()
    ]
    assert [t for t in texts if t.startswith("leg ")] == [f"leg {e.leg}: {e.name}" for e in refit.feet.events]


def test_g1s_refitted_swings_keep_its_knees_and_ankles_inside_their_limits(g1_plan) -> None:  # type: ignore[no-untyped-def]
    """On the full model's joints (the whole-body IK's q, Pinocchio's limits), not the planar chain."""
    model = g1_plan.robot.full_model
    q = g1_plan.plans["virtual_slope"].configuration
    airborne = g1_plan.feet.contact == AIRBORNE
    for leg, side in ((0, "left"), (1, "right")):
        for joint, room in (("knee_joint", KNEE_ROOM), ("ankle_pitch_joint", ANKLE_ROOM)):
            i = model.joints[model.getJointId(f"{side}_{joint}")].idx_q
            lo, hi = model.lowerPositionLimit[i], model.upperPositionLimit[i]
            swinging = q[airborne[leg], i]
            if joint == "knee_joint":
                assert swinging.max() <= hi - room + 1e-6
            else:
                assert swinging.min() >= lo + room - 1e-6
                assert swinging.max() <= hi - room + 1e-6


def test_a_refitted_swings_pitch_joins_its_lift_off_and_landing_c2() -> None:
    """Its jerk does not grow with the sampling rate (a C1 join's would, as 1 / dt: doubled here)."""
    jerks = []
    for rate in (1000.0, 2000.0):
        _, (feet, notes, misses) = _refit(G1 | {"rate_hz": rate}, "virtual_slope")
        assert (len(notes), misses) == (3, [])
        dt = 1.0 / rate
        pitch = feet.sole[1]  # leg 2 swings in steps 2 and 4, both refitted
        # Near the joins (where a C1 join's jerk would grow), and over the whole swing.
        t = np.arange(pitch.size) * dt
        joins = np.zeros(pitch.size - 3, dtype=bool)
        for step in (2, 4):
            for at in ((step - 1) * 3.5 + 1.5, step * 3.5):
                joins |= np.abs(t[:-3] - at) < 0.05
        third = np.abs(np.diff(pitch, 3)) / dt**3
        jerks.append((third[joins].max(), third.max()))
        np.testing.assert_array_equal(feet.sole, feet.toe)  # a rigid foot turns as one
    assert jerks[1][0] < 1.1 * jerks[0][0], jerks
    assert jerks[1][1] < 1.1 * jerks[0][1], jerks


@pytest.mark.slow
def test_where_no_shape_holds_the_leg_the_swing_stays_and_the_refusal_says_so() -> None:
    # G1 at a shallow lift-off pitch (its own until 2026-12-16) under the paper's hip, lowered
    # from the step's start: the step-over swing finds no room (and the rear ankle fails first,
    # in double support).
    own = G1 | {
        "strategies": ["brachistochrone"],
        "foot": {"theta_l": 0.0, "theta_b": 0.3},
        "timing": {"t_lower": None},
    }
    ctx, refit = _refit(own, "brachistochrone")
    assert refit.misses
    timing = ctx.config.timing
    for miss in refit.misses:
        found = re.fullmatch(
            r"brachistochrone: the swing of leg (\d) \(step (\d), tread (\d) to (\d)\) cannot keep its knee 0\.02 "
            r"rad and its ankle 0\.01 rad inside their limits under this hip path with the foot 0\.01 m clear of the "
            r"stairs: of \d+ shapes \(theta_c0, cycloid radius, bridge lift\) the nearest to it, theta_c0 [\d.]+ "
            r"rad, radius [\d.]+ m, lift [\d.]+, breaks its (knee bend|ankle dorsiflexion|ankle plantar flexion|"
            r"reach|clearance from the stairs) by 0\.\d{4} \(rad, m for reach and clearance\) at t = ([\d.]+) s",
            miss,
        )
        assert found is not None, miss
        leg, step, origin, target = map(int, found.groups()[:4])
        swing = step_sequence(ctx.config.steps)[step - 1]
        assert (leg, origin, target) == (swing.swing_leg, swing.swing_from, swing.swing_to)
        assert (step - 1) * timing.t3 + timing.t2 < float(found.group(6)) < step * timing.t3  # in that swing
        # That swing stays as fitted.
        rows = (ctx.t > (step - 1) * timing.t3 + timing.t2) & (ctx.t < step * timing.t3)
        np.testing.assert_array_equal(refit.feet.ankle[leg - 1, rows], ctx.feet.ankle[leg - 1, rows])
    # The plan's refusal (the whole-body IK's, or a clearance check's) ends with what they found.
    with pytest.raises(InfeasiblePlan) as err:
        plan(ctx.config)
    assert err.value.reason.endswith("; " + "; ".join(refit.misses))
