"""Build the results document (``results.json``) from the case outcomes: cases, requirement
roll-up, trace matrix, scenarios with evidence, provenance. Every renderer reads only this
document; its typed model and published schema are
:class:`fgs_verify.trace.document.ResultsDocument` (checked here before it is returned).

Top-level keys: ``schema``, ``schema_version``, ``generated_at`` (the only timestamp),
``provenance``, ``summary``, ``objectives``, ``requirements``, ``cases``, ``scenarios``,
``matrix``, ``inputs`` (``{path: {kind, digest, content}}``: the validated canonical content
of every requirement, objective, case and model file, telemetry by digest; see
:func:`fgs_verify.trace.inputs.input_files`, the same walk as ``provenance.files``),
``models`` (each model's named readings of the paper's ambiguities, Phase-A assumptions and
warnings), ``consistency`` (the jitter budget per GB-OTA-050 band at the GB-FGS-010
allocation, with the requirement pairs that cannot both hold). Values of a case are in the
metric's ``unit``; ``checks[].margin_in_threshold_unit`` repeats the margin in the unit the
requirement wrote its threshold in.
"""

from __future__ import annotations

from collections.abc import Sequence

from .. import units
from ..sim.scenario import Scenario
from ..trace.document import SCHEMA, SCHEMA_VERSION, check_results
from ..trace.inputs import input_files, inputs_record, provenance_files, relative_path
from ..trace.spectra import share_spectra
from ..trace.provenance import stamp, utc_timestamp
from .consistency import model_sections, requirement_consistency
from .project import Project
from .runner import CaseOutcome
from .verdicts import STATUSES, VERDICTS, criterion_status, requirement_status

__all__ = ["SCHEMA", "SCHEMA_VERSION", "build_results", "criterion_terms", "exit_code_for"]


def _threshold_unit_margin(check, unit: str) -> dict | None:
    """The margin expressed in the unit the requirement wrote its threshold in."""
    if check.margin is None:
        return None
    target = str(units.parse_quantity(check.threshold_text).unit)
    m = units.parse_quantity(f"{check.margin!r} {unit}" if unit else check.margin)
    try:
        return {"value": units.convert(m, target), "unit": target}
    except ValueError:
        return None


def _rounded(evidence: dict | None) -> dict | None:
    """Evidence curves with 6 significant digits (small, deterministic JSON)."""
    if not evidence:
        return None
    return {k: ([float(f"{v:.6g}") for v in val] if isinstance(val, list) else val)
            for k, val in evidence.items()}


def _scenario_ids(scenarios: dict[Scenario, dict]) -> dict[Scenario, str]:
    return {k: f"S{i + 1:02d}" for i, k in enumerate(scenarios)}


def _case_record(o: CaseOutcome, project: Project, sids: dict) -> dict:
    spec, root = o.case.spec, project.root
    binding = min(o.checks, key=lambda c: (c.margin_pct if c.margin_pct is not None
                                           else c.margin)) if o.checks else None
    sc = spec.scenario
    return {
        "id": spec.id, "title": spec.title, "description": spec.description,
        "verifies": list(o.case.requirement_ids), "links": list(spec.verifies),
        "metric": spec.metric, "unit": o.unit, "statistic": _statistic_name(o),
        "conditions": o.case.conditions.model_dump(mode="json") if o.case.conditions else {},
        "value": o.value, "verdict": o.verdict, "reason": o.reason,
        "threshold": binding.threshold if binding else None,
        "threshold_text": binding.threshold_text if binding else None,
        "operator": binding.operator if binding else None,
        "margin": binding.margin if binding else None,
        "margin_pct": binding.margin_pct if binding else None,
        "uncertainty": o.case.uncertainty, "role": spec.role,
        "checks": [{"requirement": c.requirement_id, "criterion": c.criterion_id,
                    "operator": c.operator, "threshold": c.threshold,
                    "threshold_text": c.threshold_text, "verdict": c.verdict,
                    "margin": c.margin, "margin_pct": c.margin_pct,
                    "margin_in_threshold_unit": _threshold_unit_margin(c, o.unit),
                    **({"value": c.value, "statistics": c.statistics}
                       if c.statistics is not None else {})}
                   for c in o.checks],
        "statistics": binding.statistics if binding else None,
        "window_values": list(binding.window_values) if binding else [],
        "cross_check": o.cross_check,
        "runs": [{"seed": r.seed, "elevation_deg": r.elevation_deg, "value": r.value,
                  "status": r.status, "reason": r.reason} for r in o.runs],
        "seeds": sorted({r.seed for r in o.runs if r.seed is not None}),
        "scenario": sc.model_dump(mode="json"), "window": spec.window.model_dump(mode="json"),
        "scenario_ids": [sids[k] for k in o.scenario_keys if k in sids],
        "assumptions": list(spec.assumptions), "tags": list(spec.tags),
        "evidence": _rounded(o.evidence),
        "file": relative_path(o.case.path, root), "sha256": o.case.sha256,
        "model_file": relative_path(o.case.model_path, root) if o.case.model_path else None,
        "model_sha256": project.model_hashes.get(o.case.model_path),
    }


#: Criterion fields of the ECSS pointing and statistical terms (results ``criteria[].terms``).
TERMS = ("index", "window_s", "placement", "step_s", "separation_s", "axis", "interpretation",
         "probability", "confidence")


def criterion_terms(crit) -> dict:
    """The pointing / statistical terms a criterion states (empty for a plain one)."""
    if getattr(crit, "index", None) is None and getattr(crit, "probability", None) is None:
        return {}
    out = {k: getattr(crit, k) for k in TERMS if getattr(crit, k, None) is not None}
    if crit.index is not None:
        out.setdefault("axis", "both-max")
    return out


def _statistic_name(o: CaseOutcome) -> str:
    """The case's statistic over runs; for confidence-bounded criteria the P_C-quantile of
    the population their interpretation counts (e.g. ``p95, mixed``)."""
    stats = next((c.statistics for c in o.checks if c.statistics), None)
    if stats is None:
        return o.case.spec.statistic
    return f"p{100 * stats['probability']:g}, {stats['interpretation']}"


def _criterion_cases(project: Project, cases: dict[str, dict]) -> dict[tuple, list[dict]]:
    """``{(requirement id, criterion id): [case records linked to it]}``, cases in ``cases``
    order (one pass over the links: a scan of every case per criterion took 0.4 s at 248
    requirements and 682 cases, issue 25)."""
    index: dict[tuple, list[dict]] = {}
    for c in cases.values():
        seen = set()
        for link in project.cases[c["id"]].links:
            key = (link.requirement_id, link.criterion_id)
            if key not in seen:
                seen.add(key)
                index.setdefault(key, []).append(c)
    return index


def _requirement_record(rid: str, project: Project, cases: dict[str, dict],
                        linked_cases: dict[tuple, list[dict]]) -> dict:
    r = project.requirements[rid]
    crits, statuses = [], []
    for crit in r.spec.criteria:
        linked = linked_cases.get((rid, crit.id), [])
        verdicts = [_verdict_for(c, rid, crit.id) for c in linked if c["role"] == "verdict"]
        status = criterion_status(verdicts)
        statuses.append(status)
        crits.append({"id": crit.id, "description": crit.description, "metric": crit.metric,
                      "operator": crit.operator, "threshold": crit.threshold,
                      "conditions": crit.conditions, "status": status,
                      "terms": criterion_terms(crit),
                      "cases": [c["id"] for c in linked]})
    return {
        "id": rid, "title": r.spec.title, "statement": r.spec.statement,
        "rationale": r.spec.rationale, "source": r.spec.source, "parents": r.spec.parents,
        "method": r.spec.method, "spec_status": r.spec.status, "tags": r.spec.tags,
        "notes": r.spec.notes, "status": requirement_status(statuses), "criteria": crits,
        "cases": sorted({cid for c in crits for cid in c["cases"]}),
        "file": relative_path(r.path, project.root), "sha256": r.sha256,
    }


def _verdict_for(case: dict, rid: str, cid: str) -> str:
    """A case's verdict for one criterion: its check's verdict, or the case verdict when it
    has no checks (not_run / error / inconclusive before any comparison)."""
    for ch in case["checks"]:
        if ch["requirement"] == rid and ch["criterion"] == cid:
            return "inconclusive" if case["verdict"] == "inconclusive" and ch["verdict"] in (
                "pass", "fail") else ch["verdict"]
    return case["verdict"]


def _matrix(requirements: list[dict], cases: dict[str, dict]) -> list[dict]:
    rows = []
    for r in requirements:
        for crit in r["criteria"]:
            if not crit["cases"]:
                rows.append({"requirement": r["id"], "requirement_status": r["status"],
                             "criterion": crit["id"], "case": None, "role": None,
                             "verdict": None,
                             "value": None, "unit": None, "operator": crit["operator"],
                             "threshold": crit["threshold"], "margin": None,
                             "margin_pct": None})
            for cid in crit["cases"]:
                c = cases[cid]
                ch = next((x for x in c["checks"] if x["requirement"] == r["id"]
                           and x["criterion"] == crit["id"]), None)
                rows.append({"requirement": r["id"], "requirement_status": r["status"],
                             "criterion": crit["id"], "case": cid, "role": c["role"],
                             "verdict": _verdict_for(c, r["id"], crit["id"]),
                             "value": c["value"], "unit": c["unit"],
                             "operator": crit["operator"], "threshold": crit["threshold"],
                             "margin": ch["margin"] if ch else None,
                             "margin_pct": ch["margin_pct"] if ch else None})
    return rows


def exit_code_for(document: dict) -> int:
    """0 when every requirement in the run is verified, else 1. The run covers the
    requirements it selected; a run of cases that complete no requirement (``--only`` a
    case of a requirement that has others) is 0 when every deciding case passed."""
    reqs = document.get("requirements", [])
    if not reqs:
        deciding = [c for c in document.get("cases", []) if c.get("role") != "informative"]
        return 0 if deciding and all(c["verdict"] == "pass" for c in deciding) else 1
    return 0 if all(r["status"] == "verified" for r in reqs) else 1


def build_results(project: Project, outcomes: Sequence[CaseOutcome],
                  scenarios: dict[Scenario, dict], *, requirement_ids: Sequence[str],
                  options: dict, consistency: dict | None = None) -> dict:
    """Assemble the results document (deterministic apart from ``generated_at``).
    ``consistency``: :func:`~.consistency.requirement_consistency` of ``project`` when
    already computed (it needs no simulation; None: computed here)."""
    sids = _scenario_ids(scenarios)
    cases = {o.case.spec.id: _case_record(o, project, sids) for o in outcomes}
    spectra = share_spectra(cases[k] for k in sorted(cases))   # each distinct series once
    linked = _criterion_cases(project, cases)
    requirements = [_requirement_record(rid, project, cases, linked)
                    for rid in sorted(requirement_ids)]
    root = project.root
    inputs = input_files(project)   # one walk: the bytes' and the contents' digests
    from ..campaign.fingerprint import code_identity

    provenance = stamp(root, provenance_files(inputs), options)
    provenance["simulation_code"] = code_identity()   # status: evidence made by other code
    doc = {
        "schema": SCHEMA, "schema_version": SCHEMA_VERSION, "generated_at": utc_timestamp(),
        "provenance": provenance,
        "summary": {
            "requirements": {s: sum(r["status"] == s for r in requirements) for s in STATUSES},
            "cases": {v: sum(c["verdict"] == v for c in cases.values()) for v in VERDICTS},
            "simulations": sum(s["simulations"] for s in scenarios.values()),
            "scenarios": len(scenarios),
        },
        "objectives": [{"id": o.id, "title": o.title, "statement": o.statement,
                        "parents": list(o.parents)} for _, o in sorted(project.objectives.items())],
        "requirements": requirements,
        "cases": [cases[k] for k in sorted(cases)],
        "scenarios": [{"id": sids[k], "label": k.label(), "model_file": relative_path(
            k.model, root), "controller": k.controller, "sensors": k.sensors,
            "disturbance": k.disturbance, "duration_s": k.duration_s, "settle_s": k.settle_s,
            "elevation_deg": k.elevation_deg, **v} for k, v in scenarios.items()],
        "spectra": spectra,
        "matrix": _matrix(requirements, cases),
        "models": model_sections(project),
        "consistency": (requirement_consistency(project) if consistency is None
                        else consistency),
        # validated canonical content of every input (status / diff name changed fields)
        "inputs": inputs_record(inputs),
    }
    doc["summary"]["exit_code"] = exit_code_for(doc)
    return check_results(doc)

