"""The answers a replica keeps for a retry that comes just after them."""

from __future__ import annotations

import pytest

from stairs.service.recent_answers import Answer, RecentAnswers


class _Clock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


def _answer(size: int) -> Answer:
    return Answer(None, b"r" * size)


def test_an_answer_is_kept_for_its_ttl_and_no_longer() -> None:
    clock = _Clock()
    recent = RecentAnswers(30.0, 1000, clock)
    recent.put("a", _answer(10))
    clock.now = 30.0
    assert recent.get("a") == _answer(10)
    clock.now = 30.001
    assert recent.get("a") is None
    assert len(recent) == 0


def test_the_oldest_answers_go_first_when_the_bytes_run_out() -> None:
    clock = _Clock()
    recent = RecentAnswers(30.0, 100, clock)
    for k, key in enumerate("abc"):
        clock.now = float(k)
        recent.put(key, _answer(40))  # 120 bytes asked of 100: "a" goes
    assert recent.get("a") is None
    assert recent.get("b") == recent.get("c") == _answer(40)
    recent.put("b", _answer(50))  # replaced, and now the newest: "c" (40) + "b" (50) fit
    assert len(recent) == 2
    recent.put("d", _answer(20))  # 110: the oldest, "c", goes
    assert recent.get("c") is None
    assert recent.get("b") == _answer(50)
    assert recent.get("d") == _answer(20)


def test_an_answer_larger_than_the_store_or_a_zero_ttl_keeps_nothing() -> None:
    assert RecentAnswers(30.0, 10).get("x") is None
    big = RecentAnswers(30.0, 10)
    big.put("x", _answer(11))
    assert big.get("x") is None
    none = RecentAnswers(0.0, 1000)
    none.put("x", _answer(1))
    assert none.get("x") is None
    # An error answer counts its own bytes.
    assert Answer(b'{"code": "infeasible"}').size == len(b'{"code": "infeasible"}')


def test_bounds_that_make_no_store_are_refused() -> None:
    with pytest.raises(ValueError, match="ttl_s"):
        RecentAnswers(-1.0, 10)
    with pytest.raises(ValueError, match="max_bytes"):
        RecentAnswers(1.0, -1)
    with pytest.raises(ValueError, match="ttl_s"):
        RecentAnswers(float("nan"), 10)
