"""Machine-readable outputs: ``results.json`` and ``traceability.csv``."""

from __future__ import annotations

import csv
import io
import json
import math
from typing import Any

#: Columns of traceability.csv, in order. One unit per row: value, threshold and margin are
#: in that row's ``unit`` (the metric's; a criterion without a case: its threshold's own),
#: the threshold also as the requirement wrote it.
CSV_COLUMNS = ("requirement", "requirement_status", "criterion", "case", "verdict", "unit",
               "value_in_unit", "operator", "threshold_in_unit", "margin_in_unit", "margin_pct",
               "threshold_as_written")


def one_unit_row(row: dict) -> dict:
    """A trace-matrix row with value, threshold and margin in one unit (``unit``)."""
    from ..units import value_in_unit

    threshold, unit = value_in_unit(row.get("threshold"), row.get("unit"))
    return {**row, "unit": unit, "value_in_unit": row.get("value"),
            "threshold_in_unit": threshold, "margin_in_unit": row.get("margin"),
            "threshold_as_written": row.get("threshold")}


def _clean(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def render_json(results: dict) -> str:
    """Indented JSON (NaN/inf become null, keys in document order)."""
    return json.dumps(_clean(results), indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def render_csv(results: dict) -> str:
    """The trace matrix: one row per requirement criterion x case (uncovered: empty case)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for row in map(one_unit_row, results["matrix"]):
        writer.writerow(["" if row.get(k) is None else
                         (repr(row[k]) if isinstance(row[k], float) else row[k])
                         for k in CSV_COLUMNS])
    return buf.getvalue()
