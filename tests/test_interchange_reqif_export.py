"""``export reqif``: valid against the OMG ReqIF 1.2 XSD, read back by the ``reqif``
library, deterministic, with the results' status, verdicts and digest when given."""

from __future__ import annotations

import hashlib
import io
import json
import os
import zipfile
from pathlib import Path

import pytest
import xmlschema
from reqif.parser import ReqIFParser

import reqif
from fgs_verify.cli import main
from fgs_verify.interchange.reqif_export import FIXED_TIMESTAMP, export_project
from fgs_verify.api import load_project, run_verification

from verify_builders import REPO, FakeSimulator, empty_project, requirement, sim_case, write

XSD = Path(reqif.__file__).parent / "reqif_schema" / "reqif.xsd"


@pytest.fixture(scope="module")
def xsd():
    return xmlschema.XMLSchema(str(XSD))


@pytest.fixture(scope="module")
def shipped():
    return load_project(REPO)


def _xsd_errors(schema, data: bytes) -> list[str]:
    return [f"{e.path}: {e.reason}" for e in schema.iter_errors(io.BytesIO(data))]


def _objects(data: bytes):
    bundle = ReqIFParser.parse_from_string(data.decode("utf-8"))
    content = bundle.core_content.req_if_content
    types = {t.identifier: t for t in content.spec_types}
    out = {}
    for o in content.spec_objects:
        names = {}
        for a in o.attributes:
            d = types[o.spec_object_type].attribute_map[a.definition_ref]
            names[d.long_name] = a.value
        out[o.identifier] = names
    return bundle, out


def test_shipped_project_validates_against_the_reqif_xsd(xsd, shipped):
    data, notes = export_project(shipped)
    assert notes == []
    assert _xsd_errors(xsd, data) == []


def test_library_reads_back_every_object_relation_and_the_tree(shipped):
    data, _ = export_project(shipped)
    bundle, objects = _objects(data)
    assert bundle.exceptions == []
    for rid, r in shipped.requirements.items():
        values = objects[f"_REQ.{rid}"]
        assert values["ReqIF.ForeignID"] == rid and values["ReqIF.Name"] == r.spec.title
        assert json.loads(values["fgs.Criteria"])[0]["id"] == r.spec.criteria[0].id
    for cid in shipped.cases:
        assert objects[f"_VC.{cid}"]["ReqIF.ForeignID"] == cid
    content = bundle.core_content.req_if_content
    rel = {(r.relation_type_ref, r.source, r.target) for r in content.spec_relations}
    for rid, r in shipped.requirements.items():
        for p in r.spec.parents:
            target = f"_OBJ.{p}" if p in shipped.objectives else f"_REQ.{p}"
            assert ("_T.PARENT", f"_REQ.{rid}", target) in rel
    for cid, c in shipped.cases.items():
        for rid in c.requirement_ids:
            assert ("_T.VERIFIED-BY", f"_REQ.{rid}", f"_VC.{cid}") in rel
    placed = [h.spec_object for h in bundle.iterate_specification_hierarchy(
        content.specifications[0])]
    assert sorted(placed) == sorted(o.identifier for o in content.spec_objects)


def test_reexport_is_byte_identical_and_identifiers_follow_the_ids(shipped, monkeypatch):
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    first, _ = export_project(shipped)
    again, _ = export_project(load_project(REPO))
    assert first == again
    text = first.decode()
    assert 'IDENTIFIER="_REQ.GB-FGS-010"' in text and 'IDENTIFIER="_VC.VC-FGS-010-01"' in text
    assert f'LAST-CHANGE="{FIXED_TIMESTAMP}"' in text
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    stamped, _ = export_project(shipped)
    assert 'LAST-CHANGE="2023-11-14T22:13:20Z"' in stamped.decode()


def test_reqifz_archive_holds_the_same_document(shipped):
    plain, _ = export_project(shipped)
    archive, _ = export_project(shipped, archive_member="gigabit.reqif")
    with zipfile.ZipFile(io.BytesIO(archive)) as zf:
        assert zf.namelist() == ["gigabit.reqif"]
        assert zf.read("gigabit.reqif") == plain
    assert export_project(shipped, archive_member="gigabit.reqif")[0] == archive


@pytest.fixture(scope="module")
def run_project(tmp_path_factory):
    root = empty_project(tmp_path_factory.mktemp("proj"))
    write(root / "requirements" / "GB-FGS-010.yaml",
          requirement("GB-FGS-010", statement="Hold the LOS & be <quiet>."))
    write(root / "requirements" / "GB-FGS-020.yaml", requirement("GB-FGS-020"))
    write(root / "verification" / "VC-FGS-010-01.yaml",
          sim_case("VC-FGS-010-01", "[GB-FGS-010]", runs=3))
    write(root / "verification" / "VC-FGS-020-01.yaml",
          sim_case("VC-FGS-020-01", "[GB-FGS-020]", sensors="ideal", runs=2))
    sim = FakeSimulator(std_mas=lambda kw, s: 12.0 if kw["sensors"] == "ideal" else 45.0)
    results = run_verification(load_project(root), executor=sim.executor())
    path = root / "results.json"
    path.write_text(json.dumps(results), encoding="utf-8")
    return root, results, path


def test_results_add_status_verdicts_values_and_digest(xsd, run_project):
    root, results, path = run_project
    digest = "sha256:" + hashlib.sha256(path.read_bytes()).hexdigest()
    data, notes = export_project(load_project(root), results, digest)
    assert notes == [] and _xsd_errors(xsd, data) == []
    _, objects = _objects(data)
    status = {r["id"]: r["status"] for r in results["requirements"]}
    assert status == {"GB-FGS-010": "failed", "GB-FGS-020": "verified"}
    assert objects["_REQ.GB-FGS-010"]["fgs.VerificationStatus"] == ["_EV.VSTATUS.failed"]
    assert objects["_REQ.GB-FGS-020"]["fgs.VerificationStatus"] == ["_EV.VSTATUS.verified"]
    assert "VC-FGS-010-01 fail: 45 mas" in objects["_REQ.GB-FGS-010"]["fgs.Verdicts"]
    case = {c["id"]: c for c in results["cases"]}["VC-FGS-010-01"]
    vc = objects["_VC.VC-FGS-010-01"]
    assert vc["fgs.Verdict"] == ["_EV.VERDICT.fail"]
    assert float(vc["fgs.Value"]) == case["value"] == 45.0
    assert float(vc["fgs.Margin"]) == pytest.approx(30.0 - 45.0)
    assert vc["fgs.ResultsDigest"] == digest
    assert f'LAST-CHANGE="{results["generated_at"]}"' in data.decode()


def test_stale_results_are_noted(run_project, tmp_path):
    root, results, _ = run_project
    changed = json.loads(json.dumps(results))
    changed["requirements"][0]["sha256"] = "0" * 64
    _, notes = export_project(load_project(root), changed, "sha256:x")
    assert len(notes) == 1 and "changed since the results were written" in notes[0]


def test_cli_writes_the_file_and_refuses_bad_results(run_project, tmp_path, capsys):
    root, _, results_path = run_project
    out = tmp_path / "out" / "fgs.reqif"
    assert main(["--project", str(root), "export", "reqif", str(out),
                 "--results", str(results_path)]) == 0
    assert out.read_bytes().startswith(b'<?xml version="1.0" encoding="UTF-8"?>')
    assert "2 requirement(s), 2 case(s)" in capsys.readouterr().err
    bad = tmp_path / "bad.json"
    bad.write_text('{"schema": "something else"}')
    assert main(["--project", str(root), "export", "reqif", str(tmp_path / "x.reqif"),
                 "--results", str(bad)]) == 2
    assert "not an fgs-verify results document" in capsys.readouterr().err
    assert not (tmp_path / "x.reqif").exists()


def test_cli_refuses_an_invalid_project(tmp_path, capsys):
    root = empty_project(tmp_path)
    write(root / "requirements" / "GB-X-1.yaml", "id: GB-X-1\ntitel: typo\n")
    assert main(["--project", str(root), "export", "reqif", str(tmp_path / "x.reqif")]) == 2
    assert "GB-X-1.yaml:2:1: error: unknown field 'titel'" in capsys.readouterr().err
    assert not (tmp_path / "x.reqif").exists()


def test_validate_and_help_do_not_import_reqif_or_lxml():
    import subprocess
    import sys

    code = ("import sys; from fgs_verify.cli import main; "
            f"main(['--project', {str(REPO)!r}, 'validate']); "
            "print(sorted(m for m in ('reqif', 'lxml', 'jsonschema') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={**os.environ, "PYTHONWARNINGS": "ignore"}, check=False)
    assert out.stdout.strip().splitlines()[-1] == "[]"
