"""The plan's time series as an Apache Arrow IPC stream, zstd-compressed."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

from stairs.service.writers.writer import Writer

if TYPE_CHECKING:
    from stairs.planning.plan_result import Plan
    from stairs.planning.request import PlanRequest

__all__ = ["ARROW_ENCODING", "ArrowWriter"]

ARROW_ENCODING = "application/vnd.apache.arrow.stream"
"""The IANA media type of an Arrow IPC stream: the service's encoding of this reply."""


class ArrowWriter(Writer):
    """``plan.arrow``: one record batch per strategy, the columns of
    :func:`~stairs.planning.plan_series.series_columns` (float64; int32 iteration counts;
    ``configuration`` a fixed-size list of the model's nq) and a ``strategy`` column, buffers
    compressed with zstd (every Arrow reader since 2.0 reads them). The schema's metadata holds
    each column's unit and the request id. The rest of the result (request, metrics, events,
    warnings, timing) is the JSON document, which then leaves these series out.
    """

    name = "arrow"
    default_path = "plan.arrow"
    encoding = ARROW_ENCODING

    def render(self, request: PlanRequest, plan: Plan, timing: dict[str, float]) -> dict[str, bytes]:
        import numpy as np
        import pyarrow as pa

        from stairs.planning.plan_series import SERIES_UNITS, series_columns

        batches = []
        names = list(plan.plans)
        for name, sp in plan.plans.items():
            columns = series_columns(sp, request.outputs)
            # The same dictionary in every batch (a replaced one is an IPC stream feature some
            # readers lack).
            index = pa.array(np.full(sp.t.size, names.index(name), dtype=np.int8))
            arrays: dict[str, pa.Array] = {"strategy": pa.DictionaryArray.from_arrays(index, pa.array(names))}
            for key, value in columns.items():
                if value.ndim == 2:
                    flat = pa.array(np.ascontiguousarray(value, dtype=np.float64).ravel())
                    arrays[key] = pa.FixedSizeListArray.from_arrays(flat, value.shape[1])
                elif value.dtype.kind in "iu":
                    arrays[key] = pa.array(value.astype(np.int32))
                else:
                    arrays[key] = pa.array(np.asarray(value, dtype=np.float64))
            batches.append(pa.RecordBatch.from_pydict(arrays))
        units = {key: SERIES_UNITS[_kind(key)] for key in batches[0].schema.names if key != "strategy"}
        metadata = {"stairs.units": json.dumps(units), "stairs.request_id": request.id or ""}
        schema = batches[0].schema.with_metadata(metadata)
        sink = pa.BufferOutputStream()
        options = pa.ipc.IpcWriteOptions(compression="zstd")
        with pa.ipc.new_stream(sink, schema, options=options) as writer:
            for batch in batches:
                writer.write_batch(batch.replace_schema_metadata(metadata))
        return {"": sink.getvalue().to_pybytes()}


def _kind(column: str) -> str:
    """The unit's key of a column name (``points.A1.x`` -> ``point``, ``support_x.min`` ->
    ``support_min``, ``ik.residual.leg1`` -> ``ik_residual``)."""
    parts = column.split(".")
    if parts[0] == "ik":
        return f"ik_{parts[1]}"
    if parts[0] == "support_x":
        return f"support_{parts[1]}"
    return {"joints": "theta", "points": "point", "targets": "target"}.get(parts[0], parts[0])
