"""The report's view model: display-ready values built from the results document.

Templates see only :class:`ReportView`; every string in it is plain text (the HTML
template escapes it), numbers are already formatted, figures are ``data:`` URIs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from . import plots

VERDICT_TEXT = {"pass": "PASS", "fail": "FAIL", "inconclusive": "INCONCLUSIVE",
                "error": "ERROR", "not_run": "NOT RUN", None: "no case"}
STATUS_TEXT = {"verified": "VERIFIED", "failed": "FAILED", "partial": "PARTIAL",
               "not_verified": "NOT VERIFIED"}


def fmt(value: float | None, digits: int = 4) -> str:
    """A number with ``digits`` significant digits, or an em dash for None."""
    if value is None:
        return "—"
    return f"{value:.{digits}g}"


def fmt_signed(value: float | None, digits: int = 3) -> str:
    """A signed number (``+1.23``) or an em dash."""
    if value is None:
        return "—"
    return f"{value:+.{digits}g}"


def _with_unit(value: float | None, unit: str | None) -> str:
    return f"{fmt(value)} {unit or ''}".strip() if value is not None else "—"


def _signed_with_unit(value: float | None, unit: str | None) -> str:
    return f"{fmt_signed(value)} {unit or ''}".strip() if value is not None else "—"


def _why(r: dict, cases: dict[str, dict]) -> list[str]:
    """Why a requirement is not verified: its verdict-role cases that did not pass."""
    out = []
    for cr in r["criteria"]:
        judged = [cases[cid] for cid in cr["cases"] if cid in cases
                  and cases[cid].get("role", "verdict") == "verdict"]
        if not judged:
            out.append(f"{r['id']}#{cr['id']}: no verdict case")
        for c in judged:
            # A case may check several criteria: quote the check of THIS criterion (its
            # threshold, margin and verdict), not the case's binding one.
            ch = next((x for x in c.get("checks", []) if x["requirement"] == r["id"]
                       and x["criterion"] == cr["id"]), None)
            verdict = c["verdict"]
            if ch is not None and not (verdict == "inconclusive" and ch["verdict"] in
                                       ("pass", "fail")):
                verdict = ch["verdict"]
            if verdict == "pass":
                continue
            if c["value"] is not None and ch is not None:
                out.append(f"{r['id']}#{cr['id']}: {c['id']} {VERDICT_TEXT[verdict]} - "
                           f"{c['metric']} = {_with_unit(c['value'], c['unit'])} "
                           f"({c['statistic']}), required {ch['operator']} "
                           f"{ch['threshold_text']}, margin {fmt_signed(ch['margin_pct'])} %"
                           + (f"; {c['reason']}" if c["reason"] else ""))
            else:
                out.append(f"{r['id']}#{cr['id']}: {c['id']} {VERDICT_TEXT[verdict]} - "
                           f"{c['reason']}")
    return out


def _conditions_text(conditions: dict) -> str:
    """``k = v`` pairs; nested mappings inline, None values left out."""
    def one(v):
        if isinstance(v, dict):
            return "{" + ", ".join(f"{k}: {one(x)}" for k, x in v.items() if x is not None) + "}"
        return str(v)
    return ", ".join(f"{k} = {one(v)}" for k, v in conditions.items() if v is not None)


@dataclass(frozen=True)
class Figure:
    caption: str
    uri: str


@dataclass(frozen=True)
class MatrixRow:
    requirement: str
    requirement_status: str
    criterion: str
    case: str
    role: str
    verdict: str
    value: str
    threshold: str
    margin: str
    margin_pct: str


@dataclass(frozen=True)
class CaseView:
    id: str
    anchor: str
    role: str
    title: str
    description: str
    verdict: str
    reason: str
    value: str
    checks: list[str]
    scenario: list[str]
    assumptions: list[str]
    runs: str
    figures: list[Figure]
    file: str


@dataclass(frozen=True)
class CriterionView:
    id: str
    text: str
    description: str
    status: str
    cases: str


@dataclass(frozen=True)
class RequirementView:
    id: str
    title: str
    statement: str
    rationale: str
    source: str
    parents: list[str]
    method: str
    spec_status: str
    tags: str
    status: str
    notes: str
    criteria: list[CriterionView]
    cases: list[CaseView]
    file: str


@dataclass(frozen=True)
class ReportView:
    title: str
    generated_at: str
    git: str
    version: str
    options: str
    stale: list[str]
    requirement_counts: list[tuple[str, str, int]]
    case_counts: list[tuple[str, str, int]]
    headline: str
    all_verified: bool
    margin_figure: str | None
    matrix: list[MatrixRow]
    requirements: list[RequirementView]
    scenarios: list[tuple[str, str, str, Figure | None]]
    files: list[tuple[str, str]]
    objectives: list[tuple[str, str, str]] = field(default_factory=list)
    problems: list[tuple[str, str, list[str]]] = field(default_factory=list)
    models: list[ModelView] = field(default_factory=list)
    consistency: list[ConsistencyView] = field(default_factory=list)


@dataclass(frozen=True)
class ModelView:
    """A model's readings of ambiguous points, Phase-A assumptions and warnings."""

    name: str
    file: str
    choices: list[tuple[str, str, str, str]]      # setting, value, alternatives, issue
    assumptions: list[tuple[str, str, str]]       # id, text, source
    warnings: list[str]


@dataclass(frozen=True)
class ConsistencyView:
    """Jitter budget of one model at the stability allocation, and the conflicts found."""

    model: str
    allocation: str
    rows: list[tuple[str, str, str, str, str, str, str]]
    conflicts: list[str]
    error: str


def _models_view(results: dict) -> list[ModelView]:
    return [ModelView(m["name"], m.get("file", ""),
                      [(c["setting"], c["value"], c["alternatives"], c["issue"])
                       for c in m.get("choices", [])],
                      [(a["id"], a["text"], a["source"]) for a in m.get("assumptions", [])],
                      list(m.get("warnings", []))) for m in results.get("models", [])]


def _consistency_view(results: dict) -> list[ConsistencyView]:
    out = []
    for c in results.get("consistency", []):
        rows = [(f"{b['band_nm'][0]:g}–{b['band_nm'][1]:g}", fmt(b["limit_arcsec"]),
                 fmt(b["fwhm_diffraction_arcsec"]), fmt(b["max_jitter_rms_arcsec"]),
                 fmt(b.get("fwhm_at_allocation_arcsec")),
                 fmt(b.get("max_jitter_rms_arcsec_strehl")), fmt(b.get("strehl_at_allocation")))
                for b in c.get("bands", [])]
        alloc = c.get("allocation_arcsec")
        out.append(ConsistencyView(
            c.get("model", ""), f"{fmt(alloc)} arcsec RMS per axis, from "
                                f"{c.get('allocation_source', '?')}" if alloc is not None else "?",
            rows, [k["message"] for k in c.get("conflicts", [])], c.get("error", "")))
    return out


def _case_view(c: dict, req_id: str, scen_figs: dict[str, Figure | None]) -> CaseView:
    unit = c.get("unit") or ""
    value = (f"{fmt(c['value'])} {unit} ({c['statistic']} over {len(c['runs'])} run(s))".replace(
        "  ", " ")
             if c.get("value") is not None else "—")
    checks = []
    for ch in c["checks"]:
        mu = ch.get("margin_in_threshold_unit")
        alt = f" = {fmt_signed(mu['value'])} {mu['unit']}" if mu and mu["unit"] != unit else ""
        checks.append(f"{ch['requirement']}#{ch['criterion']}: {c['metric']} {ch['operator']} "
                      f"{ch['threshold_text']} ({fmt(ch['threshold'])} {unit}) -> "
                      f"{VERDICT_TEXT[ch['verdict']]}, margin {fmt_signed(ch['margin'])} "
                      f"{unit}{alt} ({fmt_signed(ch['margin_pct'])} %)")
    sc = c["scenario"]
    scen = [f"model: {sc['model']} ({c.get('model_file') or '?'})"]
    simulated = bool(c.get("seeds"))   # optics-only cases draw no seeds
    for key, label, unit_text in (("controller", "controller", ""), ("sensors", "sensors", ""),
                                  ("disturbance", "disturbance", ""),
                                  ("duration_s", "simulated duration", " s"),
                                  ("elevation_deg", "elevation", " deg")):
        if sc.get(key) is not None and (simulated or key == "elevation_deg"):
            scen.append(f"{label}: {sc[key]}{unit_text}")
    if c.get("seeds"):
        scen.append(f"Monte Carlo: {len(c['seeds'])} seed(s) {c['seeds'][0]}..{c['seeds'][-1]}")
    if c["window"].get("settle_s"):
        scen.append(f"window: first {c['window']['settle_s']} s excluded (settling)")
    shown = {k: v for k, v in (c.get("conditions") or {}).items() if v is not None}
    if shown:
        scen.append(f"conditions: {_conditions_text(shown)}")
    statuses = [r["status"] for r in c["runs"]]
    runs = f"{len(statuses)} run(s): " + ", ".join(
        f"{statuses.count(s)} {s}" for s in ("ok", "not_run", "inconclusive", "error")
        if statuses.count(s))
    figs = []
    band_stat = (c.get("conditions") or {}).get("statistic")
    curve_caption = ("Evidence across the band (sub-bands of the criterion's band; the value "
                     + ("is the flux-weighted band average, not a sub-band value)"
                        if band_stat == "band_average" else "is the worst)"))
    for maker, caption in ((plots.runs_chart, "Per-run values"),
                           (plots.elevation_chart, "Elevation sweep"),
                           (plots.curve_chart, curve_caption)):
        uri = maker(c)
        if uri:
            figs.append(Figure(caption, uri))
    for sid in c.get("scenario_ids", [])[:1]:
        if scen_figs.get(sid):
            figs.append(scen_figs[sid])
    return CaseView(id=c["id"], anchor=f"{req_id}--{c['id']}", role=c.get("role", "verdict"),
                    title=c["title"],
                    description=c.get("description", ""), verdict=c["verdict"],
                    reason=c.get("reason", ""), value=value, checks=checks, scenario=scen,
                    assumptions=list(c.get("assumptions", [])), runs=runs, figures=figs,
                    file=c.get("file", ""))


def build_view(results: dict, stale: list[str] | None = None) -> ReportView:
    """Build the view model of ``results`` (a results document)."""
    prov = results.get("provenance", {})
    git = prov.get("git", {})
    cases = {c["id"]: c for c in results["cases"]}
    scen_figs: dict[str, Figure | None] = {}
    scen_rows = []
    for s in results.get("scenarios", []):
        uri = plots.series_chart(s)
        fig = Figure(f"Evidence: {s['id']} time series (first run)", uri) if uri else None
        scen_figs[s["id"]] = fig
        scen_rows.append((s["id"], s["label"], f"{s['simulations']} simulation(s), "
                                                f"status {s['status']}", fig))
    objectives = {o["id"]: o for o in results.get("objectives", [])}
    reqs = []
    for r in results["requirements"]:
        crits = [CriterionView(cr["id"], f"{cr['metric']} {cr['operator']} {cr['threshold']}"
                               + (f" ({_conditions_text(cr['conditions'])})"
                                  if cr["conditions"] else ""),
                               cr.get("description", ""), cr["status"],
                               ", ".join(cr["cases"]) or "no case") for cr in r["criteria"]]
        parents = [f"{p}: {objectives[p]['title']}" if p in objectives else p
                   for p in r["parents"]]
        reqs.append(RequirementView(
            id=r["id"], title=r["title"], statement=r["statement"], rationale=r["rationale"],
            source=r.get("source", ""), parents=parents, method=r["method"],
            spec_status=r["spec_status"], tags=", ".join(r["tags"]), status=r["status"],
            notes=r.get("notes", ""), criteria=crits,
            cases=[_case_view(cases[cid], r["id"], scen_figs) for cid in r["cases"]
                   if cid in cases],
            file=r.get("file", "")))
    matrix = [MatrixRow(m["requirement"], m["requirement_status"], m["criterion"],
                        m["case"] or "—", m.get("role") or "", m["verdict"] or "none",
                        _with_unit(m["value"], m["unit"]),
                        f"{m['operator']} {m['threshold']}",
                        _signed_with_unit(m["margin"], m["unit"]),
                        fmt_signed(m["margin_pct"])) for m in results["matrix"]]
    summ = results["summary"]
    rc, cc = summ["requirements"], summ["cases"]
    n_req = sum(rc.values())
    headline = (f"{rc.get('verified', 0)} of {n_req} requirement(s) verified, "
                f"{rc.get('failed', 0)} failed, {rc.get('partial', 0)} partial, "
                f"{rc.get('not_verified', 0)} not verified; "
                f"{summ.get('simulations', 0)} simulation(s) in "
                f"{summ.get('scenarios', 0)} scenario(s)")
    opts = prov.get("options", {})
    return ReportView(
        title="GigaBIT FGS verification report",
        generated_at=results.get("generated_at", ""),
        git=f"{git.get('commit', 'unknown')}" + (" (uncommitted changes)" if git.get("dirty")
                                                 else ""),
        version=str(prov.get("package_version", "")),
        options=", ".join(f"{k} = {'none' if v is None else v}" for k, v in opts.items())
        or "defaults",
        stale=list(stale or []),
        requirement_counts=[(s, STATUS_TEXT[s], rc.get(s, 0)) for s in STATUS_TEXT],
        case_counts=[(v, VERDICT_TEXT[v], cc.get(v, 0)) for v in
                     ("pass", "fail", "inconclusive", "error", "not_run")],
        headline=headline, all_verified=n_req > 0 and rc.get("verified", 0) == n_req,
        margin_figure=plots.margin_chart(results["cases"]), matrix=matrix,
        requirements=reqs, scenarios=scen_rows,
        files=[(p, sha[:12]) for p, sha in prov.get("files", {}).items()],
        objectives=[(o["id"], o["title"], o.get("statement", "")) for o in
                    results.get("objectives", [])],
        problems=[(r["id"], r["status"], _why(r, cases)) for r in results["requirements"]
                  if r["status"] != "verified"],
        models=_models_view(results), consistency=_consistency_view(results))
