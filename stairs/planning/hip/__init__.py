"""Hip-height strategies: one :class:`HipCurve` subclass per curve of the paper."""

from stairs.planning.hip.brachistochrone import Brachistochrone
from stairs.planning.hip.circular_arc import CircularArc
from stairs.planning.hip.hip_curve import HipCurve
from stairs.planning.hip.virtual_slope import VirtualSlope

STRATEGIES: dict[str, type[HipCurve]] = {cls.name: cls for cls in (Brachistochrone, CircularArc, VirtualSlope)}
"""Strategy name -> curve class, in the paper's order."""

__all__ = ["STRATEGIES", "Brachistochrone", "CircularArc", "HipCurve", "VirtualSlope"]
