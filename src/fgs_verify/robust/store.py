"""The last result of each robust case, and whether it still holds (fresh / stale / never run).

``fgs-verify run --robust`` writes ``<project>/reports/robust/<CASE>/robust.json``
(atomically) with the canonical content digests of what it depends on — the case, its
model (the ``uncertainty:`` section included) and the linked requirements — computed and
compared exactly as the trade studies' (:func:`fgs_verify.trade.plan.input_digests`,
:func:`fgs_verify.trade.report.input_changes`). A plain ``fgs-verify run`` runs no robust
case: :func:`robust_entries` reads those files and labels each robust case of the project
fresh, stale (with the reasons) or never run, for the summary and the report's "Design
guidance" and "Robust verdicts" sections (entries ``{"kind": "robust", ...}`` beside the
trades'; not part of results.json).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

SCHEMA = "fgs-verify/robust"


def result_path(root: str | Path, case_id: str) -> Path:
    """Where the robust result of ``case_id`` is kept."""
    return Path(root) / "reports" / "robust" / case_id / "robust.json"


def _digests(project, case) -> dict:
    from ..trade.plan import input_digests

    return input_digests(project, case, project.models[case.model_path])


def write_result(project, case, record: dict, generated_at: str) -> Path:
    """Write ``record`` (:func:`~.run.run_robust_case`) with its digests and time."""
    from ..interchange.files import write_atomic

    doc = {**record, "generated_at": generated_at,
           "provenance": {"digests": _digests(project, case)}}
    path = result_path(project.root, case.spec.id)
    write_atomic(path, json.dumps(doc, indent=1, sort_keys=True, allow_nan=False) + "\n")
    return path


def entry(project, case, doc: dict | None, problem: str = "") -> dict[str, Any]:
    """The summary / report entry of one robust case (``doc``: its stored record)."""
    from ..trade.report import input_changes

    base = {"kind": "robust", "name": case.spec.id, "title": case.spec.title,
            "rerun": f"fgs-verify run --robust --only {case.spec.id}"}
    if doc is None and not problem:
        return {**base, "never_run": True}
    if problem:
        return {**base, "stale": True, "stale_reasons": [problem], "record": None,
                "generated_at": None, "answer": ""}
    stored = doc.get("provenance", {}).get("digests", {})
    reasons = input_changes(stored, _digests(project, case), case.spec.id)
    return {**base, "stale": bool(reasons), "stale_reasons": reasons, "record": doc,
            "generated_at": doc.get("generated_at"), "answer": answer(doc)}


def answer(doc: dict) -> str:
    """The robust verdict in one line."""
    c = doc.get("compliance") or {}
    head = f"{doc.get('verdict', '?')}"
    if c:
        head += (f": P(compliance) {100 * c['fraction']:.3g} % over {int(c['n_units'])} runs, "
                 f"one-sided {100 * c['confidence']:g} % bounds [{100 * c['fraction_lower']:.3g}"
                 f" %, {100 * c['fraction_upper']:.3g} %] vs P_C {100 * c['probability']:g} %")
    elif doc.get("reason"):
        head += f": {doc['reason']}"
    w = doc.get("worst_case")
    if w:
        head += (f"; worst case found {w['value']:.4g} {doc.get('unit', '')} (margin "
                 f"{w['margin']:+.4g})")
    return head


def robust_entries(project) -> list[dict[str, Any]]:
    """One entry per robust case of ``project`` (by id), with its freshness."""
    out = []
    for cid, case in sorted(project.cases.items()):
        if not case.is_robust or case.model_path not in project.models:
            continue
        path = result_path(project.root, cid)
        if not path.is_file():
            out.append(entry(project, case, None))
            continue
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))
            if not isinstance(doc, dict) or doc.get("schema") != SCHEMA:
                raise ValueError("not a robust result document")
        except (OSError, UnicodeDecodeError, ValueError) as exc:
            out.append(entry(project, case, None, f"{path} cannot be read: {exc}"))
            continue
        out.append(entry(project, case, doc))
    return out


__all__ = ["SCHEMA", "answer", "entry", "result_path", "robust_entries", "write_result"]
