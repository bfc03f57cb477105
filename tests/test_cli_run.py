"""End-to-end CLI: run / report / list / trace / new on copies of the shipped project."""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET

import pytest

from fgs_verify.cli import main

from verify_builders import copy_shipped_project

OUTPUTS = ["junit.xml", "report.html", "report.pdf", "results.json", "traceability.csv"]


@pytest.fixture
def proj(tmp_path):
    return copy_shipped_project(tmp_path / "proj")


def run(proj, out, *args):
    return main(["--project", str(proj), "run", "--out", str(out), *args])


def test_run_optics_requirements_writes_all_outputs(proj, tmp_path, capsys):
    out = tmp_path / "out"
    code = run(proj, out, "--only", "GB-OTA-020", "GB-OTA-030")
    res = json.loads((out / "results.json").read_text())
    assert sorted(p.name for p in out.iterdir()) == OUTPUTS
    statuses = {r["id"]: r["status"] for r in res["requirements"]}
    assert set(statuses) == {"GB-OTA-020", "GB-OTA-030"}
    assert code == (0 if set(statuses.values()) == {"verified"} else 1)
    junit = ET.parse(out / "junit.xml").getroot()
    linked = [f for f in (proj / "verification").glob("VC-OTA-0[23]0-*.yaml")]
    assert len(junit.findall("./testsuite/testcase")) == len(res["cases"]) == len(linked)
    for c in res["cases"]:
        assert c["verdict"] in ("pass", "fail")
        assert math.isfinite(c["value"]) and c["unit"] in ("deg2", "nm")
    assert "VC-OTA-020-01" in capsys.readouterr().out


def test_exit_1_when_a_requirement_fails(proj, tmp_path):
    req = proj / "requirements" / "GB-OTA-020.yaml"
    req.write_text(req.read_text().replace("threshold: 0.18 deg2", "threshold: 100 deg2"))
    out = tmp_path / "out"
    assert run(proj, out, "--only", "GB-OTA-020", "--format", "json", "junit") == 1
    res = json.loads((out / "results.json").read_text())
    assert res["requirements"][0]["status"] == "failed"
    assert res["cases"][0]["margin"] < 0
    failure = ET.parse(out / "junit.xml").getroot().find("./testsuite/testcase/failure")
    assert failure is not None and "threshold >= 100 deg2" in failure.get("message")


def test_unknown_only_id_is_invalid_input(proj, tmp_path, capsys):
    out = tmp_path / "out"
    assert run(proj, out, "--only", "GB-OTA-02") == 2
    assert not out.exists()
    assert "did you mean GB-OTA-020" in capsys.readouterr().err


def test_two_runs_give_identical_results_apart_from_timestamps(proj, tmp_path):
    docs = []
    for name in ("a", "b"):
        assert run(proj, tmp_path / name, "--only", "GB-OTA-070", "--format", "json") in (0, 1)
        doc = json.loads((tmp_path / name / "results.json").read_text())
        assert doc.pop("generated_at")
        docs.append(doc)
    assert docs[0] == docs[1]


def test_simulation_case_runs_through_the_real_simulator(proj, tmp_path):
    docs = []
    for name, jobs in (("a", "1"), ("b", "2")):
        out = tmp_path / name
        run(proj, out, "--only", "VC-FGS-010-02", "--max-runs", "2", "--jobs", jobs,
            "--format", "json")
        doc = json.loads((out / "results.json").read_text())
        doc.pop("generated_at")
        docs.append(doc)
    c = docs[0]["cases"][0]
    # 2 of the 45 runs the confidence rule needs: a capped case never passes by running less
    assert c["id"] == "VC-FGS-010-02" and c["verdict"] == "inconclusive", c["reason"]
    assert "capped at 2 of 45 runs" in c["reason"]
    assert 0.0 < c["value"] < 1000.0 and c["unit"] == "mas"
    assert c["seeds"] == [1000, 1001]
    # the 2 Monte Carlo runs and the PSD cross-check's 2 fresh runs (capped by --max-runs too)
    assert docs[0]["summary"]["simulations"] == 4
    assert c["cross_check"][0]["psd_runs"] == 2
    assert docs[0] == docs[1]      # bit-identical whatever --jobs is


def test_new_requirement_and_case_validate_end_to_end(proj, capsys):
    assert main(["--project", str(proj), "new", "requirement", "GB-FGS-030"]) == 0
    assert main(["--project", str(proj), "validate"]) == 0
    err = capsys.readouterr().err
    # line 3: the template starts with its yaml-language-server $schema line
    assert "GB-FGS-030.yaml:3:5: warning: requirement GB-FGS-030 has no verification case" in err
    assert main(["--project", str(proj), "new", "case", "VC-FGS-030-01",
                 "--verifies", "GB-FGS-030#main"]) == 0
    assert main(["--project", str(proj), "validate", "--strict"]) == 0
    assert main(["--project", str(proj), "trace"]) == 0
    assert "GB-FGS-030  main" in capsys.readouterr().out
    # never overwrite, reject bad ids
    assert main(["--project", str(proj), "new", "requirement", "GB-FGS-030"]) == 2
    assert main(["--project", str(proj), "new", "case", "vc_1"]) == 2
    assert "invalid id 'vc_1'" in capsys.readouterr().err


def test_list_and_trace(proj, tmp_path, capsys):
    assert main(["--project", str(proj), "list"]) == 0
    listed = capsys.readouterr().out
    assert "GB-OTA-050" in listed and "4 criteria" in listed
    assert main(["--project", str(proj), "list", "metrics"]) == 0
    assert "psf_fwhm" in capsys.readouterr().out
    assert main(["--project", str(proj), "list", "cases", "--json"]) == 0
    cases = json.loads(capsys.readouterr().out)
    assert {c["id"] for c in cases} >= {"VC-FGS-010-01", "VC-OTA-070-02"}
    out = tmp_path / "out"
    run(proj, out, "--only", "GB-OTA-020", "--format", "json")
    capsys.readouterr()
    assert main(["--project", str(proj), "trace", "--results", str(out / "results.json")]) == 0
    assert "VC-OTA-020-01" in capsys.readouterr().out


def test_project_option_after_the_subcommand(proj, capsys):
    assert main(["list", "--project", str(proj)]) == 0
    assert "GB-FGS-020" in capsys.readouterr().out
    assert main(["validate", "--project", str(proj / "nowhere")]) == 2
    assert "no requirements/ folder" in capsys.readouterr().err


def test_out_that_is_a_file_is_invalid_input_before_running(proj, tmp_path, capsys):
    target = tmp_path / "a-file"
    target.write_text("not a folder")
    for out in (target, target / "sub"):
        assert run(proj, out, "--only", "GB-OTA-020") == 2
        err = capsys.readouterr().err
        assert f"--out: error: output folder '{out}'" in err and "nothing was run" in err
    assert target.read_text() == "not a folder"
    res = tmp_path / "res"
    assert run(proj, res, "--only", "GB-OTA-020", "--format", "json") == 0
    assert main(["report", str(res / "results.json"), "--out", str(target)]) == 2


def test_new_templates_validate_in_a_fresh_project(tmp_path, capsys):
    """No GB-FGS-010, no gigabit model, no science objectives: the templates must still
    validate (warnings only), then link up end to end."""
    from verify_builders import REPO

    root = tmp_path / "fresh"
    (root / "models").mkdir(parents=True)
    (root / "models" / "superbit.yaml").write_text(
        (REPO / "models" / "superbit.yaml").read_text())
    p = ["--project", str(root)]
    assert main([*p, "new", "requirement", "GB-ABC-010"]) == 0
    assert main([*p, "new", "case", "VC-ABC-010-01"]) == 0
    assert main([*p, "validate"]) == 0
    err = capsys.readouterr().err
    assert "0 error(s), 2 warning(s)" in err and "linked to no requirement" in err
    case = (root / "verification" / "VC-ABC-010-01.yaml").read_text()
    assert "model: superbit" in case
    assert main([*p, "new", "case", "VC-ABC-010-02", "--verifies", "GB-ABC-010#main"]) == 0
    assert main([*p, "validate"]) == 0
    assert "0 error(s), 1 warning(s)" in capsys.readouterr().err


def test_new_requirement_flows_from_the_project_objectives(proj, capsys):
    assert main(["--project", str(proj), "new", "requirement", "GB-FGS-031"]) == 0
    text = (proj / "requirements" / "GB-FGS-031.yaml").read_text()
    ids = [o["id"] for o in __import__("yaml").safe_load(
        (proj / "requirements" / "_science_objectives.yaml").read_text())["objectives"]]
    assert f"parents: [{ids[0]}]" in text


def test_report_states_model_readings_and_requirement_conflicts(proj, tmp_path):
    """The report lists each model's named readings and the jitter-budget conflicts, with the
    allocation taken from the stability requirement's own threshold."""
    out = tmp_path / "out"
    run(proj, out, "--only", "GB-OTA-020", "--format", "json", "html")
    res = json.loads((out / "results.json").read_text())
    models = {m["name"]: m for m in res["models"]}
    settings = {c["setting"]: c["value"] for c in models["gigabit"]["choices"]}
    assert settings["fsm.natural_frequency_scale"] == "multiply 1.5"
    assert any(a["id"].startswith("A-OTA") for a in models["gigabit"]["assumptions"])
    (cons,) = [c for c in res["consistency"] if c["model"] == "gigabit"]
    assert cons["allocation_arcsec"] == pytest.approx(0.03)
    assert "GB-FGS-010" in cons["allocation_source"]
    # a band whose FWHM at the allocation exceeds its limit must be listed as a conflict
    over = [b for b in cons["bands"] if b["fwhm_at_allocation_arcsec"] > b["limit_arcsec"]]
    fwhm_conflicts = [c for c in cons["conflicts"] if c["kind"] == "allocation_exceeds_fwhm_budget"]
    assert len(fwhm_conflicts) == len(over) > 0
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "Requirement consistency" in html and "cannot both hold" in html
    assert "fsm.natural_frequency_scale" in html


def test_tighter_stability_allocation_removes_the_fwhm_conflicts(
        proj, tmp_path):
    req = proj / "requirements" / "GB-FGS-010.yaml"
    req.write_text(req.read_text().replace("threshold: 0.03 arcsec", "threshold: 0.1 mas"))
    out = tmp_path / "out"
    run(proj, out, "--only", "GB-OTA-020", "--format", "json")
    res = json.loads((out / "results.json").read_text())
    (cons,) = [c for c in res["consistency"] if c["model"] == "gigabit"]
    assert cons["allocation_arcsec"] == pytest.approx(1e-4)
    assert not [c for c in cons["conflicts"] if c["kind"] == "allocation_exceeds_fwhm_budget"]


def test_a_qe_table_short_of_the_band_fails_gb_ota_030_instead_of_exit_2(proj, tmp_path):
    """GB-OTA-030 used to pass by construction: every table had to span design_band_nm."""
    model = proj / "models" / "gigabit.yaml"
    text = model.read_text(encoding="utf-8")
    old_wl = ("    wavelength_nm: [300, 325, 350, 375, 400, 450, 500, 550, 600, 650, 700, 750, "
              "800]\n    qe: [0.009, 0.120,")
    assert text.count(old_wl) == 1
    model.write_text(text.replace(old_wl, old_wl.replace("[300, 325,", "[320, 325,")),
                     encoding="utf-8")
    out = tmp_path / "out"
    assert run(proj, out, "--only", "GB-OTA-030", "--format", "json") == 1
    res = json.loads((out / "results.json").read_text())
    short = next(c for c in res["cases"] if c["id"] == "VC-OTA-030-01")
    assert short["verdict"] == "fail" and short["value"] >= 320.0
    assert next(r for r in res["requirements"] if r["id"] == "GB-OTA-030")["status"] == "failed"
