"""Issue 21's whole path from a fresh project: identify a model from bench, flight and gyro
records, validate it against a held-out flight record, run the verification with it, and
find the identified pedigree in the credibility table of results.json and the HTML report
(the digests checked against hashlib, not against the tool's own reader)."""

from __future__ import annotations

import hashlib
import json

from fgs_verify.cli import main

DATA = ("fsm_bench.npz", "flight_off.npz", "gyro_static.npz")


def test_identify_validate_run_shows_the_identified_pedigree(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("FGS_VERIFY_RENDER_WORKER", "0")
    assert main(["init", "proj"]) == 0
    monkeypatch.chdir(tmp_path / "proj")
    assert main(["identify", "--base", "gigabit", "--example-data", "data"]) == 0
    assert main(["identify", "--base", "gigabit", "--out", "models/gigabit.yaml",
                 *(f"data/{name}" for name in DATA)]) == 0
    capsys.readouterr()
    # a held-out record of the same (synthetic) truth: no metric may reject the identified
    # model; an 840 s record leaves some inconclusive (exit 1), which is a verdict too
    code = main(["model", "validate", "models/gigabit.yaml", "--data", "data/flight_val.npz",
                 "--json"])
    metrics = json.loads(capsys.readouterr().out)
    entries = metrics if isinstance(metrics, list) else metrics.get("metrics", [])
    verdicts = {e["verdict"] for e in entries}
    assert entries and "fail" not in verdicts and "pass" in verdicts
    assert code == (0 if verdicts <= {"pass", "not compared"} else 1)
    main(["run", "--quick", "--only", "GB-FGS-010", "--format", "json", "html",
          "--no-progress"])
    doc = json.loads((tmp_path / "proj/reports/results.json").read_text())
    (row,) = [r for r in doc["credibility"]["requirements"] if r["requirement"] == "GB-FGS-010"]
    (model,) = row["models"]
    counts = model["parameters"]
    # synthetic example data are never counted as measured
    assert counts["identified"] == 0 and counts["identified_synthetic"] > 0
    sources = {s["file"].rsplit("/", 1)[-1]: s for s in model["identified_sources"]}
    assert set(sources) == set(DATA)
    for name, src in sources.items():
        raw = (tmp_path / "proj/data" / name).read_bytes()
        assert src["sha256"] == "sha256:" + hashlib.sha256(raw).hexdigest()
        assert src["synthetic"] is True
    assert "fsm.delay_s" in sources["fsm_bench.npz"]["parameters"]
    assert model["sensitive_to"], "the sensitivity found no parameter"
    html = (tmp_path / "proj/reports/report.html").read_text()
    section = html[html.index("Credibility of the verdicts"):]
    n = model["sensitive_parameters"]["identified_synthetic"]
    assert n > 0 and f"{n} identified from synthetic data" in section
