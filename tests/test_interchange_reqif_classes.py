"""The five classes of real ReqIF exports the import used to refuse (issue 23), one fixture
each in tests/fixtures/reqif/classes/ (the README there names the structure each follows):
lenient by default (what can be read is imported, the rest is a located warning), refused
under --strict with every warning located; the profile follows the exporting tool."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from fgs_verify.cli import main
from fgs_verify.errors import SpecError
from fgs_verify.interchange.mapping import load_mapping
from fgs_verify.interchange.profiles import detect_profile
from fgs_verify.interchange.reqif_import import import_documents
from fgs_verify.interchange.reqif_read import attribute_names, read_reqif

CLASSES = Path(__file__).parent / "fixtures" / "reqif" / "classes"
LOCATED = re.compile(r"^(?P<path>[^:]+):(?P<line>\d+):(?P<col>\d+): (?P<sev>error|warning): ")


def _import(name: str, profile: str | None = None, strict: bool = False):
    docs = read_reqif(CLASSES / name)
    chosen = profile or detect_profile(docs[0].header, attribute_names(docs))[0]
    return import_documents(docs, load_mapping(chosen), strict=strict)


def _line(name: str, needle: str) -> int:
    text = (CLASSES / name).read_text(encoding="utf-8")
    return text[:text.index(needle)].count("\n") + 1


def test_class1_no_id_attribute_takes_the_identifier_with_the_prefix():
    result = _import("class1_no_id_attribute.reqif")
    reqs = {r.id: r.data for r in result.requirements}
    first, second = ("REQ-6D1F2A0C-8B3E-4C11-9A57-1E2F3A4B5C01",
                     "REQ-6D1F2A0C-8B3E-4C11-9A57-1E2F3A4B5C02")
    assert sorted(reqs) == [first, second]
    assert reqs[first]["title"] == "Azimuth pointing"
    assert reqs[first]["statement"] == "The gondola shall point in azimuth to within 2 arcmin."
    assert reqs[first]["attributes"]["original id"] == "_6d1f2a0c-8b3e-4c11-9a57-1e2f3a4b5c01"
    assert reqs[second]["parents"] == [first]                        # SPEC-HIERARCHY
    assert result.fallback_ids == {"IDENTIFIER": 2}
    assert [w.line for w in result.warnings] == [
        _line("class1_no_id_attribute.reqif", 'IDENTIFIER="_6d1f2a0c-8b3e-4c11-9a57-1e2f3a4b5c01"'),
        _line("class1_no_id_attribute.reqif", 'IDENTIFIER="_6d1f2a0c-8b3e-4c11-9a57-1e2f3a4b5c02"')]


def test_class1_long_name_first_is_the_other_reading():
    mapping = load_mapping("reqif-ig").model_copy(update={"id_fallback": ["long-name",
                                                                          "identifier"]})
    result = import_documents(read_reqif(CLASSES / "class1_no_id_attribute.reqif"), mapping)
    assert sorted(r.id for r in result.requirements) == ["REQ-AZIMUTH-POINTING",
                                                         "REQ-ELEVATION-POINTING"]
    none = load_mapping("reqif-ig").model_copy(update={"id_fallback": []})
    with pytest.raises(SpecError, match=r"skipped: 2 objects without an id"):
        import_documents(read_reqif(CLASSES / "class1_no_id_attribute.reqif"), none)


def test_class2_pretty_printed_refs_and_any_child_order_resolve():
    result = _import("class2_doors_type_refs.reqif")
    reqs = {r.id: r.data for r in result.requirements}
    assert sorted(reqs) == ["FSC-1", "FSC-2"]
    assert reqs["FSC-1"]["statement"] == ("The focal-plane star camera shall deliver a centroid "
                                          "at 50 Hz.")                  # THE-VALUE first
    assert reqs["FSC-2"]["parents"] == ["FSC-1"]                     # Satisfies, REFs padded
    # the one reference that really resolves to nothing is a located warning, not a refusal
    assert [(w.line, w.message) for w in result.warnings] == [
        (_line("class2_doors_type_refs.reqif", 'IDENTIFIER="_d9o3"'),
         "SPEC-OBJECT _d9o3: its type '_d9t_interface_module' is no SPEC-OBJECT-TYPE of this "
         "file: skipped")]
    assert result.skipped["objects of an unknown type"] == 1 and result.objects_read == 3


def test_class3_colliding_ids_get_stable_suffixes():
    result = _import("class3_colliding_ids.reqif")
    ids = [r.id for r in result.requirements]
    assert len(ids) == 4 and len(set(ids)) == 4
    assert ids[0] == "REQ-GBT" and re.fullmatch(r"REQ-GBT-[0-9A-F]{4}", ids[1])
    assert ids[2] == "REQ-1-2" and re.fullmatch(r"REQ-1-2-[0-9A-F]{4}", ids[3])
    originals = [r.data["attributes"]["original id"] for r in result.requirements]
    assert originals == ["GBT-***", "GBT-***", "1.2", "1-2"]
    assert result.renamed == [("REQ-GBT", ids[1]), ("REQ-1-2", ids[3])]
    assert ids == [r.id for r in _import("class3_colliding_ids.reqif").requirements]


def test_class4_heading_with_text_is_a_requirement_heading_only_a_section():
    result = _import("class4_doors_heading_and_text.reqif")
    reqs = {r.id: r.data for r in result.requirements}
    assert sorted(reqs) == ["STK-7", "TEL-2", "TEL-3"]               # TEL-1: heading only
    assert reqs["TEL-2"]["title"] == "PSF width"                     # the Object Heading
    assert reqs["TEL-2"]["attributes"]["section"] == "Image quality"
    assert reqs["TEL-3"]["parents"] == ["TEL-2"] and "parents" not in reqs["TEL-2"]
    assert reqs["STK-7"]["statement"] == ("Astronomers shall get diffraction-limited images "
                                          "over 300 s exposures.")   # unmapped XHTML
    assert result.skipped["headings (kept as sections)"] == 1
    assert ["'Requirement Text' is taken as the statement" in w.message
            for w in result.warnings] == [True]


def test_class5_broken_values_are_skipped_one_by_one():
    name = "class5_rmf_broken_values.reqif"
    result = _import(name)
    reqs = {r.id: r.data for r in result.requirements}
    assert sorted(reqs) == ["REQ-1", "REQ-1-1", "REQ-2"]
    assert reqs["REQ-1"]["attributes"] == {"ReqIF.ForeignCreatedOn": "2002-01-01T00:00:00",
                                           "original id": "1"}     # valueless one skipped
    assert "ReqIF.ForeignCreatedOn" not in reqs["REQ-1-1"]["attributes"]   # bad date
    assert "Effort" not in reqs["REQ-1-1"]["attributes"]             # unknown datatype
    assert reqs["REQ-1-1"]["parents"] == ["REQ-1"]
    assert reqs["REQ-2"]["statement"] == "Obj2" and "parents" not in reqs["REQ-2"]
    lines = {w.line: w.message for w in result.warnings}
    assert "has no <DEFINITION> reference: value skipped" in lines[
        _line(name, '<ATTRIBUTE-VALUE-STRING THE-VALUE="Max Mustermann"/>')]
    assert "'02.02.2003' is not a valid date" in lines[_line(name, 'THE-VALUE="02.02.2003"')]
    assert "unknown datatype <DATATYPE-DEFINITION-DURATION>" in lines[
        _line(name, "<DATATYPE-DEFINITION-DURATION")]
    assert "object 'ID_TC1200_SpecObject1' is unknown" in lines[
        _line(name, 'IDENTIFIER="ID_TC1100_SpecRelation1"')]


NAMES = sorted(p.name for p in CLASSES.glob("*.reqif"))


@pytest.mark.parametrize("name", [n for n in NAMES if not n.startswith("class2")] +
                         ["class2_doors_type_refs.reqif"])
def test_strict_fails_located_and_writes_nothing(name, tmp_path, capsys):
    out = tmp_path / "proj"
    assert main(["import", "reqif", str(CLASSES / name), "--into", str(out), "--strict"]) == 2
    err = capsys.readouterr().err
    errors = [line for line in err.splitlines() if ": error: " in line]
    located = [m for m in map(LOCATED.match, errors) if m and int(m["line"]) > 0]
    assert located, err
    assert all(m["path"] == str(CLASSES / name) for m in located)
    assert "--strict: " in err and "warning(s) are errors" in err
    assert not out.exists()
    # and without --strict every one of them imports
    assert main(["import", "reqif", str(CLASSES / name), "--into", str(out)]) == 0
    assert list((out / "requirements").glob("*.yaml"))


def test_the_profile_follows_the_tool_and_is_printed(tmp_path, capsys):
    expected = {"class1_no_id_attribute.reqif": "reqif-ig",
                "class2_doors_type_refs.reqif": "doors (from SOURCE-TOOL-ID 'DOORS 9.7.2')",
                "class3_colliding_ids.reqif": "polarion (from SOURCE-TOOL-ID 'Polarion ALM 2404')",
                "class4_doors_heading_and_text.reqif": "doors (from SOURCE-TOOL-ID",
                "class5_rmf_broken_values.reqif": "reqif-ig (from the Implementation Guide"}
    for name, shown in expected.items():
        assert main(["import", "reqif", str(CLASSES / name), "--into", str(tmp_path),
                     "--dry-run"]) == 0
        assert f"fgs-verify: profile {shown}" in capsys.readouterr().err
    # --profile overrides: class 4 under reqif-ig maps no Object Identifier (ids from the
    # IDENTIFIER) and no Object Heading (TEL-1 has no statement: skipped, not a section)
    assert main(["import", "reqif", str(CLASSES / "class4_doors_heading_and_text.reqif"),
                 "--into", str(tmp_path), "--dry-run", "--profile", "reqif-ig"]) == 0
    out, err = capsys.readouterr()
    assert "fgs-verify: profile reqif-ig (from --profile)" in err
    assert "new       requirements/REQ-DN-O2.yaml" in out and "TEL-2.yaml" not in out
    assert "skipped 1 objects without a statement" in err


@pytest.mark.parametrize("header, names, profile", [
    ({"SOURCE-TOOL-ID": "DOORS 9.6.1.11"}, set(), "doors"),
    ({"REQ-IF-TOOL-ID": "IBM Engineering Requirements Management DOORS Next"}, set(), "doors"),
    ({"SOURCE-TOOL-ID": "Polarion ALM 2410"}, set(), "polarion"),
    ({"SOURCE-TOOL-ID": "Enterprise Architect 16.1"}, set(), "enterprise-architect"),
    ({"SOURCE-TOOL-ID": "fgs-verify 0.1"}, {"Object Text"}, "reqif-ig"),
    ({"SOURCE-TOOL-ID": "some exporter"}, {"Object Text", "Object Heading"}, "doors"),
    ({"SOURCE-TOOL-ID": "ProR (http://pror.org)"}, {"ReqIF.Text"}, "reqif-ig"),
    ({}, set(), "reqif-ig")])
def test_detect_profile(header, names, profile):
    assert detect_profile(header, names)[0] == profile


def test_summary_counts_and_dry_run(tmp_path, capsys):
    assert main(["import", "reqif", str(CLASSES / "class5_rmf_broken_values.reqif"),
                 "--into", str(tmp_path), "--dry-run"]) == 0
    err = capsys.readouterr().err
    assert ("fgs-verify: 3 object(s) read, 3 imported (3 requirement(s), 0 objective(s)), "
            "1 skipped, 7 warning(s)") in err
    assert "fgs-verify: skipped 1 relations with an unknown end or type" in err
    assert list(tmp_path.iterdir()) == []


def test_nothing_importable_is_refused_with_the_counts(tmp_path):
    text = (CLASSES / "class2_doors_type_refs.reqif").read_text(encoding="utf-8")
    broken = text.replace("_d9t_req\n", "_d9t_gone\n")
    path = tmp_path / "gone.reqif"
    path.write_text(broken, encoding="utf-8")
    with pytest.raises(SpecError) as exc:
        import_documents(read_reqif(path), load_mapping("doors"))
    last = exc.value.issues[-1].format()
    assert last.startswith(f"{path}: error: no requirement imported: 3 object(s) read")
    assert "skipped: 3 objects of an unknown type" in last
    assert sum("is no SPEC-OBJECT-TYPE of this file: skipped" in i.message
               for i in exc.value.issues if i.severity == "warning") == 3


def test_a_new_folder_is_told_what_it_lacks(tmp_path, capsys):
    assert main(["import", "reqif", str(CLASSES / "class2_doors_type_refs.reqif"),
                 "--into", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert "the imported project has no verification cases" in err
    assert "fgs-verify new case VC-ID-01 --verifies ID" in err
    assert "next: fgs-verify" not in err
    (tmp_path / "verification").mkdir()
    (tmp_path / "verification" / "VC-FSC-1-01.yaml").write_text("id: VC-FSC-1-01\n")
    assert main(["import", "reqif", str(CLASSES / "class2_doors_type_refs.reqif"),
                 "--into", str(tmp_path)]) == 0
    assert "next: fgs-verify --project" in capsys.readouterr().err
