"""junit.xml validates against Jenkins' junit-10.xsd (the xunit2 convention) and counts as
failures only the cases that decide a requirement."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fgs_verify.report.junit import render_junit

lxml_etree = pytest.importorskip("lxml.etree")

XSD = Path(__file__).parent / "fixtures" / "junit-10.xsd"


@pytest.fixture(scope="module")
def schema():
    return lxml_etree.XMLSchema(lxml_etree.parse(str(XSD)))


def _case(i: int, verdict: str, role: str) -> dict:
    value = None if verdict in ("error", "not_run") else 40.0 + i
    return {"id": f"VC-X-{i:03d}", "title": f"case <{i}> & more", "verifies": ["GB-X-1"],
            "role": role, "verdict": verdict, "metric": "los_residual_std", "unit": "mas",
            "statistic": "p95", "value": value, "threshold": 30.0 if value else None,
            "operator": "<", "threshold_text": "30 mas",
            "margin": (30.0 - value) if value else None,
            "margin_pct": 100 * (30.0 - value) / 30 if value else None,
            "reason": "needs 35 more runs" if verdict == "inconclusive" else "",
            "seeds": [1, 2], "file": f"verification/VC-X-{i:03d}.yaml"}


def _results(cases: list[dict]) -> dict:
    return {"generated_at": "2026-12-15T00:00:00Z", "cases": cases,
            "provenance": {"package_version": "0.1.0", "git": {"commit": "abc"}},
            "requirements": [{"id": "GB-X-1", "status": "failed"}]}


VERDICTS = ("pass", "fail", "inconclusive", "error", "not_run")


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(VERDICTS), st.sampled_from(("verdict", "informative"))),
                max_size=12))
def test_valid_xunit2_and_counts_follow_deciding_cases(schema, spec):
    cases = [_case(i, v, r) for i, (v, r) in enumerate(spec)]
    xml = render_junit(_results(cases))
    schema.assertValid(lxml_etree.fromstring(xml))
    root = ET.fromstring(xml)
    deciding = [c for c in cases if c["role"] == "verdict"]
    assert root.get("failures") == str(sum(c["verdict"] == "fail" for c in deciding))
    assert root.get("errors") == str(sum(c["verdict"] == "error" for c in deciding))
    suite = root.find("testsuite")
    n_skipped = sum((c["role"] == "informative" and c["verdict"] != "pass")
                    or (c["role"] == "verdict" and c["verdict"] in ("not_run", "inconclusive"))
                    for c in cases)
    assert suite.get("skipped") == str(n_skipped)
    assert len(suite.findall("testcase/failure")) == int(root.get("failures"))
    assert len(suite.findall("testcase")) == len(cases)


def test_inconclusive_is_skipped_with_why(schema):
    xml = render_junit(_results([_case(0, "inconclusive", "verdict")]))
    skipped = ET.fromstring(xml).find("testsuite/testcase/skipped")
    assert "needs 35 more runs" in skipped.get("message")


def test_shipped_run_junit_is_valid(schema, tmp_path):
    """The junit.xml of a real run (optics requirements: no simulation) validates."""
    from fgs_verify.cli import main
    from verify_builders import copy_shipped_project

    proj = copy_shipped_project(tmp_path / "proj")
    out = tmp_path / "out"
    rc = main(["--project", str(proj), "run", "--only", "GB-OTA-020", "GB-OTA-070",
               "--format", "junit", "json", "--out", str(out)])
    assert rc in (0, 1)
    schema.assertValid(lxml_etree.parse(str(out / "junit.xml")))
    res = json.loads((out / "results.json").read_text())
    root = ET.parse(out / "junit.xml").getroot()
    assert int(root.get("failures")) == sum(
        c["verdict"] == "fail" and c["role"] == "verdict" for c in res["cases"])
