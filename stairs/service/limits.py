"""What one service replica accepts: request size, plan size, planning time, cache, queue."""

from __future__ import annotations

import math
import os
from dataclasses import asdict, dataclass, field

from stairs.exceptions import StairsError
from stairs.ik.cache_limits import CacheLimits
from stairs.planning.balance import BALANCED_MODES
from stairs.planning.request import PlanRequest
from stairs.planning.time_grid import descent_duration, sample_count
from stairs.robot.urdf_text import MAX_URDF_BYTES
from stairs.simulation import CHECK_RATE_HZ

__all__ = [
    "BALANCE_SECONDS_PER_SAMPLE",
    "FIXED_SECONDS",
    "LATERAL_BALANCE_SECONDS_PER_SAMPLE",
    "REAL_ROBOT_BALANCE_SECONDS_PER_SAMPLE",
    "REAL_ROBOT_CHECK_SECONDS",
    "REAL_ROBOT_FIXED_SECONDS",
    "REAL_ROBOT_SECONDS_PER_SAMPLE",
    "SECONDS_PER_SAMPLE",
    "SIMULATION_SECONDS_PER_SECOND",
    "LimitExceeded",
    "ServiceLimits",
]

SECONDS_PER_SAMPLE = {
    "analytic": 1.5e-5,
    "neural": 8.7e-4,
    "neural-amortised": 1.5e-5,
    "neural-paper": 1.41e-2,
}
"""Planning time per sample [s] of the paper robot by IK solver on this project's 2-core
machine: the whole request (curves, IK, full-model checks, result JSON, recording). Measured
2026-12-15 (``analytic`` 7.7 us, ``neural-amortised`` 7.8 us on the default request, after the
batched checks; set at twice that for a busy machine); ``neural`` and ``neural-paper`` (one
network per leg and instant, one after another) are their IK's cost, measured before."""

REAL_ROBOT_SECONDS_PER_SAMPLE = 6e-5
"""What a real robot adds per sample [s]: its batched whole-body leg IK and its feet's coal
checks (measured 2026-12-15 on the default request: TALOS 27 us, the human 36 us per sample
of the whole request, against 7.7 us for the paper robot; set at twice the human's 28 us)."""

REAL_ROBOT_CHECK_SECONDS = 8e-4
"""What a real robot's 3-D checks cost per sample they solve [s] (at most 100 per second of
descent and strategy, stairs.simulation.CHECK_RATE_HZ): a contact QP and a support hull each,
0.41 ms measured on TALOS (2026-12-24), set at about twice that."""

SIMULATION_SECONDS_PER_SECOND = 0.5
"""What ``outputs.simulation`` costs per second of descent and strategy [s]: MuJoCo's 2000 steps
and the feed-forward's 200 contact QPs (0.16-0.23 s measured on TALOS and the paper robot,
2026-12-24; set at twice the most, rounded up)."""

REAL_ROBOT_FIXED_SECONDS = 20.0
"""Time [s] a real robot's request may pay once: its whole-body IK's leg seed networks train
when not cached (14-17 s measured for TALOS and the human; ``stairs warm --robot``). Not
counted for the robots a replica found trained (:attr:`ServiceLimits.trained`)."""

BALANCE_SECONDS_PER_SAMPLE = 4.6e-4
"""What ``"balance": "multibody"`` adds per sample [s] for the paper robot: its QP steps and
full-model evaluations (measured 2026-12-16: 30-228 us per sample over ten stair sets,
benchmark/bench_balance.py; set at twice the most)."""

LATERAL_BALANCE_SECONDS_PER_SAMPLE = 4e-4
"""What ``multibody_3d`` adds for a 3-D robot [s] per sample and strategy: the sway's whole-body
evaluations, the sagittal balance again at the sway's ZMP, the support polygons (TALOS's default
request, 1 kHz, in-process: 13.6 s against 4.6 s for ``multibody``, 0.19 ms a sample,
docs/results/2026-12-24-lateral-balance.md; set at twice that)."""

REAL_ROBOT_BALANCE_SECONDS_PER_SAMPLE = 4e-4
"""The same for a real robot [s]: its whole-body IK in every evaluation, and the rest-height
retries before a refusal (measured 2026-12-16 with the held heels and landing pitch over 32
stair sets of TALOS and the human, benchmark/bench_balance.py: 0.03-0.08 ms per sample beyond
the one-mass plan where balanced, under 0.01 ms where refused; set at five times the most, as
a refusal that lowers the rest runs the filter up to five times; it was 3.6 ms when refusals
retried lower rests for up to 26 s)."""


FIXED_SECONDS = {"neural-amortised": 10.0}
"""Time [s] a request may pay once whatever its size: ``neural-amortised`` trains a network
for a leg geometry and seed it has not cached (7-10 s measured on the 2-core machine)."""


class LimitExceeded(StairsError):
    """A request is well formed but larger than this replica serves."""

    code = "limits"


@dataclass(frozen=True)
class ServiceLimits:
    """Caps of one replica.

    Attributes:
        max_payload_bytes: largest request accepted, in bytes: room for the largest URDF a
            request may carry (``robot.urdf``) and 64 KiB more.
        max_steps: most stair steps per request.
        max_rate_hz: highest sampling rate, in [Hz].
        max_duration_s: longest descent, in [s].
        max_samples: most samples over all strategies of one request (bounds its memory).
        max_request_s: longest estimated planning time of one request, in [s]
            (:data:`SECONDS_PER_SAMPLE`); half the client's default timeout of 120 s, so a
            request accepted behind one other still finishes within it.
        cache: bounds of the trained-network cache of ``neural-amortised`` (each new leg or
            seed trains one and stores it), applied in every worker.
        workers: planning processes.
        queue: requests waiting beyond those being planned; more get "overload".
        recent_s: how long [s] an answer is kept for the same request asked again (a client's
            retry after its own timeout), instead of planning it twice; 0 keeps none.
        recent_bytes: most bytes of answers kept so (the oldest go first).
        trained: the real robots whose leg seed networks the replica found cached when it
            started (:meth:`~stairs.robot.batched_whole_body_ik.BatchedWholeBodyIK.seeds_cached`):
            their requests are not charged :data:`REAL_ROBOT_FIXED_SECONDS`.
    """

    max_payload_bytes: int = MAX_URDF_BYTES + 64 * 1024
    max_steps: int = 20
    max_rate_hz: float = 2000.0
    max_duration_s: float = 120.0
    max_samples: int = 300_000
    max_request_s: float = 60.0
    cache: CacheLimits = field(default_factory=CacheLimits.from_env)
    workers: int = 2
    queue: int = 8
    recent_s: float = 30.0
    recent_bytes: int = 64 * 1024 * 1024
    trained: frozenset[str] = frozenset()

    def retry_budget(self, request: PlanRequest) -> float:
        """How long [s] the refused plans of ``request`` may have taken for one more of its
        ``foot.theta_b_alternatives`` or ``foot.theta_l_alternatives`` to be tried: what
        :attr:`max_request_s` leaves beyond the estimate of one plan, so that the retries never
        take a request past the time limit it was admitted under."""
        return max(0.0, self.max_request_s - self.estimate(request))

    def estimate(self, request: PlanRequest) -> float:
        """Estimated planning time of ``request`` on this project's 2-core machine, in [s]."""
        real = request.robot.whole_body
        per_sample = _per_sample(
            request.solver, real, request.balance_mode, request.rate_hz, request.outputs.simulation
        )
        training = real and request.robot.name not in self.trained
        fixed = FIXED_SECONDS.get(request.solver, 0.0) + (REAL_ROBOT_FIXED_SECONDS if training else 0.0)
        return self.samples(request) * per_sample + fixed

    @staticmethod
    def duration(request: PlanRequest) -> float:
        """How long the planned descent lasts, in [s]."""
        return descent_duration(request.stairs.steps, request.timing)

    @classmethod
    def samples(cls, request: PlanRequest) -> int:
        """Samples over all strategies of ``request``."""
        return sample_count(request.stairs.steps, request.timing, request.rate_hz) * len(request.strategies)

    def max_samples_for(
        self,
        ik: str,
        real_robot: bool = False,
        balance: str = "lipm",
        rate_hz: float = 1000.0,
        simulation: bool = False,
        trained: bool = False,
    ) -> int:
        """Most samples over all strategies that fit :attr:`max_request_s` with solver ``ik`` at
        ``rate_hz`` [Hz] (a real robot's 3-D checks cost more per sample below 100 Hz), simulated
        in MuJoCo or not (``outputs.simulation``), for a real robot ``trained`` or not."""
        per_sample = _per_sample(ik, real_robot, balance, rate_hz, simulation)
        training = real_robot and not trained
        budget = self.max_request_s - FIXED_SECONDS.get(ik, 0.0) - (REAL_ROBOT_FIXED_SECONDS if training else 0.0)
        return min(self.max_samples, max(0, math.floor(budget / per_sample)))

    def check(self, request: PlanRequest) -> float:
        """Raise LimitExceeded naming the field that is over this replica's caps; else the
        request's estimated planning time in [s]."""
        if request.stairs.steps > self.max_steps:
            raise LimitExceeded(
                "stairs.steps", f"{request.stairs.steps} steps exceed this service's limit of {self.max_steps}"
            )
        if request.rate_hz > self.max_rate_hz:
            raise LimitExceeded(
                "rate_hz", f"{request.rate_hz:g} Hz exceeds this service's limit of {self.max_rate_hz:g} Hz"
            )
        duration = self.duration(request)
        if duration > self.max_duration_s:
            raise LimitExceeded(
                "timing.t3", f"the descent lasts {duration:g} s, over this service's limit of {self.max_duration_s:g} s"
            )
        samples = self.samples(request)
        if samples > self.max_samples:
            raise LimitExceeded(
                "rate_hz",
                f"{samples} samples over all strategies exceed this service's limit of {self.max_samples}; "
                "lower rate_hz or plan fewer strategies or steps",
            )
        estimate = self.estimate(request)
        if estimate > self.max_request_s:
            real = request.robot.whole_body
            most = self.max_samples_for(
                request.solver, real, request.balance_mode, request.rate_hz, request.outputs.simulation,
                request.robot.name in self.trained,
            )  # fmt: skip
            if request.solver in ("neural-paper", "neural"):
                where, hint = "ik", "use 'neural-amortised' or 'analytic', or lower rate_hz"
                if request.solver == "neural-paper":
                    hint = "use 'neural' (the same networks, batched) or lower rate_hz"
            else:
                where, hint = "rate_hz", "lower rate_hz or plan fewer strategies or steps"
                if request.balance_mode in BALANCED_MODES:
                    hint += ', or use "balance": "lipm"'
            who = f"{request.robot.name} with ik '{request.solver}'" if real else f"ik '{request.solver}'"
            if request.balance_mode in BALANCED_MODES:
                who += " balanced for the full body"
            raise LimitExceeded(
                where,
                f"{samples} samples over all strategies with {who} would take about {estimate:.0f} s to plan, over "
                f"this service's limit of {self.max_request_s:g} s per request ({most} samples at most); {hint}",
            )
        return estimate

    def export_to_workers(self) -> None:
        """Set the cache bounds in the environment that spawned workers inherit (the time limit
        comes with each job: :attr:`~stairs.service.dispatcher.Job.retry_budget_s`)."""
        for name, variable in CacheLimits.ENV.items():
            os.environ[variable] = str(getattr(self.cache, name))

    def as_dict(self) -> dict[str, object]:
        """The caps as ``stairs/info`` lists them, with the per-solver sample caps they imply."""
        data: dict[str, object] = {k: v for k, v in asdict(self).items() if k not in ("cache", "trained")}
        data["cache"] = asdict(self.cache)
        data["trained"] = sorted(self.trained)
        data["seconds_per_sample"] = dict(SECONDS_PER_SAMPLE)
        data["real_robot_seconds_per_sample"] = REAL_ROBOT_SECONDS_PER_SAMPLE
        data["max_samples_by_ik"] = {ik: self.max_samples_for(ik) for ik in SECONDS_PER_SAMPLE}
        data["max_real_robot_samples_by_ik"] = {ik: self.max_samples_for(ik, True) for ik in SECONDS_PER_SAMPLE}
        data["multibody_balance_seconds_per_sample"] = {
            "paper_robot": BALANCE_SECONDS_PER_SAMPLE, "real_robot": REAL_ROBOT_BALANCE_SECONDS_PER_SAMPLE
        }  # fmt: skip
        data["multibody_3d_extra_seconds_per_sample"] = {
            "paper_robot": 0.0, "real_robot": LATERAL_BALANCE_SECONDS_PER_SAMPLE
        }  # fmt: skip
        return data


def _per_sample(ik: str, real_robot: bool, balance: str, rate_hz: float, simulation: bool = False) -> float:
    """Planning time per sample [s] of solver ``ik`` for the paper robot or a real one, in a
    balance mode, at ``rate_hz`` [Hz] (a real robot's 3-D checks solve one sample in
    ``rate_hz / CHECK_RATE_HZ``, every one below that rate), with the MuJoCo simulation or not
    (its cost per second of descent spread over the second's samples)."""
    per_sample = SECONDS_PER_SAMPLE[ik] + (REAL_ROBOT_SECONDS_PER_SAMPLE if real_robot else 0.0)
    if simulation:
        per_sample += SIMULATION_SECONDS_PER_SECOND / rate_hz
    if real_robot:
        per_sample += REAL_ROBOT_CHECK_SECONDS * min(1.0, CHECK_RATE_HZ / rate_hz)
    if balance in BALANCED_MODES:
        per_sample += REAL_ROBOT_BALANCE_SECONDS_PER_SAMPLE if real_robot else BALANCE_SECONDS_PER_SAMPLE
    if balance == "multibody_3d" and real_robot:
        per_sample += LATERAL_BALANCE_SECONDS_PER_SAMPLE
    return per_sample
