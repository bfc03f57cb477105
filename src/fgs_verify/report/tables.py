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


def _compact(value: Any) -> str:
    """``value`` as compact JSON; NaN/inf become null (cleaned only where the encoder
    refused one: walking every value in Python costs more than encoding it)."""
    try:
        return json.dumps(value, ensure_ascii=False, allow_nan=False, separators=(",", ":"))
    except ValueError:
        return json.dumps(_clean(value), ensure_ascii=False, allow_nan=False,
                          separators=(",", ":"))


def render_json(results: dict) -> str:
    """The document as JSON, one line per top-level field and one per element of a
    top-level list (a requirement, a case, a scenario, a matrix row: ``grep`` finds it,
    ``jq`` or ``python -m json.tool`` indent it); no other white space. NaN/inf become null,
    keys stay in document order. Written by the C encoder: an indented document was twice
    the bytes (10.7 MB at 682 cases, issue 25) and took the pure-Python encoder ~7x longer."""
    lines = []
    for key, value in results.items():
        head = _compact(key) + ":"
        if isinstance(value, list) and value:
            lines.append(head + "[\n" + ",\n".join(map(_compact, value)) + "\n]")
        else:
            lines.append(head + _compact(value))
    return "{\n" + ",\n".join(lines) + "\n}\n"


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
