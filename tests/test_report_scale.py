"""What keeps a large project's outputs small (issue 25): shared spectra, condensed input
records, the line-per-entry results.json, figures shared by content, a bounded margin chart.
Oracles: the standard library's ``json`` parser, round trips, and counts made here from the
documents' own structure."""

from __future__ import annotations

import copy
import json
import math

from hypothesis import given, settings
from hypothesis import strategies as st

from fgs_verify.report import plots
from fgs_verify.report.tables import render_json
from fgs_verify.report.view import build_view
from fgs_verify.trace.inputs import LONG_TEXT_CHARS, condensed, field_changes
from fgs_verify.trace.spectra import share_spectra, spectra_by_id, with_spectra

from results_docs import case_record, minimal_results

# --- shared spectra --------------------------------------------------------------------------

series = st.lists(st.floats(0.01, 10.0, allow_nan=False), min_size=1, max_size=4)


@st.composite
def cases_with_spectra(draw):
    """Cases whose cross-checks draw their series from a small pool (so some repeat)."""
    pool = draw(st.lists(series, min_size=1, max_size=3))
    out = []
    for k in range(draw(st.integers(0, 6))):
        checks = []
        for _ in range(draw(st.integers(0, 2))):
            f = draw(st.sampled_from(pool))
            checks.append({"window_s": 310.0, "unit": "arcsec", "f_hz": list(f),
                           "psd_arcsec2_per_hz": [[v, 2 * v] for v in f]})
        out.append({"id": f"VC-{k}", "cross_check": checks or draw(st.sampled_from([None, []]))})
    return out


@settings(max_examples=80, deadline=None)
@given(cases_with_spectra())
def test_shared_spectra_hold_each_series_once_and_give_every_case_back(cases):
    original = copy.deepcopy(cases)
    spectra = share_spectra(cases)
    distinct = {json.dumps([e["f_hz"], e["psd_arcsec2_per_hz"]]) for c in original
                for e in c["cross_check"] or []}
    assert len(spectra) == len(distinct)
    assert [s["id"] for s in spectra] == [f"PSD-{k:02d}" for k in range(1, len(spectra) + 1)]
    assert not any("f_hz" in e for c in cases for e in c["cross_check"] or [])
    by_id = spectra_by_id({"spectra": spectra})
    back = [with_spectra(c, by_id) for c in cases]
    for c in back:   # the series inline again, beside the spectrum's id
        for e in c["cross_check"] or []:
            assert e.pop("spectrum") in by_id
    assert back == original


# --- condensed input records -----------------------------------------------------------------

texts = st.text(max_size=3) | st.text(min_size=LONG_TEXT_CHARS - 2, max_size=LONG_TEXT_CHARS + 40)
contents = st.recursive(
    st.none() | st.booleans() | st.integers(-3, 3) | texts,
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(
        st.sampled_from(["id", "statement", "notes", "criteria", "x"]), inner, max_size=3),
    max_leaves=8)


@settings(max_examples=150, deadline=None)
@given(contents, contents)
def test_condensed_contents_name_the_same_changed_fields(a, b):
    """``status`` compares condensed records: the fields it names are those of the whole
    contents, and condensing twice changes nothing."""
    assert field_changes(condensed(a), condensed(b)) == field_changes(a, b)
    assert condensed(condensed(a)) == condensed(a)


def test_a_long_text_is_kept_by_digest_and_a_short_one_verbatim():
    import hashlib

    long = "x" * (LONG_TEXT_CHARS + 1)
    rec = condensed({"id": "GB-FGS-010-K000", "threshold": 0.03, "notes": long,
                     "items": ["short", long]})
    assert rec["id"] == "GB-FGS-010-K000" and rec["threshold"] == 0.03
    assert rec["notes"] == f"<text {hashlib.sha256(long.encode()).hexdigest()[:16]}>"
    assert rec["items"] == ["short", rec["notes"]] and len(rec["notes"]) < LONG_TEXT_CHARS
    assert condensed(long + "y") != rec["notes"]


# --- results.json: one line per entry ---------------------------------------------------------

def test_results_json_is_one_line_per_top_level_entry_and_parses_back():
    doc = minimal_results([case_record(id=f"VC-{k}", title="é ü", value=float(k))
                           for k in range(3)])
    doc["cases"][1]["value"] = math.nan           # written as null
    text = render_json(doc)
    back = json.loads(text)
    expected = copy.deepcopy(doc)
    expected["cases"][1]["value"] = None
    assert back == expected and list(back) == list(doc)          # key order kept
    lines = text.splitlines()
    assert lines[0] == "{" and lines[-1] == "}"
    case_lines = [ln for ln in lines if ln.startswith('{"id":"VC-')]
    assert len(case_lines) == 3 and all(json.loads(ln.rstrip(",")) for ln in case_lines)
    assert "é ü" in text                                     # UTF-8, not \u escapes
    assert len(text) < 0.75 * len(json.dumps(expected, indent=2, ensure_ascii=False))


# --- figures shared by content; the margin chart bounded -------------------------------------

def _project(copies: int) -> dict:
    """A results document of ``copies`` renamed copies of one requirement and its case with
    per-run values and an evidence curve (the same evidence in every copy)."""
    cases, reqs = [], []
    for k in range(copies):
        cid, rid = f"VC-A-K{k:03d}", f"GB-A-K{k:03d}"
        runs = [{"seed": s, "elevation_deg": None, "value": 1.0 + 0.1 * s, "status": "ok",
                 "reason": ""} for s in range(3)]
        cases.append(case_record(
            id=cid, verifies=[rid], metric="m", unit="mas", value=1.2, verdict="pass",
            threshold=2.0, operator="<", margin=0.8 - 0.01 * k, margin_pct=40.0 - k,
            runs=runs, seeds=[0, 1, 2], scenario={"model": "m"}, window={},
            evidence={"x": [1.0, 2.0], "y": [1.1, 1.2], "x_label": "x", "title": "curve"}))
        reqs.append({"id": rid, "title": "t", "statement": "s", "rationale": "", "source": "",
                     "parents": [], "method": "analysis", "spec_status": "approved",
                     "tags": [], "notes": "", "status": "verified", "criteria": [],
                     "cases": [cid], "file": "", "sha256": "sha256:" + "0" * 64})
    doc = minimal_results(cases)
    doc["requirements"] = reqs
    return doc


def test_cases_with_the_same_evidence_share_their_drawings():
    one, many = build_view(_project(1)), build_view(_project(40))
    per_case = {"runs", "curve"}
    assert {f.kind for f in one.figures} == per_case | {"margins"}
    assert sorted(f.kind for f in many.figures) == sorted(f.kind for f in one.figures)
    shown = [ref for r in many.requirements for c in r.cases for ref in c.figures]
    assert len(shown) == 2 * 40                          # every case still shows its figures
    assert all(ref.caption.startswith(c.id + ": ") for r in many.requirements
               for c in r.cases for ref in c.figures)    # the caption names the case


def test_the_margin_chart_shows_the_smallest_margins_past_its_page():
    doc = _project(plots.MARGIN_ROWS_MAX + 25)
    payload = plots.margin_payload(doc["cases"])
    margins = sorted(c["margin_pct"] for c in doc["cases"])
    assert payload["of"] == len(doc["cases"])
    assert [r["margin_pct"] for r in payload["rows"]] == margins[:plots.MARGIN_ROWS_MAX]
    _, height_in = plots.design_size_in("margins", payload)
    assert height_in < 10.0                              # fits an A4 page's text height
    small = plots.margin_payload(_project(3)["cases"])
    assert "of" not in small and [r["id"] for r in small["rows"]] == [
        "VC-A-K000", "VC-A-K001", "VC-A-K002"]           # a small project: every case, in order


def test_the_pdf_prints_a_shared_drawing_once_and_refers_to_it_after():
    """Typst writes an SVG's paths into every page showing it: a drawing shown by 40 cases
    is printed once (one caption) and the 39 later places name it and its page."""
    import io
    import re

    import pypdf

    from fgs_verify.report.figures import render_figures
    from fgs_verify.report.pdf import render_pdf

    view = build_view(_project(40))
    svgs = {k: f.print_svg for k, f in render_figures(view.figures, ["print"]).items()}
    reader = pypdf.PdfReader(io.BytesIO(render_pdf(view, svgs)))
    text = " ".join(" ".join(p.extract_text().split()) for p in reader.pages)
    captions = re.findall(r"Figure (\d+): (VC-A-K\d{3}|Margin)", text)
    assert [int(n) for n, _ in captions] == list(range(1, len(view.figures) + 1))
    assert {who for _, who in captions} == {"VC-A-K000", "Margin"}   # printed at first use
    # each of the 39 later cases names both drawings (a line may run across a page break)
    assert text.count("(Figure 2, page") == text.count("(Figure 3, page") == 39
    pages = {int(p) for p in re.findall(r"\(Figure [23], page (\d+)\)", text)}
    first_page = next(i for i, p in enumerate(reader.pages, 1)
                      if "Figure 2:" in " ".join(p.extract_text().split()))
    assert len(pages) == 1 and pages <= {first_page, first_page - 1}


def _failing(copies: int) -> dict:
    """``copies`` failed requirements, each with one failing case that has a reason."""
    doc = _project(copies)
    for r, c in zip(doc["requirements"], doc["cases"], strict=True):
        r["status"] = "failed"
        r["criteria"] = [{"id": "main", "metric": "m", "operator": "<", "threshold": "2 mas",
                          "conditions": {}, "status": "failed", "cases": [c["id"]]}]
        c.update(verdict="fail", reason="REASON-TEXT", statistic="max", checks=[{
            "requirement": r["id"], "criterion": "main", "operator": "<", "threshold": 2.0,
            "threshold_text": "2 mas", "verdict": "fail", "margin": -1.0, "margin_pct": -50.0,
            "margin_in_threshold_unit": None}])
    return doc


def test_the_summary_gives_reasons_only_while_it_stays_short():
    from fgs_verify.report.view import WHY_LINES_IN_FULL

    few = build_view(_failing(3)).problems
    assert len(few) == 3 and all("REASON-TEXT" in line for _, _, ls in few for line in ls)
    doc = _failing(WHY_LINES_IN_FULL + 1)
    second = copy.deepcopy(doc["cases"][0])                # a second unmet check of K000
    second["id"] = "VC-B-K000"
    doc["cases"].append(second)
    doc["requirements"][0]["criteria"][0]["cases"].append("VC-B-K000")
    many = build_view(doc).problems
    assert len(many) == WHY_LINES_IN_FULL + 1              # every requirement, one line each
    assert all(len(ls) == 1 and "REASON-TEXT" not in ls[0] for _, _, ls in many)
    assert many[0][2][0].endswith("margin -50 % (and 1 more: see the traceability matrix)")
    assert all(ls[0].endswith("margin -50 %") for _, _, ls in many[1:])
