"""Rerun recording of a plan: stairs, animated robot and joint series per strategy."""

from __future__ import annotations

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from planning.plan import Plan

__all__ = ["ANIMATION_RATE_HZ", "build_recording"]

ANIMATION_RATE_HZ = 100.0
"""[Hz] rate of the animated robot in the recording; series keep the plan's full rate."""

_COLORS = {"brachistochrone": (230, 120, 30), "circular": (40, 150, 220), "virtual_slope": (120, 190, 60)}
_CHAINS = (("H", "U"), ("H", "K1", "A1", "S1", "T1"), ("H", "K2", "A2", "S2", "T2"))


def _xyz(xz: np.ndarray) -> np.ndarray:
    """Sagittal [x, z] points as 3D [x, 0, z]."""
    xz = np.asarray(xz, dtype=np.float32)
    return np.stack([xz[..., 0], np.zeros_like(xz[..., 0]), xz[..., 1]], axis=-1)


def _blueprint(strategies: list[str]) -> rrb.Blueprint:
    scenes = [
        rrb.Spatial3DView(name=f"{s} motion", origin="/", contents=["/stairs/**", f"/{s}/robot/**", f"/{s}/paths/**"])
        for s in strategies
    ]
    series = [rrb.TimeSeriesView(name=f"{s} joints", origin=f"/{s}/joints") for s in strategies]
    return rrb.Blueprint(rrb.Horizontal(rrb.Vertical(*scenes), rrb.Vertical(*series)), collapse_panels=True)


def build_recording(plan: Plan, recording_id: str | None = None) -> bytes:
    """The plan as one complete .rrd file, returned as bytes.

    The stairs are static; the robot's links are line strips on the ``t`` timeline
    (durations in [s]) at :data:`ANIMATION_RATE_HZ`; joint angles theta1..theta4 [rad] and the
    hip height [m] are scalar series at the plan's rate, sent in bulk with ``send_columns``.
    """
    rec = rr.RecordingStream("stairs", recording_id=recording_id, send_properties=False)
    stream = rr.binary_stream(recording=rec)
    strategies = list(plan.plans)
    rec.send_blueprint(_blueprint(strategies))
    rec.log("/stairs", rr.LineStrips3D([_xyz(plan.stairs.profile())], colors=[(150, 150, 150)]), static=True)
    for name, sp in plan.plans.items():
        color = _COLORS.get(name, (200, 200, 200))
        t = sp.t
        step = max(1, round((t[1] - t[0]) ** -1 / ANIMATION_RATE_HZ))
        frames = np.arange(0, t.size, step)
        strips = [_xyz(np.stack([sp.points[p][i] for p in chain])) for i in frames for chain in _CHAINS]
        rr.send_columns(
            f"/{name}/robot",
            indexes=[rr.TimeColumn("t", duration=t[frames])],
            columns=rr.LineStrips3D.columns(strips=strips).partition([len(_CHAINS)] * frames.size),
            recording=rec,
        )
        rec.log(f"/{name}/robot", rr.LineStrips3D.from_fields(colors=[color], radii=[0.01]), static=True)
        for label, point in (("hip", "H"), ("ankle1", "A1"), ("ankle2", "A2")):
            rec.log(f"/{name}/paths/{label}", rr.LineStrips3D([_xyz(sp.points[point])], colors=[color]), static=True)
        for i in range(4):
            rr.send_columns(
                f"/{name}/joints/theta{i + 1}",
                indexes=[rr.TimeColumn("t", duration=t)],
                columns=rr.Scalars.columns(scalars=sp.joints[:, i]),
                recording=rec,
            )
        rr.send_columns(
            f"/{name}/hip/height",
            indexes=[rr.TimeColumn("t", duration=t)],
            columns=rr.Scalars.columns(scalars=sp.points["H"][:, 1]),
            recording=rec,
        )
    rec.flush()
    data = stream.read()
    return bytes(data) if data is not None else b""
