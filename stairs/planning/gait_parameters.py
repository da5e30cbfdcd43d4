"""The timing and foot parameters of one step (the paper's Table III)."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, replace

from stairs.exceptions import RequestError

__all__ = ["RIGID_HEEL_HOLD", "FootParameters", "Timing"]

RIGID_HEEL_HOLD = 0.2
"""A rigid foot's default ``heel_hold`` [s]: long enough that the support runs from the rear
heel to the front toe when the front foot lands (TALOS and the human balance on their default
stairs with it; without it the support jumps toe to toe and the multibody ZMP cannot stay 1 cm
inside both sides), short enough that the rear ankle, flat while the hip moves ahead, stays
inside its dorsiflexion limit (the human's passes it with 1.0 s; measured 2026-12-16)."""

# tp as a fraction of [t1, t2]: the warp u = a s + b s^2 through u(s_p) = 1/2 is monotone
# exactly for s_p in (1 - 1/sqrt 2, 1/sqrt 2).
_TP_LOW = 1.0 - math.sqrt(0.5)
_TP_HIGH = math.sqrt(0.5)


@dataclass(frozen=True)
class Timing:
    """Instants of one step, in [s] from the step's start (Table III).

    Attributes:
        t1: end of the sole rotation about S (heel lift).
        tp: instant the sole link is halfway back to level while the toe link turns (our
            reading of the paper's undefined ``tp``, see docs/model.md); it must lie in the
            middle of [t1, t2], within (1 - 1/sqrt 2, 1/sqrt 2) of it, for a monotone return.
        t2: end of the toe rotation about T: lift-off, end of double support.
        t_stop: end of the hip motion (ZMP cubic and pendulum).
        t3: touch-down of the swing toe on its new tread: end of the step.
        t_lower: when the hip starts to lower (not in the paper): None, from the step's start
            with its forward motion (the paper's); a time in (0, t_stop), the hip's height holds
            until then and the strategy's curve is run through over the rest of the forward
            motion (:meth:`~stairs.planning.hip_motion.HipMotion.plan`). At t2 the rear foot
            lifts off under a hip still at its rest height, as people descend stairs: a short
            leg (G1's) folds past its joints' limits under a hip lowered from the start.
    """

    t1: float = 1.00
    tp: float = 1.25
    t2: float = 1.50
    t_stop: float = 3.00
    t3: float = 3.50
    t_lower: float | None = None

    def __post_init__(self) -> None:
        names = ("t1", "tp", "t2", "t_stop", "t3")
        values = [getattr(self, n) for n in names]
        for name, value in zip(names, values, strict=True):
            if not math.isfinite(value) or value <= 0.0:
                raise RequestError(f"timing.{name}", f"must be a positive finite time in s, got {value!r}")
        for (a, va), (b, vb) in itertools.pairwise(zip(names, values, strict=True)):
            if vb <= va:
                raise RequestError(
                    f"timing.{b}",
                    f"must be later than timing.{a} ({va} s), got {vb} s: the instants must be "
                    "strictly increasing, t1 < tp < t2 < t_stop < t3",
                )
        if self.t_lower is not None and not (math.isfinite(self.t_lower) and 0.0 < self.t_lower < self.t_stop):
            raise RequestError(
                "timing.t_lower",
                f"must be a time within (0, timing.t_stop = {self.t_stop} s), or null for the paper's hip that lowers "
                f"from the step's start, got {self.t_lower!r}",
            )
        span = self.t2 - self.t1
        lo, hi = self.t1 + _TP_LOW * span, self.t1 + _TP_HIGH * span
        if not lo < self.tp < hi:
            raise RequestError(
                "timing.tp",
                f"must lie within ({lo:.4f}, {hi:.4f}) s, the middle of [t1, t2] where the sole's "
                f"return to level stays monotone, got {self.tp} s",
            )


@dataclass(frozen=True)
class FootParameters:
    """Foot rotation angles in [rad] (Table III).

    Attributes:
        theta_a: sole rotation about S during [0, t1].
        theta_b: toe rotation about T during [t1, t2]; 0 means flat-foot double support.
        theta_c0: cycloid parameter where the swing leaves the Bezier bridge, in [pi, 2 pi);
            None derives it from the stairs (docs/model.md).
        rigid: the foot has no toe joint (a real robot's): sole and toe links turn together
            about T, from flat ``heel_hold`` after the start of double support to theta_b at
            lift-off (and back on landing), so the heel rises while the hip moves ahead;
            theta_a must be 0.
        theta_l: a rigid foot's pitch at touch-down (it lands on T and turns flat about it), in
            [rad]; None lands as it lifted off, at theta_b. Its pitch turns from theta_b to
            theta_l over the swing. A toe-foot lands as it lifted off (None).
        heel_hold: [s] a rigid foot stays flat this long after double support begins before
            it rolls about T (landing, it is flat this long before the other foot lifts off):
            meanwhile the support runs from the rear heel to the front toe, so it never jumps
            from one foot's toe to the other's (where no ZMP stays inside both with a margin).
            A toe-foot's is 0 (its sole turns about S from the start).

    A request fills a real robot's rigid foot, its landing pitch and heel hold in
    (:class:`~stairs.planning.request.PlanRequest`); built by hand they are the defaults
    below (no hold: the support jumps toe to toe, see ``heel_hold``).
    """

    theta_a: float = math.pi / 3.0
    theta_b: float = math.pi / 3.0
    theta_c0: float | None = math.pi + 0.01
    rigid: bool = False
    theta_l: float | None = None
    heel_hold: float = 0.0

    def __post_init__(self) -> None:
        if self.rigid and self.theta_a != 0.0:
            raise RequestError(
                "foot.theta_a",
                f"a rigid foot (no toe joint) cannot turn about S: must be 0, got {self.theta_a!r}",
            )
        if not self.rigid:
            for name, value, none in (("theta_l", self.theta_l, None), ("heel_hold", self.heel_hold, 0.0)):
                if value != none:
                    raise RequestError(
                        f"foot.{name}",
                        f"a toe-foot lands as it lifts off and turns about S from the start: must be {none}, "
                        f"got {value!r}",
                    )
        for name in ("theta_a", "theta_b", "theta_l"):
            value = getattr(self, name)
            if value is None:
                continue
            if not math.isfinite(value) or not 0.0 <= value < 0.5 * math.pi:
                raise RequestError(f"foot.{name}", f"must be in [0, pi/2) rad, got {value!r}")
        if not math.isfinite(self.heel_hold) or self.heel_hold < 0.0:
            raise RequestError("foot.heel_hold", f"must be a finite time >= 0 s, got {self.heel_hold!r}")
        c0 = self.theta_c0
        if c0 is not None and (not math.isfinite(c0) or not math.pi <= c0 < 2.0 * math.pi):
            raise RequestError(
                "foot.theta_c0",
                f"must be in [pi, 2 pi) rad so that the cycloid starts at or after its top, got {c0!r}; "
                "use null to derive it from the stairs",
            )

    def with_pitch(self, name: str, pitch: float) -> FootParameters:
        """A copy with its lift-off (``name`` ``theta_b``) or touch-down (``theta_l``) pitch
        set to ``pitch`` [rad], validated as built."""
        if name == "theta_b":
            return replace(self, theta_b=pitch)
        if name == "theta_l":
            return replace(self, theta_l=pitch)
        raise ValueError(f"unknown foot pitch {name!r}; valid choices: theta_b, theta_l")

    def landing(self) -> FootParameters:
        """The foot as it lands (its lift-off reversed in time): at theta_l where given."""
        return self if self.theta_l is None else replace(self, theta_b=self.theta_l, theta_l=None)
