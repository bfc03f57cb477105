"""Results documents for the tests of their readers: schemas 1 and 2 written from a
schema-3 document, independently of :mod:`fgs_verify.trace.reading` (so its upgrades are
checked against transformations they did not make)."""

from __future__ import annotations

import copy

PREFIX = "sha256:"


def _bare(value):
    assert isinstance(value, str) and value.startswith(PREFIX), value
    return value[len(PREFIX):]


def as_schema_2(doc: dict, root=None) -> dict:
    """``doc`` (schema 3) as fgs-verify f37c8e5 wrote it: each cross-check's spectrum inline
    (``f_hz``, ``psd_arcsec2_per_hz``; no ``spectra``) and, with the project ``root``, the
    inputs' whole validated contents (their long texts verbatim), ``schema_version`` 2."""
    old = copy.deepcopy(doc)
    old["schema_version"] = 2
    spectra = {s["id"]: s for s in old.pop("spectra", None) or []}
    for c in old["cases"]:
        for entry in c.get("cross_check") or []:
            s = spectra[entry.pop("spectrum")]
            entry["f_hz"], entry["psd_arcsec2_per_hz"] = s["f_hz"], s["psd_arcsec2_per_hz"]
    if root is not None:
        from fgs_verify.api import load_project
        from fgs_verify.trace.inputs import input_files

        full = {f.path: f.content for f in input_files(load_project(root))}
        for path, entry in old["inputs"].items():
            entry["content"] = full[path]
    return old


def as_schema_1(doc: dict, root=None) -> dict:
    """``doc`` (schema 3) as fgs-verify 320f10e wrote it: :func:`as_schema_2` with the file
    digests of ``provenance.files``, ``requirements[].sha256``, ``cases[].sha256`` and
    ``cases[].model_sha256`` as bare hex, ``schema_version`` 1."""
    old = as_schema_2(doc, root)
    old["schema_version"] = 1
    old["provenance"]["files"] = {k: _bare(v) for k, v in old["provenance"]["files"].items()}
    for r in old["requirements"]:
        r["sha256"] = _bare(r["sha256"])
    for c in old["cases"]:
        c["sha256"] = _bare(c["sha256"])
        if c["model_sha256"] is not None:
            c["model_sha256"] = _bare(c["model_sha256"])
    return old


def case_record(**fields) -> dict:
    """One ``cases[]`` entry of a valid schema-3 document (an optics-like case without runs),
    with ``fields`` replacing its defaults."""
    return {"id": "VC-1", "title": "", "description": None, "verifies": [], "links": [],
            "metric": "m", "unit": "", "statistic": "value", "conditions": {}, "value": None,
            "verdict": "not_run", "reason": "", "threshold": None, "threshold_text": None,
            "operator": None, "margin": None, "margin_pct": None, "uncertainty": 0.0,
            "role": "verdict", "checks": [], "statistics": None, "window_values": [],
            "cross_check": None, "runs": [], "seeds": [], "scenario": {}, "window": {},
            "scenario_ids": [], "assumptions": [], "tags": [], "evidence": None,
            "file": "verification/VC-1.yaml", "sha256": PREFIX + "0" * 64, "model_file": None,
            "model_sha256": None, **fields}


def minimal_results(cases: list[dict]) -> dict:
    """A valid schema-3 results document holding only ``cases`` (for readers' tests)."""
    return {"schema": "fgs-verify/results", "schema_version": 3,
            "generated_at": "2026-01-01T00:00:00Z",
            "provenance": {"git": {"commit": "unknown", "dirty": None},
                           "package_version": "0", "python": "3", "numpy": "2",
                           "options": {}, "files": {},
                           "simulation_code": {"version": "0", "source_digest": PREFIX + "0" * 64,
                                               "environment": {}}},
            "summary": {"requirements": {}, "cases": {}, "simulations": 0, "scenarios": 0,
                        "exit_code": 0},
            "objectives": [], "requirements": [], "cases": cases, "scenarios": [], "matrix": [],
            "models": [], "consistency": [], "inputs": {}}
