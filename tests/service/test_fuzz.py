"""A bounded run of benchmark/fuzz_service.py: fuzz, a killed replica, a SIGTERM under load."""

from __future__ import annotations

import pytest

from benchmark.fuzz_service import campaign

pytestmark = pytest.mark.slow  # every test here plans whole descents or starts processes


def test_fuzzed_input_kill_and_term_lose_nothing_and_crash_nothing() -> None:
    report = campaign(requests=120, clients=4, load=8, seed=1)
    fuzz = report["fuzz"]
    assert sum(fuzz.values()) == 120
    # Every query ended with a result or a coded error of bad input; none with a bug or silence.
    assert set(fuzz) <= {"ok", "error:not_json", "error:schema", "error:limits", "error:infeasible"}, report["internal"]
    assert report["crashes"] == []
    assert report["kill"] == {"ok": 8, "exit": -9, "lost": []}
    assert report["term"] == {"ok": 8, "exit": 0, "lost": []}
