"""Renderers: escaping, JUnit / CSV / JSON structure, atomic writes, stale detection."""

from __future__ import annotations

import csv
import io
import json
import xml.etree.ElementTree as ET

import pytest

from fgs_verify.report import render_all, write_reports
from fgs_verify.report.junit import render_junit
from fgs_verify.report.tables import render_csv, render_json
from fgs_verify.api import load_project, run_verification

from verify_builders import FakeSimulator, empty_project, requirement, sim_case, write

EVIL = "<script>alert('x')</script>"


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    root = empty_project(tmp_path_factory.mktemp("proj"))
    write(root / "requirements" / "GB-FGS-010.yaml",
          requirement("GB-FGS-010", statement=f"Hold still {EVIL} & be <b>good</b>"))
    write(root / "requirements" / "GB-FGS-020.yaml", requirement("GB-FGS-020"))
    write(root / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010]", runs=3,
                   extra=f'assumptions: ["{EVIL}"]\n'))
    write(root / "verification" / "VC-FGS-020-01.yaml",
          sim_case("VC-FGS-020-01", "[GB-FGS-020]", sensors="ideal", runs=2))
    sim = FakeSimulator(std_mas=lambda kw, s: 12.0 if kw["sensors"] == "ideal" else 45.0)
    return run_verification(load_project(root), executor=sim.executor()), root


def test_user_strings_are_escaped_in_html(results):
    res, _ = results
    html = render_all(res, ["html"])["report.html"].decode()
    assert "<script>alert" not in html and "<b>good</b>" not in html
    assert "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;" in html
    assert "&amp; be &lt;b&gt;good&lt;/b&gt;" in html
    # self-contained: no external resources
    assert "<link" not in html and 'src="http' not in html and "<script" not in html
    assert "data:image/png;base64," in html


def test_html_states_failures_and_why(results):
    res, _ = results
    html = render_all(res, ["html"])["report.html"].decode()
    assert "Why requirements are not verified" in html
    assert "VC-FGS-010-01 FAIL - los_residual_std = 45 mas (max), required &lt; 0.03 arcsec" in html


def test_junit_has_one_testcase_per_case_with_values(results):
    res, _ = results
    root = ET.fromstring(render_junit(res))
    cases = root.findall("./testsuite/testcase")
    assert len(cases) == len(res["cases"]) == 2
    assert root.get("tests") == "2" and root.get("failures") == "1"
    failing = next(c for c in cases if c.get("name").startswith("VC-FGS-010-01"))
    msg = failing.find("failure").get("message")
    assert "= 45 mas" in msg and "threshold < 30 mas" in msg and "margin -15 mas" in msg
    details = failing.find("system-out").text
    assert "requirements: GB-FGS-010" in details
    assert float(details.split("margin: ")[1].split()[0]) == pytest.approx(-15.0)
    passing = next(c for c in cases if c.get("name").startswith("VC-FGS-020-01"))
    assert passing.find("failure") is None and passing.find("skipped") is None


def test_csv_is_the_matrix(results):
    res, _ = results
    rows = list(csv.DictReader(io.StringIO(render_csv(res))))
    assert len(rows) == len(res["matrix"]) == 2
    row = next(r for r in rows if r["case"] == "VC-FGS-010-01")
    assert row["verdict"] == "fail" and float(row["margin_in_unit"]) == pytest.approx(-15.0)
    assert row["requirement_status"] == "failed" and row["unit"] == "mas"
    # one unit per row: the 0.03 arcsec threshold in the value's mas
    assert float(row["threshold_in_unit"]) == 30.0 and float(row["value_in_unit"]) == 45.0
    assert row["threshold_as_written"] == "0.03 arcsec"


def test_json_round_trip_and_required_keys(results):
    res, _ = results
    back = json.loads(render_json(res))
    assert back == json.loads(json.dumps(res))
    for r in back["requirements"]:
        assert {"id", "status"} <= set(r)
    for c in back["cases"]:
        assert {"id", "verifies", "verdict", "value", "unit", "threshold", "operator",
                "margin"} <= set(c)


def test_failed_render_leaves_the_old_report_untouched(results, tmp_path, monkeypatch):
    res, _ = results
    out = tmp_path / "out"
    out.mkdir()
    (out / "report.html").write_text("old report")

    def boom(view, svgs):
        raise RuntimeError("renderer crashed")

    monkeypatch.setattr("fgs_verify.report.pdf.render_pdf", boom)
    with pytest.raises(RuntimeError, match="renderer crashed"):
        write_reports(res, out)
    assert sorted(p.name for p in out.iterdir()) == ["report.html"]
    assert (out / "report.html").read_text() == "old report"


def test_report_command_rerenders_and_flags_stale_inputs(results, tmp_path, capsys):
    from fgs_verify.cli import main

    res, root = results
    out = tmp_path / "out"
    write_reports(res, out, ["json"])
    assert main(["--project", str(root), "report", str(out / "results.json")]) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted(
        ["report.html", "report.pdf", "junit.xml", "results.json", "traceability.csv"])
    assert "STALE" not in (out / "report.html").read_text()
    pdf = (out / "report.pdf").read_bytes()
    assert pdf.startswith(b"%PDF-") and pdf.rstrip().endswith(b"%%EOF")
    assert len(pdf) > 20_000   # text and figures are embedded
    req = root / "requirements" / "GB-FGS-020.yaml"
    req.write_text(req.read_text().replace("Requirement GB-FGS-020", "Changed"))
    assert main(["--project", str(root), "report", str(out / "results.json"),
                 "--format", "html"]) == 0
    assert "requirements/GB-FGS-020.yaml (changed)" in (out / "report.html").read_text()
    assert "stale result" in capsys.readouterr().err


def test_report_command_rejects_a_broken_results_file(tmp_path, capsys):
    from fgs_verify.cli import main

    bad = tmp_path / "results.json"
    bad.write_text('{"schema": "fgs-verify/results",\n  "cases": [,]}')
    assert main(["report", str(bad)]) == 2
    assert f"{bad}:2:" in capsys.readouterr().err


def test_html_has_a_section_per_requirement_and_the_whole_matrix(results):
    res, _ = results
    html = render_all(res, ["html"])["report.html"].decode()
    for r in res["requirements"]:
        assert f'<section class="req" id="{r["id"]}">' in html
    matrix = html.split('<section id="matrix">')[1].split("</section>")[0]
    assert matrix.count("<tr>") == len(res["matrix"]) + 1     # + header row


@pytest.fixture(scope="module")
def shared_case(tmp_path_factory):
    """One case checking two criteria with different thresholds: 45 mas fails < 0.03 arcsec
    (GB-FGS-010, margin -50 %, the binding check) and < 40 mas (GB-FGS-020, -12.5 %);
    plus an informative failing case."""
    root = empty_project(tmp_path_factory.mktemp("shared"))
    write(root / "requirements" / "GB-FGS-010.yaml", requirement("GB-FGS-010"))
    write(root / "requirements" / "GB-FGS-020.yaml",
          requirement("GB-FGS-020", threshold="40 mas"))
    write(root / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010, GB-FGS-020]", runs=1, statistic="value"))
    write(root / "verification" / "VC-FGS-010-02.yaml",
          sim_case("VC-FGS-010-02", "[GB-FGS-010]", runs=1, statistic="value",
                   sensors="ideal", extra="role: informative\n"))
    sim = FakeSimulator(std_mas=lambda kw, s: 50.0 if kw["sensors"] == "ideal" else 45.0)
    return run_verification(load_project(root), executor=sim.executor())


def test_why_lines_quote_the_criterion_own_threshold_and_margin(shared_case):
    from fgs_verify.report.view import build_view

    res = shared_case
    assert {r["id"]: r["status"] for r in res["requirements"]} == {
        "GB-FGS-010": "failed", "GB-FGS-020": "failed"}
    problems = {rid: lines for rid, _, lines in build_view(res).problems}
    (line,) = problems["GB-FGS-020"]
    # 45 mas against < 40 mas: margin -5 mas = -12.5 % (not the binding check of the case,
    # GB-FGS-010's < 0.03 arcsec at -50 %)
    assert "required < 40 mas, margin -12.5 %" in line and "0.03 arcsec" not in line
    (line,) = problems["GB-FGS-010"]
    assert "required < 0.03 arcsec, margin -50 %" in line


def test_matrix_margin_carries_its_unit(shared_case):
    from fgs_verify.report.view import build_view

    rows = {(m.requirement, m.case): m for m in build_view(shared_case).matrix}
    assert rows[("GB-FGS-020", "VC-FGS-010-01")].margin == "-5 mas"
    assert rows[("GB-FGS-010", "VC-FGS-010-01")].margin == "-15 mas"


def test_junit_marks_informative_cases(shared_case):
    root = ET.fromstring(render_junit(shared_case))
    by_name = {c.get("name").split(":")[0]: c for c in root.findall("./testsuite/testcase")}
    info = by_name["VC-FGS-010-02"]
    assert "role: informative" in info.find("system-out").text
    # an informative case that fails is shown (skipped, with why) but never a CI failure
    assert info.find("failure") is None
    assert info.find("skipped").get("message").startswith("[informative")
    verdict = by_name["VC-FGS-010-01"]
    assert "role: verdict" in verdict.find("system-out").text


def test_junit_message_of_a_dimensionless_metric_has_no_empty_unit(shared_case):
    res = json.loads(json.dumps(shared_case))
    c = res["cases"][0]
    c.update(metric="strehl_ratio", unit="", value=0.25, threshold=0.85, operator=">",
             threshold_text="0.85", margin=-0.6, margin_pct=-70.6, verdict="fail", reason="")
    msg = ET.fromstring(render_junit(res)).find("./testsuite/testcase/failure").get("message")
    assert "strehl_ratio = 0.25 (value); threshold > 0.85 (0.85); margin -0.6 (-70.6 %)" in msg
    assert "  " not in msg


def test_report_elsewhere_without_the_inputs_is_not_stamped_stale(results, tmp_path, capsys):
    from fgs_verify.cli import main

    res, _ = results
    out = tmp_path / "artifact"
    write_reports(res, out, ["json"])
    elsewhere = tmp_path / "laptop"
    elsewhere.mkdir()
    assert main(["--project", str(elsewhere), "report", str(out / "results.json"),
                 "--format", "html"]) == 0
    assert "STALE" not in (out / "report.html").read_text()
    assert "staleness not checked" in capsys.readouterr().err


def test_stale_check_never_reads_the_current_directory(tmp_path, monkeypatch):
    from fgs_verify.campaign.fingerprint import file_digest
    from fgs_verify.trace.provenance import stale_files

    here = tmp_path / "cwd"
    write(here / "requirements" / "GB-X-01.yaml", "id: GB-X-01\n")
    files = {"requirements/GB-X-01.yaml": file_digest(here / "requirements" / "GB-X-01.yaml")}
    monkeypatch.chdir(here)
    project = tmp_path / "project"
    project.mkdir()
    assert stale_files(project, files) == ["requirements/GB-X-01.yaml (missing)"]
    assert stale_files(here, files) == []
