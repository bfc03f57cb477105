"""The report's view model: display-ready values built from the results document.

Templates see only :class:`ReportView`; every string in it is plain text (the HTML
template escapes it), numbers are already formatted. A figure is a :class:`FigureRef` (its
content key and the caption of this use); ``ReportView.figures`` lists each distinct figure
once, and :mod:`.figures` draws them (one drawing per key, however often it is shown).

One builder per section: a new section (e.g. pointing statistics) is a ``_*_view`` function
that returns its dataclass and asks ``book.add(kind, payload)`` for its figures.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from . import plots
from ..credibility.rows import credibility_rows
from .sections import cross_check_lines, pointing_figures, statistics_rows, trades_view
from ..trace.spectra import spectra_by_id, with_spectra
from .figures import FigureBook, FigureRequest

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


#: Past this many lines, the summary's "why not verified" gives one line per requirement, its
#: first unmet check without the case's reason and how many more there are (every check is in
#: the traceability matrix, every reason in its case's block): at 248 requirements the full
#: list filled 36 pages of the PDF's summary (issue 25).
WHY_LINES_IN_FULL = 40


def _problems(requirements: list[dict], cases: dict[str, dict]) -> list[tuple]:
    """(id, status, lines) of every requirement that is not verified (see :func:`_why`)."""
    bad = [r for r in requirements if r["status"] != "verified"]
    rows = [(r["id"], r["status"], _why(r, cases)) for r in bad]
    if sum(len(lines) for _, _, lines in rows) <= WHY_LINES_IN_FULL:
        return rows
    short = []
    for r in bad:
        lines = _why(r, cases, reasons=False)
        more = (f" (and {len(lines) - 1} more: see the traceability matrix)"
                if len(lines) > 1 else "")
        short.append((r["id"], r["status"], [lines[0] + more] if lines else []))
    return short


def _why(r: dict, cases: dict[str, dict], reasons: bool = True) -> list[str]:
    """Why a requirement is not verified: its verdict-role cases that did not pass
    (``reasons`` False: a valued case's line without the case's reason)."""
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
                           + (f"; {c['reason']}" if c["reason"] and reasons else ""))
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
class FigureRef:
    """One place a figure is shown: the figure's content key and this place's caption."""

    key: str
    caption: str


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
    figures: list[FigureRef]
    file: str
    #: confidence-bounded checks (see :mod:`.sections`)
    statistics: list = field(default_factory=list)
    cross_check: list[str] = field(default_factory=list)
    cross_check_warning: bool = False
    #: set when the case was shown in full under an earlier requirement: that block's
    #: anchor (this place shows the case's checks of this requirement and refers to it)
    full_at: str = ""
    full_under: str = ""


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
    margin_figure: FigureRef | None
    matrix: list[MatrixRow]
    requirements: list[RequirementView]
    scenarios: list[tuple[str, str, str]]      # id, label, runs
    files: list[tuple[str, str]]
    objectives: list[tuple[str, str, str]] = field(default_factory=list)
    problems: list[tuple[str, str, list[str]]] = field(default_factory=list)
    models: list[ModelView] = field(default_factory=list)
    consistency: list[ConsistencyView] = field(default_factory=list)
    #: third-party renderer warnings of this run (e.g. an optional system library missing)
    render_notes: list[str] = field(default_factory=list)
    #: every distinct figure of the report, once, in order of first use
    figures: list[FigureRequest] = field(default_factory=list)
    #: the trade studies found for this project (see :mod:`.sections`)
    trades: list = field(default_factory=list)
    #: document control: number, revision, title, approvers (:mod:`.document`)
    document: dict = field(default_factory=dict)
    #: the run's id: the first 12 hex digits of the sha256 of its results (time aside)
    run_id: str = ""
    #: "Design guidance": one line per trade spec with its freshness (:mod:`.sections`)
    guidance: list = field(default_factory=list)
    #: the credibility table (issue 21, :mod:`fgs_verify.credibility.rows`)
    credibility: list = field(default_factory=list)
    #: "Robust verdicts": each robust case's last result (:mod:`.robust_view`)
    robust: list = field(default_factory=list)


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


class _SeriesFigures:
    """The time-series figure of a scenario, asked for only when a case shows it."""

    def __init__(self, scenarios: list[dict], book: FigureBook) -> None:
        self._scenarios = {s["id"]: s for s in scenarios}
        self._keys: dict[str, str | None] = {}
        self._book = book

    def __call__(self, sid: str) -> FigureRef | None:
        if sid not in self._keys:
            s = self._scenarios.get(sid)
            self._keys[sid] = self._book.add("series", plots.series_payload(s)) if s else None
        key = self._keys[sid]
        return FigureRef(key, f"Evidence: {sid} time series (first run)") if key else None


def _case_view(c: dict, req_id: str, series: _SeriesFigures, book: FigureBook) -> CaseView:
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
    for kind, payload, caption in (("runs", plots.runs_payload(c), "Per-run values"),
                                   ("elevation", plots.elevation_payload(c), "Elevation sweep"),
                                   ("curve", plots.curve_payload(c), curve_caption)):
        key = book.add(kind, payload)
        if key:
            figs.append(FigureRef(key, f"{c['id']}: {caption}"))
    figs.extend(FigureRef(key, f"{c['id']}: {caption}")
                for key, caption in pointing_figures(c, book))
    for sid in c.get("scenario_ids", [])[:1]:
        fig = series(sid)
        if fig:
            figs.append(fig)
    cross, warn = cross_check_lines(c)
    return CaseView(id=c["id"], anchor=f"{req_id}--{c['id']}", role=c.get("role", "verdict"),
                    title=c["title"],
                    description=c.get("description", ""), verdict=c["verdict"],
                    reason=c.get("reason", ""), value=value, checks=checks, scenario=scen,
                    assumptions=list(c.get("assumptions", [])), runs=runs, figures=figs,
                    file=c.get("file", ""), statistics=statistics_rows(c), cross_check=cross,
                    cross_check_warning=warn)


def _reference_view(c: dict, req_id: str, full: CaseView) -> CaseView:
    """A case shown in full under an earlier requirement: its checks of ``req_id`` and a
    reference to the full block (no figure, nothing printed twice)."""
    own = [ch for ch, raw in zip(full.checks, c["checks"], strict=True)
           if raw["requirement"] == req_id]
    return CaseView(id=full.id, anchor=f"{req_id}--{full.id}", role=full.role,
                    title=full.title, description="", verdict=full.verdict,
                    reason=full.reason, value=full.value, checks=own, scenario=[],
                    assumptions=[], runs=full.runs, figures=[], file=full.file,
                    full_at=full.anchor, full_under=full.anchor.split("--", 1)[0])


def _requirement_view(r: dict, cases: dict[str, dict], objectives: dict[str, dict],
                      series: _SeriesFigures, book: FigureBook,
                      shown: dict[str, CaseView] | None = None) -> RequirementView:
    crits = [CriterionView(cr["id"], f"{cr['metric']} {cr['operator']} {cr['threshold']}"
                           + (f" ({_conditions_text(cr['conditions'])})"
                              if cr["conditions"] else "")
                           + (f" [{_conditions_text(cr['terms'])}]" if cr.get("terms") else ""),
                           cr.get("description", ""), cr["status"],
                           ", ".join(cr["cases"]) or "no case") for cr in r["criteria"]]
    parents = [f"{p}: {objectives[p]['title']}" if p in objectives else p for p in r["parents"]]
    return RequirementView(
        id=r["id"], title=r["title"], statement=r["statement"], rationale=r["rationale"],
        source=r.get("source", ""), parents=parents, method=r["method"],
        spec_status=r["spec_status"], tags=", ".join(r["tags"]), status=r["status"],
        notes=r.get("notes", ""), criteria=crits,
        cases=[_case_once(cases[cid], r["id"], series, book, shown) for cid in r["cases"]
               if cid in cases],
        file=r.get("file", ""))


def _case_once(c: dict, req_id: str, series: _SeriesFigures, book: FigureBook,
               shown: dict[str, CaseView] | None) -> CaseView:
    """The case in full the first time it is shown, a reference to that block after."""
    if shown is not None and c["id"] in shown:
        return _reference_view(c, req_id, shown[c["id"]])
    full = _case_view(c, req_id, series, book)
    if shown is not None:
        shown[c["id"]] = full
    return full


def _matrix_view(results: dict) -> list[MatrixRow]:
    return [MatrixRow(m["requirement"], m["requirement_status"], m["criterion"],
                      m["case"] or "—", m.get("role") or "", m["verdict"] or "none",
                      _with_unit(m["value"], m["unit"]), f"{m['operator']} {m['threshold']}",
                      _signed_with_unit(m["margin"], m["unit"]), fmt_signed(m["margin_pct"]))
            for m in results["matrix"]]


def run_id(results: dict) -> str:
    """The run's id: sha256 of the results apart from their time, first 12 hex digits (the
    same results give the same id; any changed value, another)."""
    import hashlib
    import json

    doc = {k: v for k, v in results.items() if k not in ("generated_at", "trades")}
    if "render_notes" in doc.get("provenance", {}):   # the renderers' notes: not the run's
        doc["provenance"] = {k: v for k, v in doc["provenance"].items() if k != "render_notes"}
    body = json.dumps(doc, sort_keys=True, default=str).encode()
    return hashlib.sha256(body).hexdigest()[:12]


def build_view(results: dict, stale: list[str] | None = None,
               document=None) -> ReportView:
    """Build the view model of ``results`` (a results document); ``document``: the
    :class:`~.document.DocumentSettings` of the cover (None: the defaults)."""
    from .document import DocumentSettings
    from .sections import guidance_view

    doc = document if document is not None else DocumentSettings()
    prov = results.get("provenance", {})
    git = prov.get("git", {})
    spectra = spectra_by_id(results)
    cases = {c["id"]: with_spectra(c, spectra) for c in results["cases"]}
    book = FigureBook()   # figures in order of first use: the summary's margin chart first
    margin_key = book.add("margins", plots.margin_payload(results["cases"]))
    series = _SeriesFigures(results.get("scenarios", []), book)
    objectives = {o["id"]: o for o in results.get("objectives", [])}
    shown: dict[str, CaseView] = {}
    reqs = [_requirement_view(r, cases, objectives, series, book, shown)
            for r in results["requirements"]]
    trades = trades_view(results, book)
    from .robust_view import robust_view

    robust = robust_view(results, book)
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
        title=doc.title,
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
        margin_figure=FigureRef(margin_key, "Margins of the judged cases, % of the threshold; "
                                "colour and label give the verdict.") if margin_key else None,
        matrix=_matrix_view(results), requirements=reqs,
        scenarios=[(s["id"], s["label"], f"{s['simulations']} simulation(s), status "
                                         f"{s['status']}") for s in results.get("scenarios", [])],
        files=[(p, sha.removeprefix("sha256:")[:12]) for p, sha in prov.get("files", {}).items()],
        objectives=[(o["id"], o["title"], o.get("statement", "")) for o in
                    results.get("objectives", [])],
        problems=_problems(results["requirements"], cases),
        models=_models_view(results), consistency=_consistency_view(results),
        render_notes=list(prov.get("render_notes", [])), figures=book.requests,
        trades=trades, document=doc.model_dump(mode="json"), run_id=run_id(results),
        guidance=guidance_view(results), credibility=credibility_rows(results),
        robust=robust)
