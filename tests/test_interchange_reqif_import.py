"""``import reqif`` on files in the shapes DOORS, DOORS Next, Polarion, ReqIF Studio and
Enterprise Architect export (tests/fixtures/reqif/README.md), and on broken ones."""

from __future__ import annotations

import shutil
import zipfile
from pathlib import Path

import pytest
import yaml

from fgs_verify.cli import main
from fgs_verify.errors import SpecError
from fgs_verify.interchange.mapping import load_mapping
from fgs_verify.interchange.reqif_import import import_documents, sanitize_id
from fgs_verify.interchange.reqif_read import read_reqif
from fgs_verify.api import load_project, run_verification

from verify_builders import REPO, FakeSimulator

FIX = Path(__file__).parent / "fixtures" / "reqif"


def records(name: str, profile: str = "reqif-ig", mapping: Path | None = None) -> dict:
    result = import_documents(read_reqif(FIX / name), load_mapping(profile, mapping))
    return {r.id: r.data for r in result.requirements}


def run_import(tmp: Path, name: str, *extra: str) -> int:
    return main(["import", "reqif", str(FIX / name), "--into", str(tmp), *extra])


def test_doors_classic_ids_headings_lists_tables_enums_and_links():
    reqs = records("doors9_classic.reqif", "doors")
    assert sorted(reqs) == ["SRS-2", "SRS-3", "SRS-4"]     # SRS-1 is the "Pointing" heading
    srs2 = reqs["SRS-2"]
    assert srs2["title"] == "LOS stability"                # Object Short Text
    assert srs2["statement"] == (
        "The FGS shall hold the line of sight to better than 30\u00a0mas RMS per axis:\n\n"
        "- over a single exposure of\n"
        "  1. 300 s in the science band,\n"
        "  2. 60 s in the guide band;\n"
        "- at elevations from 20 to 60 deg.\n\n"
        "| Axis | Limit |\n| --- | --- |\n| cross-elevation | 30 mas |\n| elevation | 30 mas |")
    assert srs2["method"] == "analysis" and srs2["status"] == "draft" and "criteria" not in srs2
    assert srs2["attributes"] == {"ReqIF.ForeignID (source)": "2", "Absolute Number": 2,
                                  "Created On": "2024-02-01T10:00:00+01:00",
                                  "Created By": "j.doe", "Priority": "High",
                                  "section": "Pointing"}         # under the heading object
    assert reqs["SRS-3"]["parents"] == ["SRS-2"]           # from the hierarchy
    assert reqs["SRS-3"]["method"] == "test"
    assert reqs["SRS-4"]["parents"] == ["SRS-2"]           # from the Satisfies link
    assert reqs["SRS-4"]["method"] == "inspection"         # "Review of Design" (profile values)
    assert reqs["SRS-4"]["title"] == "The gyro angle random walk shall not exceed 0.002 deg/√h."


def test_doors_next_archive_equals_its_document_and_sanitises_numeric_ids():
    with zipfile.ZipFile(FIX / "doors_next.reqifz") as zf:
        assert zf.read("doors_next.reqif") == (FIX / "doors_next.reqif").read_bytes()
        assert "attachments/pointing-budget.png" in zf.namelist()
    reqs = records("doors_next.reqifz", "doors")
    assert reqs == records("doors_next.reqif", "doors")
    assert sorted(reqs) == ["REQ-1042", "REQ-1043"]        # Heading and Information skipped
    r = reqs["REQ-1042"]
    assert r["statement"] == ("The gondola shall point the telescope to within 1\u00a0arcsec of "
                              "the target (see [image: pointing-budget.png]).")
    assert r["attributes"]["original id"] == "1042"
    assert r["attributes"]["Subsystem"] == ["Gondola"]       # multi-valued enumeration
    assert reqs["REQ-1043"]["attributes"]["Subsystem"] == ["FGS", "Gondola"]
    assert reqs["REQ-1043"]["parents"] == ["REQ-1042"]


def test_polarion_names_dates_links_and_excluded_work_items():
    reqs = records("polarion.reqif", "polarion")
    assert sorted(reqs) == ["GBT-100", "GBT-101"]          # the Test Case is not imported
    assert reqs["GBT-100"]["statement"] == (
        'The OTA shall deliver a PSF FWHM <\u00a00.25" in every science band.\n'
        "Bands are listed in the band table <https://polarion.example/GBT/wiki/Bands>.")
    assert reqs["GBT-100"]["attributes"]["created"] == "2025-01-14T09:12:55.000Z"
    assert reqs["GBT-100"]["attributes"]["status"] == "approved"   # kept, not the fgs status
    assert reqs["GBT-100"]["status"] == "draft"                     # no criteria yet
    assert reqs["GBT-101"]["parents"] == ["GBT-100"]
    assert reqs["GBT-101"]["method"] == "test"
    assert reqs["GBT-101"]["statement"].endswith("at:\n\n1. 300–350 nm,\n2. every longer band.")


def test_reqif_studio_deep_hierarchy_and_sanitised_lower_case_ids():
    reqs = records("reqif_studio.reqif")
    assert reqs["REQ-1"].get("parents") is None
    assert reqs["REQ-1-1"]["parents"] == ["REQ-1"]
    assert reqs["REQ-1-1-1"]["parents"] == ["REQ-1-1"]
    assert reqs["REQ-1-1-1"]["attributes"] == {"Safety relevant": False,
                                               "original id": "req_1.1.1",
                                               "section": "Fast steering mirror control"}
    assert reqs["REQ-1-1"]["statement"] == ("The controller shall offer the modes\n\n"
                                            "- P (accumulating),\n- PID with\n"
                                            "  - a filtered derivative,\n  - anti-windup;\n"
                                            "- LQR.")


def test_enterprise_architect_with_a_user_mapping():
    reqs = records("enterprise_architect.reqif", mapping=FIX / "ea_mapping.yaml")
    assert sorted(reqs) == ["GB-PWR-001", "GB-PWR-002"]
    assert reqs["GB-PWR-002"]["parents"] == ["GB-PWR-001"]            # Derive connector
    attrs = reqs["GB-PWR-001"]["attributes"]
    assert attrs["ReqIF.ForeignID (source)"] == "{8B3C6E10-4D2A-4f8e-9C11-0A5B7D1E2F01}"
    assert "Version" not in attrs                                     # dropped by the mapping
    without = records("enterprise_architect.reqif")                   # GUIDs as ids
    assert sorted(without) == ["REQ-1C2D3E4F-5A6B-4C7D-8E9F-A0B1C2D3E4F5",
                               "REQ-8B3C6E10-4D2A-4F8E-9C11-0A5B7D1E2F01"]


@pytest.mark.parametrize("raw, expected", [("GB-FGS-010", "GB-FGS-010"), ("42", "REQ-42"),
                                           ("req_1.1", "REQ-1-1"), ("SRS 7", "SRS-7"),
                                           ("FOO", "REQ-FOO"), ("---", None)])
def test_id_sanitising_rule(raw, expected):
    assert sanitize_id(raw, load_mapping()) == expected
    strict = load_mapping().model_copy(update={"sanitize_ids": False})
    assert sanitize_id(raw, strict) == (raw if raw == expected else None)


def _error(tmp_path, text: str, *args: str) -> str:
    path = tmp_path / "in.reqif"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(SpecError) as exc:
        import_documents(read_reqif(path), load_mapping(*args))
    return "\n".join(i.format() for i in exc.value.issues).replace(str(path), "IN")


def _line_of(text: str, needle: str) -> int:
    return text[:text.index(needle)].count("\n") + 1


def test_malformed_xml_is_located(tmp_path):
    text = (FIX / "polarion.reqif").read_text()
    cut = text[:text.index('LONG-NAME="title"') + 10]          # inside an attribute value
    msg = _error(tmp_path, cut)
    assert msg.startswith(f"IN:{cut.count(chr(10)) + 1}:") and "malformed XML" in msg


def _import(tmp_path, text: str, *args: str, strict: bool = False):
    path = tmp_path / "in.reqif"
    path.write_text(text, encoding="utf-8")
    return import_documents(read_reqif(path), load_mapping(*args), strict=strict), path


def _warnings(result, path) -> list[str]:
    return [w.format().replace(str(path), "IN") for w in result.warnings]


def test_missing_id_attribute_takes_the_identifier_and_a_missing_identifier_skips(tmp_path):
    text = (FIX / "polarion.reqif").read_text()
    start = text.index('<ATTRIBUTE-VALUE-STRING THE-VALUE="GBT-101">')
    end = text.index("</ATTRIBUTE-VALUE-STRING>", start) + len("</ATTRIBUTE-VALUE-STRING>")
    no_id = text[:start] + text[end:]
    line = _line_of(no_id, '<SPEC-OBJECT IDENTIFIER="_pol_GBT-101"')
    result, path = _import(tmp_path, no_id, "polarion")
    reqs = {r.id: r.data for r in result.requirements}
    assert sorted(reqs) == ["GBT-100", "REQ-POL-GBT-101"]
    assert reqs["REQ-POL-GBT-101"]["attributes"]["original id"] == "_pol_GBT-101"
    assert reqs["REQ-POL-GBT-101"]["parents"] == ["GBT-100"]        # links still resolve
    assert _warnings(result, path) == [
        f"IN:{line}:9: warning: SPEC-OBJECT _pol_GBT-101 has no id attribute (none of "
        "['ReqIF.ForeignID', 'id', 'ID']): its id is REQ-POL-GBT-101, from its IDENTIFIER "
        "'_pol_GBT-101'"]
    with pytest.raises(SpecError) as exc:                           # --strict: an error
        _import(tmp_path, no_id, "polarion", strict=True)
    assert exc.value.issues[0].format().replace(str(path), "IN").startswith(
        f"IN:{line}:9: error: SPEC-OBJECT _pol_GBT-101 has no id attribute")
    no_ident = text.replace('<SPEC-OBJECT IDENTIFIER="_pol_GBT-101"', "<SPEC-OBJECT")
    line = _line_of(text, '<SPEC-OBJECT IDENTIFIER="_pol_GBT-101"')
    result, path = _import(tmp_path, no_ident, "polarion")
    assert [r.id for r in result.requirements] == ["GBT-100"]
    assert f"IN:{line}:9: warning: <SPEC-OBJECT> has no IDENTIFIER attribute: skipped" \
        in _warnings(result, path)
    assert result.skipped["objects without IDENTIFIER"] == 1 and result.objects_read == 3


def test_duplicate_ids_get_a_stable_suffix_and_a_warning_naming_both_places(tmp_path):
    text = (FIX / "polarion.reqif").read_text()
    dup = text.replace('THE-VALUE="GBT-101"', 'THE-VALUE="GBT-100"')
    first = _line_of(dup, '<SPEC-OBJECT IDENTIFIER="_pol_GBT-100"')
    second = _line_of(dup, '<SPEC-OBJECT IDENTIFIER="_pol_GBT-101"')
    result, path = _import(tmp_path, dup, "polarion")
    import hashlib
    suffix = hashlib.sha256(b"_pol_GBT-101").hexdigest().upper()[:4]   # its IDENTIFIER
    assert [r.id for r in result.requirements] == ["GBT-100", f"GBT-100-{suffix}"]
    assert _warnings(result, path) == [
        f"IN:{second}:9: warning: id 'GBT-100' is also the id of the object at IN:{first}:9: "
        f"this one is imported as 'GBT-100-{suffix}'"]
    again, _ = _import(tmp_path, dup, "polarion")                   # stable
    assert [r.id for r in again.requirements] == [r.id for r in result.requirements]


def test_zero_requirements_is_an_error_that_says_why(tmp_path):
    text = (FIX / "polarion.reqif").read_text()
    only_tests = text.replace('LONG-NAME="Requirement"', 'LONG-NAME="Test Case"')
    msg = _error(tmp_path, only_tests, "polarion")
    assert msg.startswith("IN: error: no requirement imported: 3 object(s) read (3 of type "
                          "'Test Case')")
    assert "3 objects of type 'Test Case' (not imported by the mapping)" in msg
    assert "choose another --profile or a --mapping file" in msg


def test_bad_mapping_file_is_located(tmp_path):
    bad = tmp_path / "map.yaml"
    bad.write_text("extends: reqif-ig\nfields:\n  idd: [Alias]\nsanitize_ids: maybe\n")
    with pytest.raises(SpecError) as exc:
        load_mapping("reqif-ig", bad)
    text = "\n".join(i.format() for i in exc.value.issues)
    assert f"{bad}:3:8: error: field 'fields.idd'" in text
    assert f"{bad}:4:15: error: field 'sanitize_ids'" in text


def test_broken_archive_and_wrong_root(tmp_path):
    arch = tmp_path / "x.reqifz"
    arch.write_bytes(b"PK\x03\x04 not really a zip")
    with pytest.raises(SpecError, match=r"not a \.reqifz archive|broken"):
        read_reqif(arch)
    assert "the root element is <html>" in _error(tmp_path, "<html><body/></html>")


def _project_with_models(tmp: Path) -> Path:
    shutil.copytree(REPO / "models", tmp / "models")
    (tmp / "verification").mkdir()
    return tmp


def test_imported_requirements_validate_as_drafts_and_run_not_verified(tmp_path, capsys):
    root = _project_with_models(tmp_path)
    assert run_import(root, "doors9_classic.reqif", "--profile", "doors") == 0
    err = capsys.readouterr().err
    assert "3 requirement(s) read" in err and "3 new file(s)" in err
    assert (root / ".fgs-verify" / "schemas" / "requirement.schema.json").is_file()
    project = load_project(root)
    assert project.errors == []
    assert [w.message for w in project.warnings if "SRS-2" in w.path] == [
        "requirement SRS-2 has no criteria yet (a draft; its status is not_verified until "
        "criteria and cases are added)"]
    results = run_verification(project, executor=FakeSimulator().executor())
    assert {r["id"]: r["status"] for r in results["requirements"]} == {
        "SRS-2": "not_verified", "SRS-3": "not_verified", "SRS-4": "not_verified"}


def test_an_approved_requirement_still_needs_a_criterion(tmp_path):
    root = _project_with_models(tmp_path)
    assert run_import(root, "reqif_studio.reqif") == 0
    path = root / "requirements" / "REQ-1.yaml"
    path.write_text(path.read_text().replace("status: draft", "status: approved"))
    errors = [e for e in load_project(root).errors if e.path == str(path)]
    assert [e.message for e in errors] == [
        "field 'criteria': Value error, a requirement with status 'approved' needs at least "
        "one criterion (only a draft may have none)"]


def test_nothing_is_overwritten_without_update_which_prints_the_changes(tmp_path, capsys):
    root = _project_with_models(tmp_path)
    assert run_import(root, "polarion.reqif", "--profile", "polarion") == 0
    path = root / "requirements" / "GBT-101.yaml"
    data = yaml.safe_load(path.read_text())
    data["title"] = "Edited title"
    data["criteria"] = [{"id": "main", "metric": "strehl_ratio", "operator": ">=",
                         "threshold": 0.85, "conditions": {"band_nm": [300.0, 350.0]}}]
    data["status"] = "approved"
    edited = yaml.safe_dump(data, sort_keys=False, allow_unicode=True)
    path.write_text(edited)
    capsys.readouterr()
    assert run_import(root, "polarion.reqif", "--profile", "polarion") == 2
    out, err = capsys.readouterr()
    assert "changed   requirements/GBT-101.yaml" in out
    assert "~ title: Edited title -> Strehl ratio (static WFE)" in out
    assert "nothing written" in err and path.read_text() == edited
    assert run_import(root, "polarion.reqif", "--profile", "polarion", "--dry-run") == 0
    assert path.read_text() == edited
    assert run_import(root, "polarion.reqif", "--profile", "polarion", "--update") == 0
    updated = yaml.safe_load(path.read_text())
    assert updated["title"] == "Strehl ratio (static WFE)"
    assert updated["criteria"] == data["criteria"] and updated["status"] == "approved"
    capsys.readouterr()
    assert run_import(root, "polarion.reqif", "--profile", "polarion") == 0
    assert "0 new file(s), 0 changed, 2 unchanged" in capsys.readouterr().err


def test_dry_run_writes_nothing_and_prints_the_files(tmp_path, capsys):
    assert run_import(tmp_path, "reqif_studio.reqif", "--dry-run") == 0
    out = capsys.readouterr().out
    assert "new       requirements/REQ-1-1.yaml" in out and "    id: REQ-1-1" in out
    assert list(tmp_path.iterdir()) == []


def test_profiles_cover_what_the_exporter_writes():
    from fgs_verify.commands import import_
    from fgs_verify.interchange import mapping
    from fgs_verify.interchange.reqif_values import REQUIREMENT_NAMES, RESULT_NAMES

    assert import_.PROFILES is mapping.PROFILES         # one source (profiles.py)
    ig = load_mapping("reqif-ig")
    mapped = {n for names in ig.fields.values() for n in names} | set(ig.drop)
    assert set(REQUIREMENT_NAMES) <= mapped
    assert {n for n in RESULT_NAMES if n in REQUIREMENT_NAMES} <= set(ig.drop)
    for name in mapping.PROFILES:      # every shipped profile loads and keeps the case type out
        assert not load_mapping(name).imports_type("fgs-verify verification case")


def test_field_diff_names_each_changed_leaf():
    from fgs_verify.interchange.import_write import field_diff

    old = {"title": "a", "criteria": [{"id": "x", "threshold": "1 mas"}], "notes": "n"}
    new = {"title": "a", "criteria": [{"id": "x", "threshold": "2 mas"}, {"id": "y"}],
           "tags": ["t"]}
    assert field_diff(old, new) == ["~ criteria[0].threshold: 1 mas -> 2 mas",
                                    "+ criteria[1]: {id: y}", "- notes: n", "+ tags: [t]"]


def test_cli_exits_2_with_the_location_and_writes_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.reqif"
    bad.write_text('<?xml version="1.0"?>\n<REQ-IF>\n  <THE-HEADER>\n</REQ-IF>\n')
    out = tmp_path / "proj"
    assert main(["import", "reqif", str(bad), "--into", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:4:" in err and "malformed XML" in err
    assert not out.exists()
