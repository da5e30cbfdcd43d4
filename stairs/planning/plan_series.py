"""A plan's time series as columns: what the Arrow result holds, and how a client reads it back."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from stairs.planning.plan_result import StrategyPlan
    from stairs.planning.request import OutputsSpec

__all__ = ["SERIES_UNITS", "read_series", "series_columns", "series_from_document"]

SERIES_UNITS = {
    "t": "s",
    "theta": "rad",
    "point": "m",
    "target": "m",
    "zmp_x": "m",
    "zmp": "m",
    "support_min": "m",
    "support_max": "m",
    "configuration": "m and rad (Pinocchio q: base position [m], base quaternion, joints [rad])",
    "ik_iterations": "1",
    "ik_residual": "m",
}
"""Unit of each kind of column (``points.A1.x`` is a ``point``, ``joints.theta3`` a ``theta``)."""


def series_columns(sp: StrategyPlan, wanted: OutputsSpec) -> dict[str, np.ndarray]:
    """The strategy's per-sample series that ``wanted`` asks for, one array per column, named
    as the JSON document nests them (``joints.theta1``, ``points.A1.x``, ``targets.A1.z``,
    ``zmp_x``, ``zmp.multibody_x``, ``zmp.plane_z``, ``support_x.min``, ``configuration`` (n, nq),
    ``ik.iterations.leg1``, ...)."""
    from stairs.robot.model import POINTS

    out: dict[str, np.ndarray] = {}
    if wanted.joints or wanted.points or wanted.targets or wanted.zmp:
        out["t"] = sp.t
    if wanted.joints:
        out.update({f"joints.theta{i + 1}": sp.joints[:, i] for i in range(sp.joints.shape[1])})
    if wanted.points:
        for name in POINTS:
            out[f"points.{name}.x"], out[f"points.{name}.z"] = sp.points[name][:, 0], sp.points[name][:, 1]
    if wanted.targets:
        for name, value in sp.targets.items():
            out[f"targets.{name}.x"], out[f"targets.{name}.z"] = value[:, 0], value[:, 1]
    if wanted.zmp:
        out["zmp_x"] = sp.zmp_x
        out["zmp.multibody_x"], out["zmp.plane_z"] = sp.zmp_x_multibody, sp.zmp_plane_z
        out["support_x.min"], out["support_x.max"] = sp.support[0], sp.support[1]
    if wanted.configuration and sp.configuration is not None:
        out["configuration"] = sp.configuration
    if wanted.ik:
        for k in range(2):
            out[f"ik.iterations.leg{k + 1}"] = sp.ik_iterations[k]
            out[f"ik.residual.leg{k + 1}"] = sp.ik_residual[k]
    return out


def read_series(data: bytes) -> dict[str, dict[str, np.ndarray]]:
    """Columns per strategy from the Arrow IPC stream of an ``arrow`` result (one record batch
    per strategy, its name in the batch's ``strategy`` column); ``configuration`` as (n, nq)."""
    import pyarrow as pa

    out: dict[str, dict[str, np.ndarray]] = {}
    with pa.ipc.open_stream(data) as reader:
        for batch in reader:
            strategy = str(batch.column("strategy")[0])
            columns: dict[str, np.ndarray] = {}
            for name, column in zip(batch.schema.names, batch.columns, strict=True):
                if name == "strategy":
                    continue
                if pa.types.is_fixed_size_list(column.type):
                    width = column.type.list_size
                    columns[name] = column.flatten().to_numpy().reshape(-1, width)
                else:
                    columns[name] = column.to_numpy()
            out[strategy] = columns
    return out


def series_from_document(document: dict[str, Any]) -> dict[str, dict[str, np.ndarray]]:
    """The same columns from a ``json`` result document's nested lists."""
    out: dict[str, dict[str, np.ndarray]] = {}
    for strategy, body in document.get("plans", {}).items():
        columns: dict[str, np.ndarray] = {}
        if "t" in body:
            columns["t"] = np.asarray(body["t"], dtype=float)
        for name, values in body.get("joints", {}).items():
            columns[f"joints.{name}"] = np.asarray(values, dtype=float)
        for group in ("points", "targets"):
            for name, xz in body.get(group, {}).items():
                a = np.asarray(xz, dtype=float).reshape(-1, 2)
                columns[f"{group}.{name}.x"], columns[f"{group}.{name}.z"] = a[:, 0], a[:, 1]
        if "zmp_x" in body:
            columns["zmp_x"] = np.asarray(body["zmp_x"], dtype=float)
            columns["support_x.min"] = np.asarray(body["support_x"]["min"], dtype=float)
            columns["support_x.max"] = np.asarray(body["support_x"]["max"], dtype=float)
        for name, values in body.get("zmp", {}).items():
            columns[f"zmp.{name}"] = np.asarray(values, dtype=float)
        if "configuration" in body:
            columns["configuration"] = np.asarray(body["configuration"], dtype=float)
        for kind in ("iterations", "residual"):
            for leg, values in body.get("ik", {}).get(kind, {}).items():
                columns[f"ik.{kind}.{leg}"] = np.asarray(values, dtype=int if kind == "iterations" else float)
        out[strategy] = columns
    return out
