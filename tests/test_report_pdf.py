"""The PDF typeset by Typst: read back with pypdf (an independent parser), it holds every
requirement, verdict and value of results.json, hostile strings verbatim, the document
control of project.yaml, the design guidance, bookmarks, the run id and page numbers on
every page; the same inputs give the same bytes; no system text library is loaded."""

from __future__ import annotations

import io
import json
import re
import subprocess
import sys
from pathlib import Path

import pypdf
import pytest

from fgs_verify.report import figures, render_all
from fgs_verify.report.document import DocumentSettings, load_document_settings
from fgs_verify.report.view import VERDICT_TEXT, build_view, fmt, run_id
from fgs_verify.report.writer import render_reports
from fgs_verify.api import load_project, run_verification

from verify_builders import FakeSimulator, empty_project, requirement, sim_case, write

#: Strings that are markup in Typst, Jinja2, HTML or LaTeX: each must print as written.
HOSTILE = ["#set text(red)", "$x^2$", "*bold*", "_under_", "a ] b", "@ref", "C:\\path\\x",
           "{{ v.title }}", "<script>alert(1)</script>", "#{1+1}", "// not a comment",
           "`raw`", "<label>", "= not a heading"]


def _text(pdf: bytes) -> tuple[list[str], pypdf.PdfReader]:
    reader = pypdf.PdfReader(io.BytesIO(pdf))
    return [p.extract_text() for p in reader.pages], reader


def _flat(pages: list[str]) -> str:
    """The text with line breaks joined (pypdf breaks where Typst wraps a line)."""
    return re.sub(r"\s+", " ", " ".join(pages))


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    """Two requirements whose statements, rationale and titles hold every hostile string;
    VC-FGS-010-01 verifies both (shown once, referenced once)."""
    root = empty_project(tmp_path_factory.mktemp("hostile"))
    statement = " | ".join(HOSTILE).replace("\\", "\\\\").replace('"', '\\"')
    write(root / "requirements" / "GB-FGS-010.yaml",
          requirement("GB-FGS-010", statement=statement,
                      extra="rationale: '" + " ~ ".join(HOSTILE[::-1]) + "'\n"))
    write(root / "requirements" / "GB-FGS-020.yaml",
          requirement("GB-FGS-020", threshold="40 mas", statement="It shall [not] #drift."))
    write(root / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010, GB-FGS-020]", runs=3))
    write(root / "verification" / "VC-FGS-020-01.yaml",
          sim_case("VC-FGS-020-01", "[GB-FGS-020]", sensors="ideal", runs=2))
    sim = FakeSimulator(std_mas=lambda kw, s: 12.0 + s if kw["sensors"] == "ideal" else 45.0 + s)
    res = run_verification(load_project(root), executor=sim.executor())
    return res, root, render_all(res, ["pdf"])["report.pdf"]


def test_every_requirement_verdict_and_value_is_in_the_pdf(hostile):
    res, _, pdf = hostile
    pages, _ = _text(pdf)
    text = _flat(pages)
    for r in res["requirements"]:
        assert r["id"] in text and r["title"] in text
    for c in res["cases"]:
        assert c["id"] in text and VERDICT_TEXT[c["verdict"]] in text
        if c["value"] is not None:
            assert f"{fmt(c['value'])} {c['unit']}" in text, c["id"]
    for m in res["matrix"]:   # the traceability matrix: value and signed margin
        assert f"{m['operator']} {m['threshold']}" in text
        if m["margin_pct"] is not None:
            assert f"{m['margin_pct']:+.3g}" in text


def test_the_matrix_header_is_whole_and_repeated_where_the_table_breaks(hostile):
    res, _, _ = hostile
    many = json.loads(json.dumps(res))
    many["matrix"] = many["matrix"] * 40          # a matrix over several pages
    pages, _ = _text(render_all(many, ["pdf"])["report.pdf"])
    with_matrix = [p for p in pages if many["matrix"][0]["criterion"] in p and "Margin" in p]
    assert len(with_matrix) >= 3
    for page in with_matrix:     # the header on every page, "Margin %" never split
        assert re.search(r"Requirement\s+Status\s+Criterion\s+Case\s+Role\s+Verdict\s+Value"
                         r"\s+Threshold\s+Margin\s+Margin\s%", page), page[:400]


def test_hostile_strings_print_verbatim(hostile):
    _, _, pdf = hostile
    text = _flat(_text(pdf)[0])
    for s in HOSTILE:
        assert s in text, s
    assert "It shall [not] #drift." in text


def test_the_same_inputs_give_the_same_bytes_in_another_process(hostile, tmp_path):
    res, _, pdf = hostile
    assert render_all(res, ["pdf"])["report.pdf"] == pdf
    src = tmp_path / "results.json"
    src.write_text(json.dumps(res))
    code = ("import json, sys\nfrom fgs_verify.report import render_all\n"
            "sys.stdout.buffer.write(render_all(json.load(open(sys.argv[1])), ['pdf'])"
            "['report.pdf'])\n")
    other = subprocess.run([sys.executable, "-c", code, str(src)], check=True,
                           capture_output=True, timeout=300).stdout
    assert other == pdf


def test_page_count_is_stable_and_every_page_names_the_run(hostile):
    res, _, pdf = hostile
    pages, _reader = _text(pdf)
    later = {**res, "generated_at": "2099-12-31T23:59:59Z"}
    again = render_all(later, ["pdf"])["report.pdf"]
    assert len(pypdf.PdfReader(io.BytesIO(again)).pages) == len(pages)
    rid = run_id(res)
    assert rid == run_id(later) and re.fullmatch(r"[0-9a-f]{12}", rid)
    noted = {**res, "provenance": {**res["provenance"], "render_notes": ["a note"]}}
    assert run_id(noted) == rid                       # a re-render keeps the run's id
    changed = json.loads(json.dumps(res))
    changed["cases"][0]["value"] = 1.0
    assert run_id(changed) != rid
    for n, page in enumerate(pages, 1):
        assert f"Run {rid}" in page and f"page {n} of {len(pages)}" in page, n


def test_bookmarks_follow_the_outline_and_the_document_is_pdf_a(hostile):
    res, _, pdf = hostile
    _, reader = _text(pdf)

    def titles(items):
        for it in items:
            if isinstance(it, list):
                yield from titles(it)
            else:
                yield it.title

    marks = list(titles(reader.outline))
    for want in ("Summary", "Design guidance", "Traceability matrix", "Evidence per requirement",
                 "Scenarios and provenance"):
        assert any(want in m for m in marks), want
    for r in res["requirements"]:
        assert any(r["id"] in m for m in marks)
    xmp = reader.xmp_metadata
    assert xmp is not None
    raw = xmp.stream.get_data().decode()
    assert re.search(r"pdfaid:part[^0-9]*2", raw) and re.search(r"pdfaid:conformance[^A-Z]*B", raw)


def test_a_case_of_two_requirements_is_printed_once(hostile):
    _, _, pdf = hostile
    text = _flat(_text(pdf)[0])
    assert text.count("VC-FGS-010-01: Case VC-FGS-010-01") == 2     # full block + reference
    assert text.count("Assumptions the verdict rests on") == 2      # two cases, once each
    assert "its evidence (scenario, assumptions, figures) is shown once, under GB-FGS-010" \
        in text


def test_the_pdf_loads_no_system_text_library(hostile, tmp_path):
    """Written in a fresh process where loading Pango & co. would fail, then its own memory
    map is read: no Pango, HarfBuzz, fontconfig or cairo was loaded, and WeasyPrint was
    never imported."""
    res, _, _ = hostile
    src = tmp_path / "results.json"
    src.write_text(json.dumps(res))
    code = ("import json, sys\nfrom fgs_verify.report import render_all\n"
            "pdf = render_all(json.load(open(sys.argv[1])), ['html', 'pdf'])['report.pdf']\n"
            "assert pdf.startswith(b'%PDF-')\n"
            "maps = open('/proc/self/maps').read()\n"
            "bad = sorted({l.split('/')[-1] for l in maps.splitlines() if any(n in l for n in "
            "('libpango', 'libharfbuzz', 'libfontconfig', 'libcairo'))})\n"
            "print(json.dumps({'bad': bad, 'weasyprint': 'weasyprint' in sys.modules}))\n")
    if not Path("/proc/self/maps").exists():
        pytest.skip("no /proc on this system")
    # and any attempt to load them would find an empty file first, and fail
    broken = tmp_path / "broken-libs"
    broken.mkdir()
    for name in ("libpango-1.0.so.0", "libpangoft2-1.0.so.0", "libharfbuzz.so.0",
                 "libfontconfig.so.1", "libcairo.so.2"):
        (broken / name).write_bytes(b"")
    import os

    env = {**os.environ, "LD_LIBRARY_PATH": str(broken)}
    out = subprocess.run([sys.executable, "-c", code, str(src)], check=True, env=env,
                         capture_output=True, text=True, timeout=300).stdout
    assert json.loads(out) == {"bad": [], "weasyprint": False}


# --- document control (project.yaml) and design guidance -----------------------------------

def test_the_cover_shows_the_projects_document_control(hostile, tmp_path):
    res, _, _ = hostile
    root = tmp_path / "proj"
    write(root / "project.yaml", """\
document:
  id: GB-FGS-VR-042
  revision: C
  title: "Review board issue #3 [draft]"
  approvers:
    - {role: Prepared, name: "A. Engineer"}
    - {role: Approved, name: "B. Chair"}
""")
    doc = load_document_settings(root)
    pdf = render_reports(res, ["pdf"], document=doc).files["report.pdf"]
    pages, _ = _text(pdf)
    cover = re.sub(r"\s+", " ", pages[0])
    for s in ("GB-FGS-VR-042", "Revision C", "Review board issue #3 [draft]", "A. Engineer",
              "B. Chair", "Approval", "Signature", res["generated_at"][:10]):
        assert s in cover, s
    assert all("GB-FGS-VR-042 rev. C" in p for p in pages)
    assert DocumentSettings().id in _flat(_text(hostile[2])[0])     # the default


@pytest.mark.parametrize("body, where", [
    ("document:\n  id: 'has space'\n", "document.id"),
    ("document:\n  revision: ''\n", "document.revision"),
    ("document:\n  approvers: [{name: x}]\n", "document.approvers[0].role"),
    ("document:\n  signed: true\n", "document.signed"),
])
def test_a_bad_project_file_is_a_located_error_and_nothing_is_written(tmp_path, capsys, body,
                                                                      where):
    from fgs_verify.cli import main

    root = empty_project(tmp_path / "proj")
    write(root / "requirements" / "GB-FGS-010.yaml", requirement("GB-FGS-010"))
    write(root / "project.yaml", body)
    out = tmp_path / "out"
    assert main(["--project", str(root), "run", "--out", str(out), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert "project.yaml:" in err and where in err and "Traceback" not in err
    assert not out.exists() or not any(out.iterdir())
    assert main(["--project", str(root), "validate"]) == 2     # validate checks it too
    assert where in capsys.readouterr().err


def test_design_guidance_gives_each_trade_its_freshness(hostile):
    res, _, _ = hostile
    trades = [
        {"name": "gyro-vs-latency", "title": "Gyro vs latency", "stale": False,
         "answer": "GB-FGS-010 needs gyro ARW <= 0.1 at <= 5 ms latency.", "quick_look": False,
         "generated_at": "2026-12-01T10:00:00Z", "stale_reasons": [], "points": 4,
         "feasible": 2, "figures": []},
        {"name": "fsc-rate", "title": "FSC rate", "stale": True, "answer": "FSC >= 40 Hz.",
         "quick_look": True, "generated_at": "2026-11-01T10:00:00Z",
         "stale_reasons": ["the model changed since it ran"], "points": 3, "feasible": 1,
         "figures": []},
        {"name": "fsm-bandwidth", "title": "FSM bandwidth", "never_run": True},
    ]
    pdf = render_reports(res, ["pdf"], trades=trades).files["report.pdf"]
    text = _flat(_text(pdf)[0])
    guidance = text.split("Design guidance")[2].split("Traceability matrix")[0]
    assert "gyro-vs-latency" in guidance and "FRESH" in guidance
    assert "GB-FGS-010 needs gyro ARW <= 0.1 at <= 5 ms latency." in guidance
    assert "STALE" in guidance and "the model changed since it ran" in guidance
    assert "NEVER RUN" in guidance and "fgs-verify trade run fsm-bandwidth" in guidance
    # the never-run trade has no section of its own; the others do
    assert "Trade studies" in text and "FSM bandwidth (fsm-bandwidth)" not in text


def test_never_run_trades_are_listed_from_the_project(tmp_path):
    from fgs_verify.trade.report import load_trade_results

    root = tmp_path / "proj"
    write(root / "trades" / "b-trade.yaml", "title: B title\n")
    write(root / "trades" / "a-trade.yaml", "not: [valid\n")
    assert load_trade_results(root) == []
    assert load_trade_results(root, include_never_run=True) == [
        {"name": "a-trade", "title": "a-trade", "never_run": True},
        {"name": "b-trade", "title": "B title", "never_run": True}]


# --- `fgs-verify report` reuses the figure cache (issue 26, item 15) -------------------------

def test_report_command_reuses_the_figure_cache(hostile, tmp_path, monkeypatch):
    from fgs_verify.cli import main

    res, root, _ = hostile
    out = tmp_path / "out"
    out.mkdir()
    (out / "results.json").write_text(json.dumps(res))
    cache = tmp_path / "cache"
    args = ["--project", str(root), "report", str(out / "results.json"), "--cache-dir",
            str(cache)]
    assert main(args) == 0
    first = {p.name: p.read_bytes() for p in out.iterdir()}
    assert sorted(p.suffix for p in (cache / "figures").glob("*.print.svg"))
    monkeypatch.setattr(figures, "draw", lambda req: pytest.fail("a cached figure was drawn"))
    assert main(args) == 0
    assert {p.name: p.read_bytes() for p in out.iterdir()} == first
    # --no-cache draws again (and so fails here): the cache was what made it free
    with pytest.raises(BaseException, match="a cached figure was drawn"):
        main([*args[:-2], "--no-cache"])


def test_build_view_shows_the_default_document_when_not_configured(hostile):
    res, _, _ = hostile
    view = build_view(res)
    assert view.document == DocumentSettings().model_dump(mode="json")
    assert view.title == DocumentSettings().title
