"""What one service replica accepts: request size, plan size, and its queue."""

from __future__ import annotations

from dataclasses import asdict, dataclass

from planning.exceptions import StairsError
from planning.request import PlanRequest
from robot.catalogue import PAPER_ROBOT

__all__ = ["LimitExceeded", "ServiceLimits"]


class LimitExceeded(StairsError):
    """A request is well formed but larger than this replica serves."""

    code = "limits"


@dataclass(frozen=True)
class ServiceLimits:
    """Caps of one replica.

    Attributes:
        max_payload_bytes: largest request accepted, in bytes.
        max_steps: most stair steps per request.
        max_rate_hz: highest sampling rate, in [Hz].
        max_duration_s: longest descent, in [s].
        max_samples: most samples over all strategies of one request.
        max_paper_ik_samples: most samples over all strategies with ``ik: neural-paper``, which
            trains one network per leg and instant, one after another (~6 ms each on a 2-core
            CPU): 20 000 keep such a request within about 4 minutes.
        max_real_robot_samples: most samples over all strategies for a real robot, whose
            whole-body IK costs 0.17-0.3 ms per sample on a 2-core CPU (docs/robots.md):
            100 000 keep such a request within about 20-40 s.
        workers: planning processes.
        queue: requests waiting beyond those being planned; more get "overload".
    """

    max_payload_bytes: int = 64 * 1024
    max_steps: int = 20
    max_rate_hz: float = 2000.0
    max_duration_s: float = 120.0
    max_samples: int = 300_000
    max_paper_ik_samples: int = 20_000
    max_real_robot_samples: int = 100_000
    workers: int = 2
    queue: int = 8

    def check(self, request: PlanRequest) -> None:
        """Raise LimitExceeded naming the field that is over this replica's caps."""
        if request.stairs.steps > self.max_steps:
            raise LimitExceeded(
                "stairs.steps", f"{request.stairs.steps} steps exceed this service's limit of {self.max_steps}"
            )
        if request.rate_hz > self.max_rate_hz:
            raise LimitExceeded(
                "rate_hz", f"{request.rate_hz:g} Hz exceeds this service's limit of {self.max_rate_hz:g} Hz"
            )
        t = request.timing
        duration = (request.stairs.steps + 1) * t.t3 + t.t2
        if duration > self.max_duration_s:
            raise LimitExceeded(
                "timing.t3", f"the descent lasts {duration:g} s, over this service's limit of {self.max_duration_s:g} s"
            )
        samples = int(duration * request.rate_hz + 1) * len(request.strategies)
        if samples > self.max_samples:
            raise LimitExceeded(
                "rate_hz",
                f"{samples} samples over all strategies exceed this service's limit of {self.max_samples}; "
                "lower rate_hz or plan fewer strategies or steps",
            )
        if request.ik == "neural-paper" and samples > self.max_paper_ik_samples:
            raise LimitExceeded(
                "ik",
                f"'neural-paper' trains one network per instant in sequence; {samples} samples over all strategies "
                f"exceed this service's limit of {self.max_paper_ik_samples} for it; use 'neural' (the same networks, "
                "batched) or lower rate_hz",
            )

        if request.robot.name != PAPER_ROBOT and samples > self.max_real_robot_samples:
            raise LimitExceeded(
                "rate_hz",
                f"{request.robot.name} needs whole-body IK on every sample; {samples} samples over all strategies "
                f"exceed this service's limit of {self.max_real_robot_samples} for a real robot; lower rate_hz or "
                "plan fewer strategies or steps",
            )

    def as_dict(self) -> dict[str, float]:
        return {k: float(v) for k, v in asdict(self).items()}
