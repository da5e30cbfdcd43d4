"""Hip-height strategies: one :class:`HipCurve` subclass per curve, registered by name.

:data:`STRATEGIES` is the one registry the request schema, ``stairs/info``, the CLI help and the
comparison table read; a new curve is a subclass in its own file and one
:func:`register_strategy` call.
"""

from stairs.planning.hip.brachistochrone import Brachistochrone
from stairs.planning.hip.circular_arc import CircularArc
from stairs.planning.hip.hip_curve import HipCurve
from stairs.planning.hip.virtual_slope import VirtualSlope

STRATEGIES: dict[str, type[HipCurve]] = {cls.name: cls for cls in (Brachistochrone, CircularArc, VirtualSlope)}
"""Strategy name -> curve class, in the paper's order (then in order of registration)."""


def register_strategy(cls: type[HipCurve]) -> type[HipCurve]:
    """Add ``cls`` to :data:`STRATEGIES` under ``cls.name`` (usable as a class decorator).

    Raises:
        ValueError: ``cls`` is not a HipCurve, has no name, or its name is taken.
    """
    if not (isinstance(cls, type) and issubclass(cls, HipCurve)):
        raise ValueError(f"a strategy must be a HipCurve subclass, got {cls!r}")
    if not cls.name or cls.name in STRATEGIES:
        taken = ", ".join(STRATEGIES)
        raise ValueError(f"strategy name {cls.name!r} is empty or taken; registered: {taken}")
    STRATEGIES[cls.name] = cls
    return cls


def choices_text(names: list[str]) -> str:
    """``'a', 'b' or 'c'``: how the schema's messages list valid choices."""
    quoted = [repr(n) for n in names]
    return quoted[0] if len(quoted) == 1 else f"{', '.join(quoted[:-1])} or {quoted[-1]}"


__all__ = ["STRATEGIES", "Brachistochrone", "CircularArc", "HipCurve", "VirtualSlope", "choices_text",
           "register_strategy"]  # fmt: skip
