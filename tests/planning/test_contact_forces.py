"""The contact force a plan asks of the stairs: Newton's law, the refusal, the warning."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from stairs.exceptions import ContactLost
from stairs.planning.contact_forces import FRICTION, MIN_LOAD, ContactForces
from stairs.planning.full_model import GRAVITY
from stairs.planning.planner import plan
from stairs.planning.request import parse_request
from stairs.robot.parameters import BipedParameters
from stairs.robot.urdf import to_urdf
from tests.planning.centroidal_zmp import centroidal_force

# The paper's robot whose hip holds its height until 0.1 s before its forward motion ends and
# then drops the whole rise: about 20 g downwards, which no stair can give.
DROPPING = {"strategies": ["brachistochrone"], "timing": {"t_lower": 2.9}, "rate_hz": 200}


def _model() -> pin.Model:
    return pin.buildModelFromXML(to_urdf(BipedParameters()))


def test_a_robot_standing_still_loads_its_feet_with_its_weight_and_no_friction() -> None:
    model = _model()
    q = np.tile(pin.neutral(model), (5, 1))
    forces = ContactForces.of(model, q, np.arange(5) * 0.01)
    np.testing.assert_allclose(forces.load, 1.0, atol=1e-12)
    np.testing.assert_allclose(forces.friction, 0.0, atol=1e-12)


def test_the_force_is_newtons_on_the_whole_robot(default_plan) -> None:  # type: ignore[no-untyped-def]
    """RNEA's base wrench against the linear momentum's rate (Pinocchio, differenced) plus the
    weight, on the default plan's configuration: the same force, to the differences' O(dt^2)."""
    sp = default_plan.plans["brachistochrone"]
    model = default_plan.robot.full_model
    forces = ContactForces.of(model, sp.configuration, sp.t)
    newton = centroidal_force(model, sp.t, sp.configuration)
    weight = pin.computeTotalMass(model) * GRAVITY
    inner = slice(3, -3)
    np.testing.assert_allclose(forces.load[inner], newton[inner, 2] / weight, atol=2e-3)
    np.testing.assert_allclose(
        forces.friction[inner], np.hypot(newton[inner, 0], newton[inner, 1]) / newton[inner, 2], atol=2e-3
    )
    assert sp.metrics.min_normal_load == pytest.approx(float(forces.load.min()))
    assert sp.metrics.max_friction_ratio == pytest.approx(float(forces.friction.max()))
    assert sp.metrics.min_normal_load > 0.9  # the paper's gait barely unloads its feet
    assert sp.metrics.max_friction_ratio < FRICTION


def _forces(load: list[float], friction: list[float]) -> ContactForces:
    return ContactForces(np.array(load), np.array(friction), np.zeros((len(load), 3)))


def test_the_refusal_names_the_worst_sample_of_the_first_bound_broken() -> None:
    t = np.arange(4) * 0.1
    low = _forces([1.0, 0.4, -0.2, 0.9], [0.1, 0.2, np.inf, 0.7])
    err = low.lost("circular", t)
    assert isinstance(err, ContactLost)
    assert (err.code, err.field, err.constraint, err.index) == ("infeasible", "balance", "normal load", 2)
    assert (err.value, err.bound, err.time) == (-0.2, MIN_LOAD, pytest.approx(0.2))
    slides = _forces([1.0, 0.9], [0.1, 0.6]).lost("circular", t[:2])
    assert slides is not None
    assert (slides.constraint, slides.index, slides.value, slides.bound) == ("friction", 1, 0.6, FRICTION)
    assert _forces([1.0, MIN_LOAD], [0.0, FRICTION]).lost("circular", t[:2]) is None
    # a load that is no number (differences that blew up) is the worst, and named as a load
    broken = _forces([0.2, np.nan, 1.0], [0.1, np.inf, 0.1]).lost("circular", t[:3])
    assert broken is not None
    assert (broken.constraint, broken.index) == ("normal load", 1)


@pytest.mark.slow
def test_a_one_mass_plan_that_drops_its_hip_too_fast_is_answered_with_the_warning() -> None:
    result = plan(parse_request({**DROPPING, "balance": "lipm"}).to_config())
    metrics = result.plans["brachistochrone"].metrics
    assert metrics.min_normal_load < 0.0  # the feet would pull
    assert any(
        w.startswith("brachistochrone: the contact force leaves its bounds: the feet carry") for w in result.warnings
    )


def test_a_balanced_plan_that_drops_its_hip_too_fast_is_refused_naming_the_load() -> None:
    """No hip x holds a robot up whose hip height falls faster than gravity: refused at once,
    by the load, not by a ZMP taken over a vertical force that pulls."""
    with pytest.raises(ContactLost) as err:
        plan(parse_request({**DROPPING, "balance": "multibody"}).to_config())
    assert (err.value.field, err.value.constraint, err.value.bound) == ("balance", "normal load", MIN_LOAD)
    assert err.value.value < 0.0
    step = err.value.time % 3.5  # within a step: where the hip drops, between t_lower and t_stop
    assert 2.9 <= step <= 3.0
    assert str(err.value).startswith(f"balance: brachistochrone: the feet carry {err.value.value:.3f} of the robot")
