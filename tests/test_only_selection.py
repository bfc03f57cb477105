"""``run --only``: the exit code and summary cover the selected requirements only (a
requirement whose cases partly ran is "not selected", not partial); ``diff FULL ONLY`` says
"not run (--only)" and counts a verified requirement that is not shown any more as a
regression unless the project no longer has it."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fgs_verify.cli import main
from fgs_verify.verify.results import exit_code_for

from campaign_builders import small_project
from verify_builders import requirement, write

STABILITY = ('  - {id: stability, metric: los_residual_std, operator: "<", '
             'threshold: 0.3 arcsec, conditions: {axis: both-max}}')


def run(root: Path, name: str, *only: str) -> tuple[int, Path]:
    out = root.parent / name
    argv = ["--project", str(root), "run", "--out", str(out), "--format", "json",
            "--no-progress"]
    return main(argv + (["--only", *only] if only else [])), out / "results.json"


@pytest.fixture
def project(tmp_path):
    """small_project, with VC-FGS-010-01 also verifying GB-FGS-020#stability: GB-FGS-020
    has two cases, and --only GB-FGS-010 runs one of them."""
    root = small_project(tmp_path / "p", runs=2)
    write(root / "requirements" / "GB-FGS-020.yaml", requirement(
        "GB-FGS-020", metric="exposure_window", op=">=", threshold="1.5 s", conditions="{}",
        parents="[GB-FGS-010]", extra=STABILITY))
    case = root / "verification" / "VC-FGS-010-01.yaml"
    case.write_text(case.read_text().replace("verifies: [GB-FGS-010]",
                                             "verifies: [GB-FGS-010, GB-FGS-020#stability]"))
    return root


def _statuses(path: Path) -> dict[str, str]:
    return {r["id"]: r["status"] for r in json.loads(path.read_text())["requirements"]}


def test_only_covers_the_selected_requirements(project, capsys):
    code, full = run(project, "full")
    assert code == 0 and set(_statuses(full).values()) == {"verified"}
    capsys.readouterr()
    code, only = run(project, "only", "GB-FGS-010")
    out = capsys.readouterr().out
    assert _statuses(only) == {"GB-FGS-010": "verified"}     # GB-FGS-020 not rolled up
    assert code == 0
    line = next(ln for ln in out.splitlines() if "GB-FGS-020" in ln and "VC-" in ln)
    assert line.startswith("not selected") and "VC-FGS-010-01" in line
    assert "partial" not in out.lower()
    # a case that completes its requirement selects it
    code, case_only = run(project, "case", "VC-FGS-010-01")
    assert _statuses(case_only) == {"GB-FGS-010": "verified"}
    assert code == 0
    # a case that completes no requirement (GB-FGS-020 has another): its verdict decides
    code, part = run(project, "part", "VC-FGS-020-01")
    assert _statuses(part) == {} and code == 0
    doc = json.loads(part.read_text())
    doc["cases"][0]["verdict"] = "fail"
    assert exit_code_for(doc) == 1


def test_diff_of_a_full_and_an_only_run(project, capsys):
    _, full = run(project, "full")
    _, only = run(project, "only", "GB-FGS-010")
    capsys.readouterr()
    code = main(["diff", str(full), str(only), "--format", "json"])
    d = json.loads(capsys.readouterr().out)
    assert code == 1
    assert d["requirements"]["removed"] == []
    not_run = {r["id"]: r for r in d["requirements"]["not_run"]}
    assert set(not_run) == {"GB-FGS-020", "GB-OTA-020"}
    assert all(r["why"] == "not run (--only)" and r["regressed"] for r in not_run.values())
    assert d["regressions"] == ["GB-FGS-020", "GB-OTA-020"]
    assert {c["id"] for c in d["cases"]["not_run"]} == {"VC-FGS-020-01", "VC-OTA-020-01"}
    assert d["cases"]["removed"] == []

    main(["diff", str(full), str(only)])
    text = capsys.readouterr().out
    assert "no regression" not in text
    assert any(ln.split()[:5] == ["REGRESSED", "GB-FGS-020", "verified", "->", "not"]
               and ln.endswith("not run (--only)") for ln in text.splitlines())
    main(["diff", str(full), str(only), "--format", "markdown"])
    assert "| GB-OTA-020 | verified | not run (--only) | **regressed** |" in \
        capsys.readouterr().out


def test_a_requirement_the_project_no_longer_has_is_removed_not_regressed(project, capsys):
    _, full = run(project, "full")
    (project / "requirements" / "GB-OTA-020.yaml").unlink()
    (project / "verification" / "VC-OTA-020-01.yaml").unlink()
    _, only = run(project, "only", "GB-FGS-010")
    capsys.readouterr()
    main(["diff", str(full), str(only), "--format", "json"])
    d = json.loads(capsys.readouterr().out)
    assert [r["id"] for r in d["requirements"]["removed"]] == ["GB-OTA-020"]
    assert [r["id"] for r in d["requirements"]["not_run"]] == ["GB-FGS-020"]
    assert d["regressions"] == ["GB-FGS-020"]
    assert [c["id"] for c in d["cases"]["removed"]] == ["VC-OTA-020-01"]
