"""The planner's 3-D checks: a real robot's plan carries them, warns where they fail; the paper robot has none."""

from __future__ import annotations

import pytest

from stairs.planning.plan_result import Plan
from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.planning.result_document import result_document


def test_the_paper_robot_keeps_its_planar_checks(default_plan: Plan) -> None:
    for sp in default_plan.plans.values():
        assert sp.physics is None
        assert sp.metrics.max_torque_ratio is None
    assert not any("3-D check" in w for w in default_plan.warnings)


@pytest.mark.slow
def test_a_sagittal_talos_plan_warns_of_its_3d_contact_and_toe_and_reports_its_limits() -> None:
    request = parse_request(
        {"robot": {"name": "talos_legs"}, "rate_hz": 100, "strategies": ["circular"], "balance": "multibody"}
    )
    result = plan(request.to_config())
    sp = result.plans["circular"]
    assert sp.physics is not None
    failed = {v.check for v in sp.physics.verdicts if not v.passed}
    assert failed == {"contact wrench", "support margin", "toe contact"}
    warned = [w for w in result.warnings if "3-D check" in w]
    assert [w.split("'")[1] for w in warned] == ["contact wrench", "support margin", "toe contact"]
    assert sp.metrics.max_torque_ratio == pytest.approx(float(sp.physics.dynamics.torque_ratio.max()))
    assert 0.2 < sp.metrics.max_torque_ratio < 1.0
    document = result_document(request, result)["plans"]["circular"]
    assert set(document["limits"]["torque_ratio"]) == set(sp.physics.dynamics.joints)
    assert max(document["limits"]["torque_ratio"].values()) == pytest.approx(sp.metrics.max_torque_ratio)
    assert document["physics"]["checks"]["joint torques"]["passed"] is True
    assert document["physics"]["support_3d"]["max_outside_help"] > 0.005
    # Under "multibody" its CoM never moves sideways: the 3-D ZMP leaves the stance sole by
    # centimetres ("multibody_3d" sways it: tests/planning/test_lateral_balance.py).
    assert document["physics"]["support_3d"]["min_margin"] < -0.01
