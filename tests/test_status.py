"""``fgs-verify status``: current / stale / suspect / never run, by editing a copy of a
project after a real (short) run. The project lives in tmp_path; the repository is never
written."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fgs_verify.cli import main

from campaign_builders import edit, short_case, small_project
from results_docs import as_schema_1
from verify_builders import requirement, write


def run(root: Path, *args: str) -> Path:
    out = root / "reports"
    assert main(["--project", str(root), "run", "--out", str(out), "--format", "json",
                 "--no-progress", *args]) in (0, 1)
    return out / "results.json"


def status(root: Path, results: Path, capsys) -> tuple[int, dict]:
    capsys.readouterr()
    code = main(["--project", str(root), "status", str(results), "--json"])
    return code, json.loads(capsys.readouterr().out)


def states(doc: dict) -> dict[str, tuple[str, list[str]]]:
    return {r["id"]: (r["state"], [f"{x['state']}: {x['reason']}" for x in r["reasons"]])
            for r in doc["requirements"] + doc["cases"]}


@pytest.fixture
def project(tmp_path):
    root = small_project(tmp_path / "p", runs=3, second_model=True)
    return root, run(root)


def test_an_unchanged_project_is_current(project, capsys):
    root, results = project
    code, doc = status(root, results, capsys)
    assert code == 0 and doc["exit_code"] == 0
    assert {s for s, _ in states(doc).values()} == {"current"}
    assert doc["summary"]["requirement"]["current"] == 3
    assert doc["summary"]["case"]["current"] == 4
    assert main(["--project", str(root), "status", str(results)]) == 0
    assert "requirements 3 current; cases 4 current" in capsys.readouterr().out


def test_comments_order_and_free_text_edits_keep_everything_current(project, capsys):
    root, results = project
    model = root / "models" / "superbit.yaml"
    model.write_text("# reviewed 2026-12-15\n" + model.read_text(encoding="utf-8")
                     .replace("arw_deg_per_sqrt_h: 0.002", "arw_deg_per_sqrt_h: 2.0e-3"))
    edit(root / "requirements" / "GB-FGS-010.yaml", "title: Requirement GB-FGS-010",
         "title: A better title  # renamed")
    edit(root / "verification" / "VC-FGS-010-01.yaml", "title: Case VC-FGS-010-01",
         "title: Another title")
    edit(root / "verification" / "VC-FGS-010-01.yaml", "metric:", "# a comment\nmetric:")
    code, doc = status(root, results, capsys)
    assert code == 0, states(doc)
    notes = {r["id"]: r["notes"] for r in doc["requirements"] + doc["cases"]}
    assert notes["GB-FGS-010"] == ["requirements/GB-FGS-010.yaml title changed"]
    assert notes["VC-FGS-010-01"] == ["verification/VC-FGS-010-01.yaml title changed"]


def test_a_threshold_edit_makes_the_verdicts_stale_and_the_children_suspect(project, capsys):
    root, results = project
    edit(root / "requirements" / "GB-FGS-010.yaml", "threshold: 0.3 arcsec",
         "threshold: 0.25 arcsec")
    code, doc = status(root, results, capsys)
    s = states(doc)
    why = "stale: requirements/GB-FGS-010.yaml criteria.main.threshold changed"
    assert code == 1
    assert s["GB-FGS-010"][0] == "stale" and why in s["GB-FGS-010"][1]
    assert s["VC-FGS-010-01"] == ("stale", [why]) and s["VC-FGS-010-02"] == ("stale", [why])
    assert s["GB-FGS-020"] == ("suspect", ["suspect: parent GB-FGS-010 criteria changed "
                                           "since the evidence"])
    for ident in ("VC-FGS-020-01", "GB-OTA-020", "VC-OTA-020-01"):
        assert s[ident] == ("current", [])


def test_a_model_field_edit_makes_only_the_cases_using_it_stale(project, capsys):
    root, results = project
    edit(root / "models" / "other.yaml", "arw_deg_per_sqrt_h: 0.002", "arw_deg_per_sqrt_h: 0.003")
    code, doc = status(root, results, capsys)
    s = states(doc)
    assert code == 1
    assert s["VC-FGS-010-02"] == ("stale", ["stale: models/other.yaml "
                                            "sensors.gyro.arw_deg_per_sqrt_h changed"])
    assert s["GB-FGS-010"] == ("stale", ["stale: case VC-FGS-010-02 is stale"])
    for ident in ("VC-FGS-010-01", "VC-FGS-020-01", "VC-OTA-020-01", "GB-FGS-020",
                  "GB-OTA-020"):
        assert s[ident][0] == "current"
    assert main(["--project", str(root), "status", str(results)]) == 1
    assert ("VC-FGS-010-02    stale: models/other.yaml sensors.gyro.arw_deg_per_sqrt_h "
            "changed") in capsys.readouterr().out


def test_a_parent_statement_edit_makes_its_children_suspect(project, capsys):
    root, results = project
    edit(root / "requirements" / "GB-FGS-010.yaml", "The FGS shall hold still.",
         "The FGS shall hold very still.")
    code, doc = status(root, results, capsys)
    s = states(doc)
    assert code == 1
    assert s["GB-FGS-020"] == ("suspect", ["suspect: parent GB-FGS-010 statement changed "
                                           "since the evidence"])
    assert s["GB-FGS-010"] == ("suspect", ["suspect: statement changed since the evidence"])
    assert s["VC-FGS-010-01"] == ("suspect", ["suspect: requirement GB-FGS-010 statement "
                                              "changed since the evidence"])
    assert s["VC-FGS-020-01"][0] == s["GB-OTA-020"][0] == "current"
    assert main(["--project", str(root), "status", str(results)]) == 1
    assert ("GB-FGS-020       suspect: parent GB-FGS-010 statement changed since the evidence"
            in capsys.readouterr().out)


def test_a_science_objective_edit_makes_the_requirements_below_it_suspect(project, capsys):
    root, results = project
    write(root / "requirements" / "_science_objectives.yaml", """
        objectives:
          - id: SCI-A-01
            title: Objective A
            statement: Measure weak lensing.
        """)
    _, doc = status(root, results, capsys)
    s = states(doc)
    assert s["GB-FGS-010"] == ("suspect", ["suspect: parent SCI-A-01 statement changed since "
                                           "the evidence"])
    assert s["GB-FGS-020"][0] == "current"          # its parent is GB-FGS-010, unchanged


def test_new_cases_and_requirements_are_never_run(project, capsys):
    root, results = project
    write(root / "verification" / "VC-FGS-010-03.yaml",
          short_case("VC-FGS-010-03", "[GB-FGS-010]", controller="pid"))
    write(root / "requirements" / "GB-FGS-030.yaml", requirement("GB-FGS-030"))
    code, doc = status(root, results, capsys)
    s = states(doc)
    assert code == 1
    assert s["VC-FGS-010-03"] == ("never run", ["never run: not in the results"])
    assert s["GB-FGS-030"][0] == "never run"
    assert s["GB-FGS-010"] == ("stale", ["stale: case VC-FGS-010-03 now verifies it (not in "
                                         "the results)"])


def test_other_simulation_code_makes_only_simulated_cases_stale(project, capsys):
    root, results = project
    doc = json.loads(results.read_text())
    doc["provenance"]["simulation_code"]["environment"]["numpy"] = "1.0.0"
    results.write_text(json.dumps(doc))
    code, out = status(root, results, capsys)
    assert code == 1
    s = states(out)
    assert s["VC-FGS-010-01"][0] == "stale"
    assert "simulation code or environment changed since the run: numpy 1.0.0" in (
        s["VC-FGS-010-01"][1][0])
    assert s["VC-OTA-020-01"] == ("current", [])


def test_a_run_with_overrides_is_not_evidence_of_the_projects_models(tmp_path, capsys):
    """--set changed the model for that run only: its results say nothing current about the
    model in the project (the inputs still compare equal with the overrides applied again)."""
    root = small_project(tmp_path / "p", runs=2)
    results = run(root, "--set", "sensors.gyro.arw_deg_per_sqrt_h=0.004")
    code, doc = status(root, results, capsys)
    s = states(doc)
    assert code == 1
    simulated = [cid for cid, (state, reasons) in s.items() if cid.startswith("VC-")]
    assert simulated and all(s[cid][0] == "stale" for cid in simulated)
    assert all("run with --set sensors.gyro.arw_deg_per_sqrt_h=0.004" in s[cid][1][0]
               for cid in simulated)


def test_old_or_missing_results(project, capsys, tmp_path):
    """A schema-1 document from before fgs-verify recorded input contents: everything
    stale, run again; a schema-2 document must have them (its loader names the field)."""
    root, results = project
    doc = as_schema_1(json.loads(results.read_text()))
    del doc["inputs"]
    old = tmp_path / "old.json"
    old.write_text(json.dumps(doc))
    code, out = status(root, old, capsys)
    assert code == 1 and all(r["state"] == "stale" for r in out["requirements"])
    assert "older fgs-verify" in out["cases"][0]["reasons"][0]["reason"]
    new = json.loads(results.read_text())
    del new["inputs"]
    old.write_text(json.dumps(new))
    assert main(["--project", str(root), "status", str(old)]) == 2
    assert "old.json: error: inputs: Field required" in capsys.readouterr().err
    assert main(["--project", str(root), "status", str(tmp_path / "none.json")]) == 2
    assert "none.json: error: file not found" in capsys.readouterr().err
