"""Every exception pickles with its data, and every code it can carry is listed."""

from __future__ import annotations

import pickle

import pytest

from stairs.exceptions import (
    ERROR_CODES,
    CollisionError,
    ContactLost,
    InfeasiblePlan,
    InvalidParameter,
    NoSolutionFound,
    RequestError,
    RobotCannotFollow,
    StairsError,
    TargetOutOfReach,
)
from stairs.service.client import NoFinalReply, ServiceError
from stairs.service.limits import LimitExceeded


@pytest.mark.parametrize(
    "error",
    [
        StairsError("stairs.rise", "too high"),
        RequestError(None, "not an object"),
        TargetOutOfReach(2, 17, 0.91, 0.8, time=1.25, shortest=0.2),
        CollisionError(1, 2.5, -0.003),
        ContactLost("circular", "normal load", -0.2, 0.5, 17, 2.95),
        InvalidParameter("l1", 3.0, "must be in (0, 2] m, got 3.0"),
        NoSolutionFound("neural", 1, 4, "did not converge", time=0.004),
        RobotCannotFollow("talos_legs", 2, 0, "knee at its limit"),
        LimitExceeded("rate_hz", "over the cap"),
        ServiceError("overload", "busy", None, replica="r1"),
        NoFinalReply(None, "nobody answered"),
    ],
    ids=lambda e: type(e).__name__,
)
def test_an_exception_pickles_with_its_data(error: StairsError) -> None:
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is type(error)
    assert str(back) == str(error)
    assert back.__dict__ == error.__dict__
    assert (back.code, back.field, back.reason) == (error.code, error.field, error.reason)


def _explained() -> InfeasiblePlan:
    error = InfeasiblePlan("balance", "the ZMP leaves the feet")
    error.extend("also at 0.5 rad")
    error.explain("the weight cannot be handed over")
    return error


def test_an_explanation_is_kept_apart_and_in_the_reason_and_pickles() -> None:
    error = _explained()
    assert error.explanation == "the weight cannot be handed over"
    assert error.reason == "the ZMP leaves the feet; also at 0.5 rad; the weight cannot be handed over"
    assert str(error) == f"balance: {error.reason}"
    back = pickle.loads(pickle.dumps(error))
    assert (back.explanation, str(back)) == (error.explanation, str(error))
    assert InfeasiblePlan("balance", "x").explanation is None


def test_every_code_is_listed() -> None:
    from stairs.service.server import _NotJson

    codes = {c.code for c in (RequestError, CollisionError, ContactLost, InvalidParameter, NoSolutionFound, RobotCannotFollow, LimitExceeded,
                              NoFinalReply, _NotJson)}  # fmt: skip
    assert codes <= set(ERROR_CODES)
    assert StairsError.code not in ERROR_CODES  # the base class's placeholder is never reported
