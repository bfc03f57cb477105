"""``fgs-verify diff``: regressions exit 1 and are named, margins move by the threshold
change (the simulations are reused, so the value is the same), the markdown is a table."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fgs_verify.cli import main

from campaign_builders import edit, optics_case, small_project
from verify_builders import write


def run(root: Path, name: str) -> Path:
    out = root.parent / name
    assert main(["--project", str(root), "run", "--out", str(out), "--format", "json",
                 "--no-progress"]) in (0, 1)
    return out / "results.json"


def diff(capsys, base: Path, new: Path, fmt: str) -> tuple[int, str]:
    capsys.readouterr()
    code = main(["diff", str(base), str(new), "--format", fmt])
    return code, capsys.readouterr().out


def tables(markdown: str) -> list[list[list[str]]]:
    """Every pipe table of a markdown text as rows of cells (header first, rule dropped)."""
    out, current = [], []
    for line in markdown.splitlines() + [""]:
        if line.startswith("|") and line.endswith("|"):
            cells = [c.strip() for c in line.strip("|").split(" | ")]
            if not all(set(c) <= set("-: ") for c in cells):
                current.append(cells)
        elif current:
            out.append(current)
            current = []
    return out


@pytest.fixture
def regression(tmp_path):
    root = small_project(tmp_path / "p", runs=3)
    base = run(root, "base")
    edit(root / "requirements" / "GB-FGS-010.yaml", "threshold: 0.3 arcsec",
         "threshold: 0.001 arcsec")
    new = run(root, "new")
    return base, new


def test_a_regression_exits_1_and_is_named(regression, capsys):
    base, new = regression
    code, out = diff(capsys, base, new, "text")
    assert code == 1
    assert "1 requirement(s) regressed: GB-FGS-010" in out.splitlines()[0]
    assert any(ln.split()[:4] == ["REGRESSED", "GB-FGS-010", "verified", "->"]
               for ln in out.splitlines())
    assert "requirements/GB-FGS-010.yaml: criteria.main.threshold" in out


def test_json_margin_delta_is_the_threshold_change(regression, capsys):
    base, new = regression
    code, out = diff(capsys, base, new, "json")
    d = json.loads(out)
    assert code == 1 and d["regressions"] == ["GB-FGS-010"] and d["exit_code"] == 1
    (req,) = d["requirements"]["changed"]
    assert (req["base"], req["new"], req["regressed"]) == ("verified", "failed", True)
    (case,) = d["cases"]["changed"]
    assert case["id"] == "VC-FGS-010-01" and case["unit"] == "mas"
    assert case["base_value"] == case["new_value"]           # same simulations, re-judged
    assert case["margin_delta"] == pytest.approx(1.0 - 300.0)   # threshold 300 -> 1 mas
    assert d["inputs"] == [{"path": "requirements/GB-FGS-010.yaml",
                            "fields": ["criteria.main.threshold"]}]


def test_the_markdown_is_a_table_for_a_job_summary(regression, capsys):
    base, new = regression
    code, out = diff(capsys, base, new, "markdown")
    assert code == 1 and out.startswith("### fgs-verify diff: 1 requirement(s) regressed")
    reqs, cases, inputs = tables(out)
    assert reqs == [["Requirement", "Base", "New", "Change"],
                    ["GB-FGS-010", "verified", "failed", "**regressed**"]]
    assert cases[0][:3] == ["Case", "Base verdict", "New verdict"]
    assert cases[1][:3] == ["VC-FGS-010-01", "pass", "fail"]
    assert cases[1][4] == "-299 mas"
    assert inputs[1] == ["`requirements/GB-FGS-010.yaml`", "`criteria.main.threshold`"]


def test_an_improvement_is_not_a_regression_and_equal_runs_show_nothing(regression, capsys):
    base, new = regression
    code, out = diff(capsys, new, base, "text")
    assert code == 0 and "no regression" in out.splitlines()[0]
    assert "changed    GB-FGS-010     failed -> verified" in out
    code, out = diff(capsys, base, base, "markdown")
    assert code == 0 and tables(out) == []
    assert "no requirement or case changed" in out


def test_added_and_removed_cases_and_requirements(tmp_path, capsys):
    root = small_project(tmp_path / "p", runs=2)
    base = run(root, "base")
    (root / "verification" / "VC-OTA-020-01.yaml").unlink()
    (root / "requirements" / "GB-OTA-020.yaml").unlink()
    write(root / "requirements" / "GB-OTA-030.yaml", """
        id: GB-OTA-030
        title: FOV again
        statement: "The field shall be wide."
        parents: [SCI-A-01]
        method: analysis
        criteria:
          - {id: main, metric: field_of_view, operator: ">=", threshold: 0.01 deg2}
        """)
    write(root / "verification" / "VC-OTA-030-01.yaml", optics_case("VC-OTA-030-01",
                                                                     "[GB-OTA-030]"))
    new = run(root, "new")
    code, out = diff(capsys, base, new, "json")
    d = json.loads(out)
    assert code == 0                                   # removed is reported, not a regression
    assert [r["id"] for r in d["requirements"]["added"]] == ["GB-OTA-030"]
    assert [r["id"] for r in d["requirements"]["removed"]] == ["GB-OTA-020"]
    assert [c["id"] for c in d["cases"]["added"]] == ["VC-OTA-030-01"]
    assert [c["id"] for c in d["cases"]["removed"]] == ["VC-OTA-020-01"]
    changed = {i["path"]: i["fields"] for i in d["inputs"]}
    assert changed["requirements/GB-OTA-020.yaml"] == ["removed"]
    assert changed["verification/VC-OTA-030-01.yaml"] == ["added"]


def test_unreadable_inputs_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    assert main(["diff", str(bad), str(bad)]) == 2
    assert "bad.json:1:2: error: invalid JSON" in capsys.readouterr().err
