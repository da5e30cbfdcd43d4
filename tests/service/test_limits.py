"""A replica's caps: every accepted request can finish within the client's timeout."""

from __future__ import annotations

import inspect

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stairs.ik import SOLVERS
from stairs.planning.request import parse_request
from stairs.service.client import PlanClient
from stairs.service.limits import (
    REAL_ROBOT_BALANCE_SECONDS_PER_SAMPLE,
    REAL_ROBOT_CHECK_SECONDS,
    REAL_ROBOT_FIXED_SECONDS,
    REAL_ROBOT_SECONDS_PER_SAMPLE,
    SECONDS_PER_SAMPLE,
    SIMULATION_SECONDS_PER_SECOND,
    LimitExceeded,
    ServiceLimits,
)
from stairs.simulation import CHECK_RATE_HZ

CLIENT_TIMEOUT_S = inspect.signature(PlanClient).parameters["timeout"].default


def test_every_solver_has_a_measured_cost() -> None:
    assert sorted(SECONDS_PER_SAMPLE) == sorted(SOLVERS)


def test_the_budget_leaves_room_for_one_request_ahead_in_the_queue() -> None:
    assert 2 * ServiceLimits().max_request_s <= CLIENT_TIMEOUT_S


@given(
    steps=st.integers(1, 20),
    rate=st.sampled_from([10.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0]),
    ik=st.sampled_from(sorted(SECONDS_PER_SAMPLE)),
    robot=st.sampled_from(["paper_toe_foot", "talos_legs"]),
    strategies=st.integers(1, 3),
    balance=st.sampled_from(["lipm", "multibody"]),
)
@settings(max_examples=200, deadline=None)
def test_a_request_is_accepted_exactly_when_its_samples_fit_the_budget(
    steps: int, rate: float, ik: str, robot: str, strategies: int, balance: str
) -> None:
    limits = ServiceLimits()
    names = ["brachistochrone", "circular", "virtual_slope"][:strategies]
    request = parse_request({
        "robot": {"name": robot}, "stairs": {"steps": steps}, "rate_hz": rate, "ik": ik, "strategies": names,
        "balance": balance,
    })  # fmt: skip
    fits = limits.samples(request) <= limits.max_samples_for(ik, robot != "paper_toe_foot", balance, rate)
    try:
        estimate = limits.check(request)
    except LimitExceeded as err:
        field = err.field
        assert not fits
        assert field in ("ik", "rate_hz")
        return
    assert fits
    assert estimate <= limits.max_request_s


def test_the_paper_solvers_old_cap_is_refused_with_the_time_it_would_take() -> None:
    # 20 000 samples of neural-paper took about 245 s here: over the client's 120 s.
    request = parse_request(
        {"ik": "neural-paper", "stairs": {"steps": 1}, "rate_hz": 1000, "strategies": ["circular"], "balance": "lipm"}
    )
    assert ServiceLimits.samples(request) == 8501
    with pytest.raises(LimitExceeded) as err:
        ServiceLimits().check(request)
    assert err.value.field == "ik"
    assert err.value.reason.startswith(
        "8501 samples over all strategies with ik 'neural-paper' would take about 120 s to plan, over this "
        "service's limit of 60 s per request (4255 samples at most)"
    )


def test_the_full_body_balance_is_charged_its_measured_cost() -> None:
    limits = ServiceLimits()
    lipm = parse_request({"balance": "lipm"})
    multibody = parse_request({})  # every robot's default
    assert multibody.balance == "multibody"
    assert limits.check(lipm) < limits.check(multibody) <= limits.max_request_s  # served, and dearer
    # A real robot's default request is balanced in 3-D, and served at its measured cost by a
    # replica that found its networks trained; one that would train them first refuses it.
    from stairs.service.limits import LATERAL_BALANCE_SECONDS_PER_SAMPLE

    talos = parse_request({"robot": {"name": "talos_legs"}})
    assert talos.balance == "multibody_3d"
    checks = REAL_ROBOT_CHECK_SECONDS * CHECK_RATE_HZ / talos.rate_hz  # one sample in ten at 1 kHz
    warm = ServiceLimits(trained=frozenset({"talos_legs"}))
    assert warm.check(talos) == pytest.approx(
        limits.samples(talos) * (SECONDS_PER_SAMPLE["analytic"] + REAL_ROBOT_SECONDS_PER_SAMPLE
                                 + REAL_ROBOT_BALANCE_SECONDS_PER_SAMPLE + LATERAL_BALANCE_SECONDS_PER_SAMPLE
                                 + checks)
    )  # fmt: skip
    assert warm.check(talos) <= warm.max_request_s
    with pytest.raises(LimitExceeded) as err:
        limits.check(talos)
    assert (err.value.field, err.value.reason.endswith('or use "balance": "lipm"')) == ("rate_hz", True)
    # The human's three strategies balanced at 2 kHz would outlast the limit: refused, with the way out.
    human = parse_request({"robot": {"name": "human"}, "rate_hz": 2000})
    with pytest.raises(LimitExceeded) as err:
        limits.check(human)
    assert err.value.field == "rate_hz"
    assert "human with ik 'analytic' balanced for the full body would take about" in err.value.reason
    assert err.value.reason.endswith('or use "balance": "lipm"')
    limits.check(parse_request({"robot": {"name": "human"}, "rate_hz": 2000, "balance": "lipm"}))  # served


def test_the_lift_off_retries_are_given_what_the_time_limit_leaves_beyond_one_plan() -> None:
    limits = ServiceLimits(max_request_s=50.0)
    talos = parse_request({"robot": {"name": "talos_legs"}, "rate_hz": 200})
    assert limits.retry_budget(talos) == pytest.approx(50.0 - limits.estimate(talos))
    assert limits.retry_budget(talos) + limits.estimate(talos) <= limits.max_request_s
    assert ServiceLimits(max_request_s=10.0).retry_budget(talos) == 0.0  # admitted or not, never negative


def test_a_robot_found_trained_is_not_charged_the_training() -> None:
    talos = parse_request({"robot": {"name": "talos_legs"}})
    untrained, trained = ServiceLimits(), ServiceLimits(trained=frozenset({"talos_legs"}))
    assert untrained.estimate(talos) - trained.estimate(talos) == pytest.approx(REAL_ROBOT_FIXED_SECONDS)
    human = parse_request({"robot": {"name": "human"}})
    assert untrained.estimate(human) == trained.estimate(human)  # only the robots found trained
    assert trained.as_dict()["trained"] == ["talos_legs"]
    # The samples a request may have grow with the time the training no longer takes.
    small = ServiceLimits(max_request_s=REAL_ROBOT_FIXED_SECONDS + 10.0)
    ratio = small.max_samples_for("analytic", True, trained=True) / small.max_samples_for("analytic", True)
    assert ratio == pytest.approx((REAL_ROBOT_FIXED_SECONDS + 10.0) / 10.0, rel=1e-4)


def test_the_3d_balance_is_charged_its_own_cost_on_a_3d_robot_only() -> None:
    from stairs.service.limits import LATERAL_BALANCE_SECONDS_PER_SAMPLE

    limits = ServiceLimits()
    for rate in (200, 500):
        flat = parse_request({"robot": {"name": "talos_legs"}, "rate_hz": rate, "balance": "multibody"})
        sway = parse_request({"robot": {"name": "talos_legs"}, "rate_hz": rate, "balance": "multibody_3d"})
        extra = limits.estimate(sway) - limits.estimate(flat)
        assert extra == pytest.approx(limits.samples(flat) * LATERAL_BALANCE_SECONDS_PER_SAMPLE, rel=1e-12)
    # The planar paper robot has no sideways: multibody_3d is multibody there, at its cost.
    assert limits.estimate(parse_request({"balance": "multibody_3d"})) == limits.estimate(parse_request({}))


def test_info_lists_the_cache_bounds_and_the_caps_per_solver() -> None:
    data = ServiceLimits().as_dict()
    assert data["cache"] == {"max_files": 64, "max_bytes": 16 * 1024 * 1024, "max_in_memory": 8}
    assert data["max_samples_by_ik"] == {ik: ServiceLimits().max_samples_for(ik) for ik in SECONDS_PER_SAMPLE}
    # What info lists is what the estimate charges: the balanced request's extra cost per sample.
    one, balanced = (
        parse_request({"strategies": ["circular"], "balance": "lipm"}),
        parse_request({"balance": "multibody", "strategies": ["circular"]}),
    )
    extra = (ServiceLimits().estimate(balanced) - ServiceLimits().estimate(one)) / ServiceLimits.samples(one)
    assert data["multibody_balance_seconds_per_sample"]["paper_robot"] == pytest.approx(extra, rel=1e-12)
    assert data["multibody_balance_seconds_per_sample"]["real_robot"] == REAL_ROBOT_BALANCE_SECONDS_PER_SAMPLE
    # And what the 3-D balance adds on a 3-D robot (none on the planar paper robot).
    flat = parse_request({"robot": {"name": "talos_legs"}, "strategies": ["circular"], "rate_hz": 200,
                          "balance": "multibody"})  # fmt: skip
    sway = parse_request({"robot": {"name": "talos_legs"}, "strategies": ["circular"], "rate_hz": 200,
                          "balance": "multibody_3d"})  # fmt: skip
    extra = (ServiceLimits().estimate(sway) - ServiceLimits().estimate(flat)) / ServiceLimits.samples(flat)
    assert data["multibody_3d_extra_seconds_per_sample"] == {"paper_robot": 0.0, "real_robot": pytest.approx(extra)}


def test_the_replica_process_does_not_import_torch() -> None:
    # torch is the workers' business (about 500 MB resident); the replica only reads the limits.
    import subprocess
    import sys

    code = "import sys, stairs.service.server, stairs.service.limits, stairs.service.cli; print('torch' in sys.modules)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    assert done.stdout == "False\n"


def test_a_simulation_asked_for_is_charged_per_second_of_descent_and_strategy() -> None:
    limits = ServiceLimits()
    plain = parse_request({"strategies": ["circular", "virtual_slope"]})
    simulated = parse_request({"strategies": ["circular", "virtual_slope"], "outputs": {"simulation": True}})
    extra = limits.check(simulated) - limits.check(plain)
    assert extra == pytest.approx(SIMULATION_SECONDS_PER_SECOND * limits.duration(plain) * 2, rel=1e-3)
    # A real robot's default request simulated is over the limit, and its refusal's cap says so.
    talos = parse_request({"robot": {"name": "talos_legs"}, "outputs": {"simulation": True}})
    with pytest.raises(LimitExceeded) as err:
        limits.check(talos)
    most = limits.max_samples_for("analytic", True, "multibody_3d", 1000.0, simulation=True)
    assert most < limits.samples(talos)
    assert f"({most} samples at most)" in err.value.reason
