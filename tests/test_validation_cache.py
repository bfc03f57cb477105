"""Issue 21: validation-case results are cached by (case, model, data sha256, code)."""

from __future__ import annotations

import json

import pytest

from fgs_verify.validation import cases as cases_mod
from fgs_verify.validation.cache import cached_validation_case, case_key
from fgs_verify.validation.cases import load_validation_cases

CASE = """id: VAL-T-001
title: test case
method: validation
model: {model}
data: rec.csv
monte_carlo: {{runs: 2, seed: 0}}
"""


@pytest.fixture()
def project(tmp_path, monkeypatch):
    (tmp_path / "validation").mkdir()
    (tmp_path / "validation" / "VAL-T-001.yaml").write_text(CASE.format(model="superbit"))
    (tmp_path / "validation" / "rec.csv").write_text("a record\n")
    calls = []

    def fake_run(case, project_dir=".", cache=None):
        calls.append(case.spec.id)
        return {"id": case.spec.id, "verdict": "pass", "n": len(calls)}

    monkeypatch.setattr(cases_mod, "run_validation_case", fake_run)
    return tmp_path, calls


def test_a_rerun_with_nothing_changed_reads_the_cache(project):
    root, calls = project
    cache = root / "cache"
    (case,) = load_validation_cases(root)
    first, hit1 = cached_validation_case(case, root, cache)
    second, hit2 = cached_validation_case(case, root, cache)
    assert (hit1, hit2) == (False, True) and first == second and calls == ["VAL-T-001"]
    # no cache (--no-cache): always run
    _, hit = cached_validation_case(case, root, None)
    assert not hit and len(calls) == 2


@pytest.mark.parametrize("change", ["data", "model", "case", "corrupt"])
def test_any_change_of_the_inputs_recomputes(project, change):
    root, calls = project
    cache = root / "cache"
    (case,) = load_validation_cases(root)
    k0 = case_key(case, root)
    cached_validation_case(case, root, cache)
    if change == "data":
        (root / "validation" / "rec.csv").write_text("another record\n")
    elif change == "model":
        (root / "validation" / "VAL-T-001.yaml").write_text(CASE.format(model="gigabit"))
    elif change == "case":
        (root / "validation" / "VAL-T-001.yaml").write_text(
            CASE.format(model="superbit").replace("runs: 2", "runs: 3"))
    else:
        (entry,) = list((cache / "validation").rglob("*.json"))
        entry.write_text(json.dumps({"key": "sha256:other", "entry": {}}))
    (case,) = load_validation_cases(root)
    assert (case_key(case, root) == k0) == (change == "corrupt")
    entry, hit = cached_validation_case(case, root, cache)
    assert not hit and len(calls) == 2 and entry["n"] == 2
