"""results.json is read through one validated model (issue 25 fault 6, issue 20): every
structurally wrong document makes ``status`` and ``diff`` exit 2 naming the file and the
broken field (never a traceback, never "no regression"); a schema-1 document (bare hex
digests, 320f10e) is upgraded on read with one note and its staleness still works; the
document round-trips through the typed model. The fuzz test's oracle is an independent
validator (jsonschema on the published schema)."""

from __future__ import annotations

import copy
import json
import math
import os
from pathlib import Path

import jsonschema
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from fgs_verify.cli import main
from fgs_verify.spec.pedigree import ParameterPedigree
from fgs_verify.trace.document import ResultsDocument
from fgs_verify.trace.provenance import stale_files
from fgs_verify.trace.reading import parse_results, upgrade_v1, upgrade_v2

from campaign_builders import edit, small_project
from results_docs import as_schema_1, as_schema_2


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> tuple[Path, Path]:
    """A small project (optics and simulated cases, two models) and its results.json."""
    root = small_project(tmp_path_factory.mktemp("reading") / "p", runs=2, second_model=True)
    out = root / "reports"
    assert main(["--project", str(root), "run", "--out", str(out), "--format", "json",
                 "--no-progress"]) in (0, 1)
    return root, out / "results.json"


@pytest.fixture
def good(run_dir) -> dict:
    return json.loads(run_dir[1].read_text(encoding="utf-8"))


def _status(root: Path, results: Path, capsys) -> tuple[int, str, str]:
    capsys.readouterr()
    code = main(["--project", str(root), "status", str(results), "--json"])
    out = capsys.readouterr()
    return code, out.out, out.err


def _diff(base: Path, new: Path, capsys) -> tuple[int, str, str]:
    capsys.readouterr()
    code = main(["diff", str(base), str(new)])
    out = capsys.readouterr()
    return code, out.out, out.err


def _with_margin(doc: dict) -> int:
    return next(i for i, c in enumerate(doc["cases"]) if c["margin"] is not None)


def _set(path: tuple, value):
    def mutate(doc: dict) -> dict:
        node = doc
        for k in path[:-1]:
            node = node[k] if k != "M" else node[_with_margin(doc)]
        node[path[-1]] = value
        return doc
    return mutate


def _text(mutate) -> callable:
    return lambda doc: json.dumps(mutate(doc), allow_nan=True).encode()


def _deep(doc: dict) -> bytes:
    doc["cases"][0]["conditions"] = {"x": "DEEP"}
    return json.dumps(doc).replace('"DEEP"', "[" * 100_000 + "]" * 100_000).encode()


def _not_utf8(doc: dict) -> bytes:
    doc["requirements"][0]["title"] = "TITLE"
    return json.dumps(doc).encode().replace(b"TITLE", b"T\xff\xfeLE")


def _duplicate(doc: dict) -> dict:
    doc["cases"][1]["id"] = doc["cases"][0]["id"]
    return doc


#: (name, document bytes from a valid document, what the message must say)
BAD = [
    ("cases a string", _text(_set(("cases",), "VC-FGS-010-01")),
     "cases: Input should be a valid array, got \"VC-FGS-010-01\""),
    ("a case that is an int", _text(_set(("cases", 1), 7)),
     "cases[1]: Input should be an object, got 7"),
    ("a null case id", _text(_set(("cases", 1, "id"), None)),
     "cases[1].id: Input should be a valid string, got null"),
    ("100 000-deep JSON", lambda d: b"[" * 100_000 + b"]" * 100_000,
     "nested more than 200 levels deep"),
    ("100 000-deep JSON inside a case", _deep, "nested more than 200 levels deep"),
    ("a status maybe", _text(_set(("requirements", 0, "status"), "maybe")),
     "requirements[0].status: Input should be 'verified', 'failed', 'partial' or "
     "'not_verified', got \"maybe\""),
    ("a verdict maybe", _text(_set(("cases", "M", "verdict"), "maybe")), ".verdict: Input "
     "should be 'pass'"),
    ("a margin big", _text(_set(("cases", "M", "margin"), "big")),
     ".margin: Input should be a valid number, got \"big\""),
    ("a margin NaN", _text(_set(("cases", "M", "margin"), math.nan)),
     ".margin: Input should be a finite number"),
    ("a margin inf", _text(_set(("cases", "M", "margin_pct"), -math.inf)),
     ".margin_pct: Input should be a finite number"),
    ("a margin 1e999", lambda d: json.dumps(_set(("cases", "M", "margin"), 12345.5)(d))
     .replace("12345.5", "1e999").encode(), ".margin: Input should be a finite number"),
    ("a string for a number", _text(_set(("cases", "M", "margin"), "1.5")),
     ".margin: Input should be a valid number, got \"1.5\""),
    ("a float seed", _text(_set(("cases", 0, "seeds"), [1.5])),
     "cases[0].seeds[0]: Input should be a valid integer"),
    ("non-UTF-8 bytes", _not_utf8, "not UTF-8 text (byte 0xff)"),
    ("a duplicate case id", _text(_duplicate), "cases[1].id: duplicate id"),
    ("a bare hex digest in schema 2", _text(_set(("requirements", 0, "sha256"), "ab" * 32)),
     "requirements[0].sha256: String should match pattern"),
    ("an unknown field", _text(_set(("summary", "verdict"), "pass")),
     "summary.verdict: Extra inputs are not permitted"),
    ("another schema version", _text(_set(("schema_version",), 7)),
     "schema_version 7 is not one this fgs-verify reads"),
    ("a JSON array", lambda d: b"[]", "not an fgs-verify results document"),
]


@pytest.mark.parametrize("name, make, says", BAD, ids=[b[0] for b in BAD])
def test_a_broken_document_exits_2_naming_the_field(run_dir, good, tmp_path, capsys, name,
                                                    make, says):
    root, results = run_dir
    bad = tmp_path / "results.json"
    bad.write_bytes(make(copy.deepcopy(good)))
    code, out, err = _status(root, bad, capsys)
    assert code == 2 and out == "", err
    assert f"{bad}" in err and says in err, err
    assert "Traceback" not in err
    for base, new in ((results, bad), (bad, results)):
        code, out, err = _diff(base, new, capsys)
        assert code == 2 and "no regression" not in out and out == "", (out, err)
        assert f"{bad}" in err and says in err, err


def test_a_1_gib_file_is_refused_before_it_is_read(run_dir, tmp_path, capsys):
    root, results = run_dir
    big = tmp_path / "results.json"
    with open(big, "wb") as fh:      # sparse: no GiB written
        fh.truncate(1 << 30)
    code, _, err = _status(root, big, capsys)
    assert code == 2 and "1 GiB: larger than the 32 MiB a results.json may have" in err
    code, out, err = _diff(results, big, capsys)
    assert code == 2 and out == "" and "larger than the 32 MiB" in err


def test_the_document_round_trips_through_the_typed_model(run_dir):
    from fgs_verify.report.tables import render_json

    text = run_dir[1].read_text(encoding="utf-8")
    doc = parse_results(text.encode(), "results.json")
    assert isinstance(doc, ResultsDocument) and doc.schema_version == 3
    assert doc.as_json() == json.loads(text)
    assert render_json(doc.as_json()) == text             # byte for byte, key order included
    assert ResultsDocument.model_validate(doc.as_json()) == doc


def test_every_digest_is_one_format(good):
    """provenance.files, requirements/cases sha256, model_sha256, inputs: sha256:<hex>."""
    digests = [*good["provenance"]["files"].values(),
               *(r["sha256"] for r in good["requirements"]),
               *(c["sha256"] for c in good["cases"]),
               *(c["model_sha256"] for c in good["cases"] if c["model_sha256"]),
               *(e["digest"] for e in good["inputs"].values())]
    assert len(digests) > 10
    assert all(d.startswith("sha256:") and len(d) == 71 and set(d[7:]) <= set("0123456789abcdef")
               for d in digests)


def test_the_bytes_digest_is_the_files_sha256(run_dir, good):
    import hashlib

    root = run_dir[0]
    for rel, digest in good["provenance"]["files"].items():
        assert digest == "sha256:" + hashlib.sha256((root / rel).read_bytes()).hexdigest()


def test_a_schema_1_document_is_upgraded_on_read_with_one_note(run_dir, good, tmp_path,
                                                               capsys):
    root, results = run_dir
    old = tmp_path / "old.json"
    old.write_text(json.dumps(as_schema_1(good, root)), encoding="utf-8")
    assert upgrade_v2(upgrade_v1(as_schema_1(good, root))) == good
    code, out, err = _status(root, old, capsys)
    assert code == 0, err
    assert {r["state"] for r in json.loads(out)["cases"]} == {"current"}
    assert err.count("\n") == 1 and "an older results.json (schema 1) was read" in err
    code, out, err = _diff(old, results, capsys)
    assert code == 0 and "no requirement or case changed" in out and "inputs changed" not in out
    assert err.count("\n") == 1 and f"{old}: an older results.json" in err
    code, out, err = _diff(old, old, capsys)      # two old documents: still one line
    assert code == 0 and err.count("\n") == 1 and err.count("an older results.json") == 2


def test_a_schema_2_document_is_read_as_the_schema_3_one(run_dir, good, tmp_path, capsys):
    """Schema 2 recorded the inputs' whole texts (and repeated each spectrum in every
    cross-check: tests/test_results_size.py); read, it is the document schema 3 writes (long
    texts by digest), and status and diff see no change, with one note each."""
    root, results = run_dir
    v2 = as_schema_2(good, root)
    assert "spectra" not in v2 and len(json.dumps(v2["inputs"])) > len(json.dumps(good["inputs"]))
    assert upgrade_v2(copy.deepcopy(v2)) == good
    old = tmp_path / "v2.json"
    old.write_text(json.dumps(v2), encoding="utf-8")
    code, out, err = _status(root, old, capsys)
    assert code == 0 and {r["state"] for r in json.loads(out)["cases"]} == {"current"}, err
    assert err.count("\n") == 1 and "an older results.json (schema 2) was read" in err
    code, out, err = _diff(old, results, capsys)
    assert code == 0 and "no requirement or case changed" in out and "inputs changed" not in out


def test_staleness_works_for_both_schema_versions(tmp_path, capsys):
    root = small_project(tmp_path / "p", runs=2)
    out = root / "reports"
    assert main(["--project", str(root), "run", "--out", str(out), "--format", "json",
                 "--no-progress"]) in (0, 1)
    new = out / "results.json"
    doc = json.loads(new.read_text(encoding="utf-8"))
    old = tmp_path / "old.json"
    old.write_text(json.dumps(as_schema_1(doc)), encoding="utf-8")
    files_v1 = as_schema_1(doc)["provenance"]["files"]
    files_v2 = doc["provenance"]["files"]
    assert stale_files(root, files_v1) == stale_files(root, files_v2) == []
    edit(root / "requirements" / "GB-FGS-010.yaml", "threshold: 0.3 arcsec",
         "threshold: 0.2 arcsec")
    changed = ["requirements/GB-FGS-010.yaml (changed)"]
    assert stale_files(root, files_v1) == stale_files(root, files_v2) == changed
    states = []
    for results in (old, new):
        code, text, _ = _status(root, results, capsys)
        assert code == 1
        rows = json.loads(text)
        states.append({r["id"]: (r["state"], r["reasons"]) for r in
                       rows["requirements"] + rows["cases"]})
    assert states[0] == states[1]
    assert states[1]["GB-FGS-010"][0] == "stale" and states[1]["GB-OTA-020"][0] == "current"


def test_a_pedigree_digest_may_be_bare_or_prefixed():
    hexd = "0123456789abcdef" * 4
    for value in (hexd, "sha256:" + hexd):
        assert ParameterPedigree(pedigree="identified", sha256=value).sha256 == value
    with pytest.raises(ValueError):
        ParameterPedigree(pedigree="identified", sha256="md5:" + hexd[:32])


# --- fuzz: mutate a valid document, status and diff exit 0, 1 or 2, never 3 -------------

_SCHEMA = None


def _validator():
    global _SCHEMA
    if _SCHEMA is None:
        from fgs_verify.interchange import schemas

        _SCHEMA = jsonschema.Draft7Validator(json.loads(schemas.shipped_schema("results")))
    return _SCHEMA


json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-3, 3) | st.sampled_from(
        [0.5, -1e300, math.nan, math.inf, "", "maybe", "big", "pass", "sha256:" + "0" * 64])
    | st.text(max_size=5),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=4), inner,
                                                                 max_size=3),
    max_leaves=6)


def _mutate(doc, data) -> None:
    """Walk from the root to a random node, then drop it, replace it with a random JSON
    value or give it another type."""
    node, parent, key = doc, None, None
    while isinstance(node, (dict, list)) and node and data.draw(st.integers(0, 5)) > 0:
        keys = list(node) if isinstance(node, dict) else list(range(len(node)))
        parent, key = node, data.draw(st.sampled_from(keys))
        node = node[key]
    if parent is None:
        return
    action = data.draw(st.sampled_from(["drop", "replace", "retype"]))
    if action == "drop":
        del parent[key]
    elif action == "replace":
        parent[key] = data.draw(json_values)
    else:
        parent[key] = ([node] if not isinstance(node, list) else {"0": node} if node
                       else "[]") if not isinstance(node, str) else (
                       len(node) if data.draw(st.booleans()) else [node])


@settings(max_examples=int(os.environ.get("FGS_VERIFY_FUZZ_EXAMPLES", "60")), deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_fuzzed_documents_exit_0_1_or_2_and_never_pass_an_invalid_one(run_dir, good, tmp_path,
                                                                       capsys, data):
    root, results = run_dir
    doc = copy.deepcopy(good)
    for _ in range(data.draw(st.integers(1, 3))):
        _mutate(doc, data)
    bad = tmp_path / "fuzzed.json"
    bad.write_text(json.dumps(doc, allow_nan=True), encoding="utf-8")
    invalid = not _validator().is_valid(json.loads(bad.read_text(encoding="utf-8")))
    if isinstance(doc, dict) and doc.get("schema_version") in (1, 2):
        invalid = False       # read as an older schema and upgraded: the schema-3 oracle
        #                       does not apply
    code, out, err = _diff(results, bad, capsys)
    event(f"diff exit {code}, {'invalid' if invalid else 'valid'} by jsonschema")
    assert code in (0, 1, 2) and "Traceback" not in err, err
    if invalid:
        assert code == 2 and "no regression" not in out, (out, err)
    if code == 2:
        assert f"{bad}:" in err and ": error: " in err
    code_r, _, err_r = _diff(bad, results, capsys)
    assert code_r in (0, 1, 2) and (code_r == 2) == (code == 2), err_r
    if data.draw(st.integers(0, 3)) == 0:       # status loads the project: a quarter of them
        code, out, err = _status(root, bad, capsys)
        assert code in (0, 1, 2) and "Traceback" not in err, err
        if invalid:
            assert code == 2


def test_report_rerenders_a_schema_1_document_as_schema_3(run_dir, good, tmp_path, capsys):
    root, _ = run_dir
    old = tmp_path / "old.json"
    old.write_text(json.dumps(as_schema_1(good)), encoding="utf-8")
    capsys.readouterr()
    assert main(["--project", str(root), "report", str(old), "--out", str(tmp_path / "out"),
                 "--format", "json", "csv", "--no-cache"]) == 0
    err = capsys.readouterr().err
    assert err.count("an older results.json (schema 1) was read") == 1
    assert "stale result" not in err                        # bare hex digests still match
    new = json.loads((tmp_path / "out" / "results.json").read_text(encoding="utf-8"))
    new["provenance"].pop("render_notes", None)
    assert new == good
