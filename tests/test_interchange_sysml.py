"""SysML v2: `export sysml` is valid for longeron's strict validation (the OMG library names
longeron does not vendor checked against the OMG declarations), `import sysml` gives back
every id, title, statement, threshold (criterion) and link of an export, and reads the OMG
release's requirements examples (tests/fixtures/sysml/omg/, sources in their headers)."""

from __future__ import annotations

import pickle
import re
import shutil
import sys
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings

from fgs_verify.cli import main
from fgs_verify.errors import SpecError
from fgs_verify.interchange.sysml_export import export_sysml
from fgs_verify.interchange.sysml_import import import_models
from fgs_verify.interchange.sysml_model import INSTALL_HINT, parse_file
from fgs_verify.interchange.sysml_text import UNITS, typed_threshold
from fgs_verify.verify import load_project
from fgs_verify.verify.schema import Criterion

import longeron_dfa
from session_cache import test_cache_dir
from test_interchange_roundtrip import _expected, random_project, requirement_sets
from verify_builders import REPO

longeron = pytest.importorskip("longeron")
from longeron import builder, validation  # noqa: E402

#: longeron's first parses in a process take ~180 s of CPU (ANTLR's prediction warm-up), a few
#: seconds with the DFA an earlier session kept (tests/longeron_dfa.py)
pytestmark = pytest.mark.slow
FIX = Path(__file__).parent / "fixtures" / "sysml"
OMG = FIX / "omg"
#: Quantity types of the OMG ISQSpaceTime package (not vendored by longeron 0.11).
NOT_VENDORED = {q for _, q, lib, _ in UNITS.values() if lib == "ISQSpaceTime"}


@pytest.fixture(scope="module", autouse=True)
def _warm_parser():
    """The parser starts with the prediction DFA of the last session and leaves it what this
    one added (the parses themselves are unchanged: see tests/longeron_dfa.py)."""
    cache = test_cache_dir()
    if cache is not None:
        longeron_dfa.load(cache)
    before = longeron_dfa.state_count()
    yield
    if cache is not None and longeron_dfa.state_count() != before:
        try:
            longeron_dfa.save(cache)
        except (OSError, pickle.PicklingError, RecursionError):
            pass                           # e.g. a read-only home: the next session is cold


@pytest.fixture(scope="module")
def shipped(tmp_path_factory):
    """The shipped project, its export and the export's longeron model (parsed once)."""
    project = load_project(REPO)
    text = export_sysml(project, "GigaBIT")
    path = tmp_path_factory.mktemp("sysml") / "gigabit.sysml"
    path.write_text(text, encoding="utf-8")
    return project, text, path, parse_file(path)


def _errors(model) -> list:
    return [d for d in validation.validate(model, strict=True) if d.severity == "error"]


def test_export_has_no_strict_error_but_the_unvendored_library_names(shipped):
    _, text, _, model = shipped
    errors = _errors(model)
    unresolved = {re.search(r"typed by '(\w+)'", d.message).group(1) for d in errors
                  if d.code == "unresolved-reference" and "typed by" in d.message}
    assert errors and unresolved <= NOT_VENDORED                    # nothing else is wrong
    assert all(d.code == "unresolved-reference" for d in errors)
    assert "requirement <'GB-FGS-010'>" in text and "0.03 [arcsec]" in text
    assert "verify 'GB-FGS-010';" in text and "#derivation connection" in text


def test_the_unvendored_names_resolve_against_the_omg_declarations(shipped):
    _, text, _, _ = shipped
    omg = (FIX / "ISQSpaceTime_excerpt.sysml").read_text(encoding="utf-8")
    joined = text.replace("    private import ISQ::*;\n",
                          "    private import ISQ::*;\n    private import ISQSpaceTime::*;\n", 1)
    model = builder.loads(joined + "\n" + omg, "export+ISQSpaceTime")
    assert _errors(model) == []
    declared = set(re.findall(r"attribute def (\w+Value)\b", omg))
    assert NOT_VENDORED <= declared


def test_round_trip_keeps_every_id_title_statement_criterion_and_link(shipped):
    project, _, path, model = shipped
    back = import_models([model], str(path))
    reqs = {r.id: r.data for r in back.requirements}
    assert sorted(reqs) == sorted(project.requirements)
    for rid, r in project.requirements.items():
        spec = r.spec.model_dump(mode="json", exclude_defaults=True)
        got = dict(reqs[rid])
        assert [Criterion.model_validate(c) for c in got.pop("criteria", [])] \
            == list(r.spec.criteria), rid
        spec.pop("criteria", None)
        assert got == spec, rid
    objectives = {o.id: o for o in back.objectives}
    assert {o: (x.data["title"], x.data.get("statement", ""), x.parents)
            for o, x in objectives.items()} == {
        o: (x.title, x.statement, list(x.parents)) for o, x in project.objectives.items()}
    cases = {c.id: c for c in back.cases}
    assert sorted(cases) == sorted(project.cases)
    for cid, c in project.cases.items():
        assert cases[cid].spec == c.spec.model_dump(mode="json", exclude_defaults=True)
        assert cases[cid].verifies == sorted({v.split("#")[0] for v in c.spec.verifies})
    assert back.unmapped == [] and back.warnings == []


def test_thresholds_are_typed_by_isq_with_si_units():
    assert typed_threshold("0.03 arcsec").expr == "0.03 [arcsec]"
    assert typed_threshold("30 mas").expr == "0.03 [arcsec]"      # mas: not an SI unit
    assert typed_threshold("310 s").type == "DurationValue"
    assert typed_threshold("300 nm").expr == "300 [nm]"
    assert typed_threshold("0.18 deg2").expr == "0.18 ['°'^2]"
    assert typed_threshold("0.85").type == "Real"
    assert typed_threshold("3 furlong") is None


@settings(max_examples=25, deadline=None, suppress_health_check=[
    HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(requirement_sets())
def test_random_requirement_sets_round_trip(shipped, tmp_path_factory, sets):
    objectives, reqs = sets
    root, project = random_project(tmp_path_factory.mktemp("rt"), objectives, reqs)
    text = export_sysml(project, "random")
    back = import_models([builder.loads(text, "random.sysml")], "random.sysml")
    got_all = {r.id: dict(r.data) for r in back.requirements}
    assert sorted(got_all) == sorted(r["id"] for r in reqs)
    for req in reqs:
        got = got_all[req["id"]]
        got.setdefault("parents", [])
        if "criteria" in got:
            got["criteria"] = [Criterion.model_validate(c) for c in got["criteria"]]
        expected = _expected(req)
        # SysML carries the YAML text exactly (no XHTML white-space normalisation)
        for key in ("title", "statement", "rationale", "source", "notes"):
            if key in req and (req[key] or key in ("title", "statement")):
                expected[key] = req[key]
            elif key in expected and not req.get(key):
                expected.pop(key)
        if req.get("attributes"):
            expected["attributes"] = req["attributes"]
        assert got == expected
    shutil.rmtree(root)


def test_cli_export_then_import_into_a_new_folder_gives_a_valid_project(shipped, tmp_path,
                                                                        capsys):
    out = tmp_path / "gb.sysml"
    assert main(["--project", str(REPO), "export", "sysml", str(out), "--package",
                 "GigaBIT"]) == 0
    assert out.read_text(encoding="utf-8") == shipped[1]            # deterministic
    proj = tmp_path / "proj"
    shutil.copytree(REPO / "models", proj / "models")
    assert main(["import", "sysml", str(out), "--into", str(proj)]) == 0
    err = capsys.readouterr().err
    n_req = len(list((REPO / "requirements").glob("[!_]*.yaml")))
    n_case = len(list((REPO / "verification").glob("*.yaml")))
    assert f"{n_req} requirement(s), 6 objective(s) and {n_case} case(s) read" in err
    assert "next: fgs-verify --project" in err
    loaded = load_project(proj)
    assert loaded.errors == []
    assert sorted(loaded.cases) == sorted(shipped[0].cases)
    assert {r: x.spec for r, x in loaded.requirements.items()} == {
        r: x.spec for r, x in shipped[0].requirements.items()}


def test_export_with_results_carries_verdict_value_and_margin(shipped, tmp_path):
    import json

    from results_docs import case_record, minimal_results

    results = minimal_results([case_record(
        id="VC-FGS-010-01", verdict="pass", value=0.0123, unit="arcsec", operator="<",
        threshold_text="0.03 arcsec", margin=0.0177, margin_pct=59.0)])
    path = tmp_path / "results.json"
    path.write_text(json.dumps(results))
    out = tmp_path / "gb.sysml"
    assert main(["--project", str(REPO), "export", "sysml", str(out), "--results",
                 str(path)]) == 0
    text = out.read_text(encoding="utf-8")
    run = text[text.index("verification 'VC-FGS-010-01 run'"):]
    run = run[:run.index("\n    }")]
    assert 'verdict = "pass";' in run and "value = 0.0123;" in run
    assert "margin = 0.0177;" in run and "margin_percent = 59.0;" in run
    model = builder.loads(text, str(out))
    assert all(d.code == "unresolved-reference" for d in _errors(model))


OMG_FILES = sorted(OMG.glob("*.sysml"))


@pytest.mark.parametrize("path", OMG_FILES, ids=[p.stem for p in OMG_FILES])
def test_omg_examples_import_with_their_doc_text(path, tmp_path, capsys):
    assert main(["import", "sysml", str(path), "--into", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert "Traceback" not in err
    source = path.read_text(encoding="utf-8")
    docs = re.findall(r"/\*(.*?)\*/", source.split("\n", 4)[4], re.S)
    statements = [yaml.safe_load(p.read_text())["statement"]
                  for p in (tmp_path / "requirements").glob("*.yaml")]
    for doc in docs:                          # every doc / comment text is a statement
        text = "\n".join(line.strip().lstrip("*").strip() for line in doc.strip().splitlines())
        if text.strip():
            assert text.strip() in statements, (path.name, text)
    for line in err.splitlines():             # what is not mapped is located
        if "warning: not mapped" in line:
            assert re.match(rf"{re.escape(str(path))}:\d+:\d+: warning: not mapped: ", line)


def test_omg_hsuv_ids_docs_nesting_and_required_by_reference():
    path = OMG / "HSUVRequirements.sysml"
    back = import_models([parse_file(path)], str(path))
    reqs = {r.id: r.data for r in back.requirements}
    assert reqs["URI1-2-1"]["statement"] == ("The car shall meet 2010 Kyoto Accord emissions "
                                             "standards.")
    assert reqs["URI1-2-1"]["title"] == "Emissions"
    assert reqs["URI1-2-1"]["parents"] == ["UR1-2"]                     # nesting
    assert reqs["UR1-3-1"]["statement"] == ("User shall obtain fuel economy better than that "
                                            "provided by\n95% of cars built in 2004.")
    assert reqs["UR1-1"]["attributes"]["original id"] == "UR1.1"
    assert reqs["UR1-1"]["parents"] == ["REQ-HYBRIDSUVSPEC"]            # `require Load;`
    assert reqs["UR1-4"]["parents"] == ["REQ-HYBRIDSUVSPEC"]
    assert reqs["REQ-PASSENGERS"]["parents"] == ["UR1-1"]


def test_omg_derivation_connections_are_parents_and_satisfy_is_listed():
    path = OMG / "VehicleRequirementDerivation.sysml"
    back = import_models([parse_file(path)], str(path))
    reqs = {r.id: r.data for r in back.requirements}
    for child in ("REQ-CHASSISMASSREQUIREMENT", "REQ-ENGINEMASSREQUIREMENT"):
        assert reqs[child]["parents"] == ["REQ-VEHICLEMASSREQUIREMENT"]
    assert [i.message for i in back.unmapped] == [
        "not mapped: require constraint that is not a comparison with a value "
        "(mass <= massLimit): skipped"]
    path = OMG / "RequirementDerivationExample.sysml"
    back = import_models([parse_file(path)], str(path))
    satisfy = [i for i in back.unmapped if "satisfy" in i.message]
    assert [i.line for i in satisfy] == [31, 32, 33]


def test_omg_verification_becomes_a_linked_case_stub(tmp_path):
    path = OMG / "VerificationTest.sysml"
    back = import_models([parse_file(path)], str(path))
    cases = {c.id: c for c in back.cases}
    r_def = next(r.id for r in back.requirements if r.data["title"] == "R")
    r_use = next(r.id for r in back.requirements if r.data["title"] == "r")
    assert cases["VC-VERIFICATIONCASE"].verifies == [r_def]           # verify requirement : R
    assert cases["VC-VERIFICATIONPLAN"].verifies == [r_use]           # verify r
    assert main(["import", "sysml", str(path), "--into", str(tmp_path)]) == 0
    stub = yaml.safe_load((tmp_path / "verification" / "VC-VERIFICATIONPLAN.yaml").read_text())
    assert stub["verifies"] == [r_use] and stub["title"] == "VerificationPlan"


def test_a_threshold_of_a_foreign_model_is_kept(tmp_path):
    text = ("package P {\n  private import ISQ::*;\n  private import SI::*;\n"
            "  requirement def <'MR-1'> MassLimit {\n    doc /* The mass shall be below 2 t. */\n"
            "    attribute massActual : MassValue;\n"
            "    attribute massLimit : MassValue = 2000 [kg];\n"
            "    require constraint { massActual <= massLimit }\n  }\n}\n")
    path = tmp_path / "m.sysml"
    path.write_text(text)
    back = import_models([parse_file(path)], str(path))
    (req,) = back.requirements
    assert req.id == "MR-1" and req.data["statement"] == "The mass shall be below 2 t."
    assert req.data["attributes"]["sysml thresholds"] == [
        {"constraint": "", "expression": "massActual <= massLimit", "operator": "<=",
         "threshold": "2000 kg"}]


def test_invalid_sysml_exits_2_located_and_writes_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.sysml"
    bad.write_text("package P {\n  requirement def R {\n    doc /* x */\n    attribute a : ;\n"
                   "  }\n}\n")
    out = tmp_path / "proj"
    assert main(["import", "sysml", str(bad), "--into", str(out)]) == 2
    err = capsys.readouterr().err
    assert re.search(rf"{re.escape(str(bad))}:4:\d+: error: invalid SysML v2: ", err), err
    assert "Traceback" not in err and not out.exists()


def test_a_folder_reads_every_file(tmp_path, capsys):
    for p in OMG_FILES[:2]:
        shutil.copy(p, tmp_path / p.name)
    out = tmp_path / "proj"
    assert main(["import", "sysml", str(tmp_path), "--into", str(out), "--dry-run"]) == 0
    assert "2 file(s) read" in capsys.readouterr().err


def test_missing_longeron_is_a_one_line_hint(monkeypatch, tmp_path, capsys):
    monkeypatch.setitem(sys.modules, "longeron", None)
    with pytest.raises(SpecError) as exc:
        parse_file(OMG_FILES[0])
    assert exc.value.issues[0].message == INSTALL_HINT
    assert main(["import", "sysml", str(OMG_FILES[0]), "--into", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[0].endswith(INSTALL_HINT) and "pip install 'fgs-verify[sysml]'" in err[0]


def test_the_parser_cache_round_trips_and_a_broken_one_is_ignored(shipped, tmp_path):
    """tests/longeron_dfa.py: what it saves loads back whole (and still parses the export to the
    same model); a truncated file leaves the parser's DFA as it was."""
    _, text, _, model = shipped
    count = longeron_dfa.state_count()
    assert count > 0
    path = longeron_dfa.save(tmp_path)
    assert longeron_dfa.load(tmp_path) and longeron_dfa.state_count() == count
    assert longeron_dfa.cache_key() in path.name
    again = builder.loads(text, "again.sysml")
    def names(m):
        return [(type(e).__name__, e.qualified_name) for e in m.iter_tree()]
    assert names(again) == names(model) and len(names(model)) > 100
    path.write_bytes(path.read_bytes()[:1000])
    assert not longeron_dfa.load(tmp_path) and longeron_dfa.state_count() == count
