"""Small things a new user trips over: a literal '%%' in --help, the trace matrix mixing
units, ``new case`` ignoring the linked criterion's metric."""

from __future__ import annotations

import argparse
import csv
import io
import json

import pytest
import yaml

from fgs_verify.cli import build_parser, main

from campaign_builders import small_project


def _parsers(parser: argparse.ArgumentParser, name: str = "fgs-verify"):
    yield name, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub, p in action.choices.items():
                yield from _parsers(p, f"{name} {sub}")


def test_no_help_text_shows_a_doubled_percent_sign():
    shown = {name: p.format_help() for name, p in _parsers(build_parser())}
    assert len(shown) > 25
    assert [n for n, text in shown.items() if "%%" in text] == []
    assert "metric's: value, threshold and margin; the margin also in %)" in \
        " ".join(shown["fgs-verify trace"].split())


@pytest.fixture(scope="module")
def small_results(tmp_path_factory):
    root = small_project(tmp_path_factory.mktemp("trace") / "p", runs=2)
    out = root.parent / "out"
    assert main(["--project", str(root), "run", "--out", str(out), "--format", "json", "csv",
                 "--no-progress"]) == 0
    return out


def test_trace_results_gives_one_unit_per_row(small_results, capsys):
    doc = json.loads((small_results / "results.json").read_text())
    row = next(m for m in doc["matrix"] if m["case"] == "VC-FGS-010-01")
    assert row["unit"] == "mas" and row["threshold"] == "0.3 arcsec"    # as written
    capsys.readouterr()
    assert main(["trace", "--results", str(small_results / "results.json")]) == 0
    lines = capsys.readouterr().out.splitlines()
    head = lines[1].split()
    assert head[6:] == ["unit", "value", "threshold", "margin", "margin", "%"]
    line = next(ln for ln in lines if "VC-FGS-010-01" in ln).split()
    unit, value, op, threshold, margin = line[6], float(line[7]), line[8], line[9], line[10]
    assert unit == "mas" and op == "<"
    assert float(threshold) == 300.0                       # 0.3 arcsec in the value's mas
    assert float(margin) == pytest.approx(300.0 - value, rel=1e-3)
    assert "arcsec" not in " ".join(line)


def test_traceability_csv_states_its_unit_in_the_header(small_results):
    rows = list(csv.DictReader(io.StringIO((small_results / "traceability.csv").read_text())))
    by_case = {r["case"]: r for r in rows}
    stab = by_case["VC-FGS-010-01"]
    assert {"unit", "value_in_unit", "threshold_in_unit", "margin_in_unit",
            "threshold_as_written"} <= set(stab)
    assert stab["unit"] == "mas" and float(stab["threshold_in_unit"]) == 300.0
    assert float(stab["margin_in_unit"]) == pytest.approx(
        300.0 - float(stab["value_in_unit"]), rel=1e-9)
    assert stab["threshold_as_written"] == "0.3 arcsec"
    fov = by_case["VC-OTA-020-01"]
    assert fov["unit"] == "deg2" and float(fov["threshold_in_unit"]) == 0.01


@pytest.fixture
def project(tmp_path):
    root = tmp_path / "p"
    assert main(["init", str(root)]) == 0
    return root


def _case(root, cid):
    return yaml.safe_load((root / "verification" / f"{cid}.yaml").read_text())


def test_new_case_takes_the_metric_of_the_linked_criterion(project, capsys):
    assert main(["--project", str(project), "new", "requirement", "GB-FGS-030"]) == 0
    req = project / "requirements" / "GB-FGS-030.yaml"
    text = req.read_text()
    for old, new in (("metric: los_residual_std", "metric: max_command"),
                     ("threshold: 0.03 arcsec", "threshold: 1.5 mrad"),
                     ("conditions: {axis: both-max}", "conditions: {axis: both-max}")):
        assert old in text
        text = text.replace(old, new)
    req.write_text(text)
    links = {"VC-FGS-030-01": "GB-FGS-030#main",          # max_command
             "VC-FGS-030-02": "GB-FGS-030",               # its only criterion
             "VC-FGS-020-09": "GB-FGS-020#stability",     # statistical pointing index
             "VC-OTA-020-09": "GB-OTA-020"}               # optics: no simulation
    for cid, link in links.items():
        assert main(["--project", str(project), "new", "case", cid, "--verifies", link]) == 0
    capsys.readouterr()
    assert main(["--project", str(project), "validate"]) == 0, capsys.readouterr().err
    assert _case(project, "VC-FGS-030-01")["metric"] == "max_command"
    assert _case(project, "VC-FGS-030-02")["metric"] == "max_command"
    stat = _case(project, "VC-FGS-020-09")
    assert stat["metric"] == "pointing_index" and "statistic" not in stat
    assert stat["scenario"]["monte_carlo"]["runs"] == "auto"
    optics = _case(project, "VC-OTA-020-09")
    assert optics["metric"] == "field_of_view" and set(optics["scenario"]) == {"model"}


def _simulate(capsys, *extra: str, project: str | None = None) -> str:
    capsys.readouterr()
    assert main((["--project", project] if project else []) + [
        "simulate", "--model", "superbit", "--controller", "lqr", "--sensors", "ideal",
        "--duration", "2", "--settle", "0.5", *extra]) == 0
    return capsys.readouterr().out


def test_the_lqr_sign_note_is_printed_once_per_project(tmp_path, monkeypatch, capsys,
                                                       small_results):
    monkeypatch.delenv("FGS_VERIFY_NOTES")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    for name in ("a", "b"):
        (tmp_path / name / "models").mkdir(parents=True)
    (tmp_path / "loose").mkdir()
    monkeypatch.chdir(tmp_path / "a")
    assert "sign typo" in _simulate(capsys)
    assert (tmp_path / "a" / ".fgs-verify" / "notes-shown.json").is_file()
    assert "sign typo" not in _simulate(capsys)
    assert "sign typo" in _simulate(capsys, "--verbose")
    assert "sign typo" in _simulate(capsys, "--json")            # JSON always carries it
    assert "sign typo" in _simulate(capsys, project=str(tmp_path / "b"))   # another
    assert "sign typo" not in _simulate(capsys, project=str(tmp_path / "b"))
    monkeypatch.chdir(tmp_path / "loose")                 # not a project: the user's cache
    assert "sign typo" in _simulate(capsys)
    assert "sign typo" not in _simulate(capsys)
    assert not (tmp_path / "loose" / ".fgs-verify").exists()
    assert list((tmp_path / "xdg" / "fgs-verify" / "notes").glob("*.json"))
    # the report keeps it among the model's warnings
    doc = json.loads((small_results / "results.json").read_text())
    assert any("sign typo" in w for m in doc["models"] for w in m["warnings"])
