"""Hostile ReqIF input (issue 25 faults 1 and 8): zip bombs and huge members of a
``.reqifz``, oversized attribute values, a wrong or missing namespace, DTD entities and
XIncludes. Each ends in a located error (exit 2, nothing written) or a located warning, in
bounded time and memory; the archives are small crafted files."""

from __future__ import annotations

import struct
import tracemalloc
import zipfile
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fgs_verify.cli import main
from fgs_verify.errors import SpecError
from fgs_verify.interchange import reqif_archive, reqif_values_in, xhtml
from fgs_verify.interchange.mapping import load_mapping
from fgs_verify.interchange.reqif_import import import_documents
from fgs_verify.interchange.reqif_read import read_reqif
from fgs_verify.spec.limits import MAX_STRING_CHARS

FIX = Path(__file__).parent / "fixtures" / "reqif"
POLARION = (FIX / "polarion.reqif").read_text(encoding="utf-8")
SENTENCE = 'The OTA shall deliver a PSF FWHM &lt;&#160;0.25" in every science band.'
NS = 'xmlns="http://www.omg.org/spec/ReqIF/20110401/reqif.xsd" '


def _errors(path: Path, *args: str) -> str:
    with pytest.raises(SpecError) as exc:
        import_documents(read_reqif(path), load_mapping("polarion"), **dict.fromkeys(args, True))
    return "\n".join(i.format() for i in exc.value.issues)


def _cli(tmp_path: Path, path: Path, capsys, *extra: str) -> tuple[int, str]:
    out = tmp_path / "proj"
    rc = main(["import", "reqif", str(path), "--into", str(out), "--profile", "polarion",
               *extra])
    err = capsys.readouterr().err
    assert rc != 2 or not out.exists()          # an error writes nothing
    return rc, err


def _zip(path: Path, members: dict[str, bytes]) -> Path:
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as zf:
        for name, data in members.items():
            zf.writestr(name, data)
    return path


# -- archives ---------------------------------------------------------------------------------
def test_a_high_ratio_member_is_refused_from_its_header_before_it_is_inflated(tmp_path):
    bomb = _zip(tmp_path / "bomb.reqifz", {"a.reqif": b"\0" * (8 * 1024 * 1024)})
    assert bomb.stat().st_size < 64 * 1024
    tracemalloc.start()
    with pytest.raises(SpecError) as exc:
        read_reqif(bomb)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    msg = exc.value.issues[0].format()
    assert msg.startswith(f"{bomb}!a.reqif: error: the member inflates ")
    assert f"the limit of {reqif_archive.MAX_REQIFZ_RATIO} (MAX_REQIFZ_RATIO" in msg
    assert peak < 2 * 1024 * 1024                # nothing near the 8 MiB was held


def test_a_member_larger_than_the_document_limit_is_refused_by_its_header(tmp_path, monkeypatch):
    monkeypatch.setattr(reqif_archive, "MAX_REQIF_DOCUMENT_BYTES", 50_000)
    big = _zip(tmp_path / "big.reqifz", {"a.reqif": POLARION.encode() * 5})
    msg = _errors(big)
    assert msg.startswith(f"{big}!a.reqif: error: the member (by its zip header) is ")
    assert "more than the limit of 48.8 KiB (MAX_REQIF_DOCUMENT_BYTES = 50000 bytes)" in msg


def _lie_about_size(path: Path, claimed: int) -> None:
    """Rewrite the uncompressed size of the archive's only member in both its local header
    and its central-directory entry."""
    raw = bytearray(path.read_bytes())
    local = raw.index(b"PK\x03\x04")
    raw[local + 22:local + 26] = struct.pack("<I", claimed)
    central = raw.index(b"PK\x01\x02")
    raw[central + 24:central + 28] = struct.pack("<I", claimed)
    path.write_bytes(bytes(raw))


def test_a_header_that_lies_about_the_size_stops_the_read_located(tmp_path, capsys):
    liar = _zip(tmp_path / "liar.reqifz", {"a.reqif": b"<REQ-IF>" + b" " * (4 * 1024 * 1024)})
    _lie_about_size(liar, 1000)
    with zipfile.ZipFile(liar) as zf:
        assert zf.getinfo("a.reqif").file_size == 1000     # the header now says 1000 bytes
    tracemalloc.start()
    rc, err = _cli(tmp_path, liar, capsys)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert rc == 2 and f"{liar}: error: broken .reqifz archive: Bad CRC-32" in err
    assert peak < 3 * 1024 * 1024                        # the read stopped at the claimed size


def test_the_streaming_read_stops_at_the_limit_whatever_the_header_says(tmp_path, monkeypatch):
    data = POLARION.encode() * 10                         # ~130 kB, deflates ~20 times
    arch = _zip(tmp_path / "x.reqifz", {"a.reqif": data})
    monkeypatch.setattr(reqif_archive, "MAX_REQIF_DOCUMENT_BYTES", 64 * 1024)
    monkeypatch.setattr(reqif_archive, "_CHUNK", 16 * 1024)
    monkeypatch.setattr(reqif_archive, "_check_member_header", lambda label, info: None)
    with pytest.raises(SpecError) as exc:                 # as if the header had said less
        read_reqif(arch)
    msg = exc.value.issues[0].format()
    assert msg.startswith(f"{arch}!a.reqif: error: the member (its header says ")
    assert "inflated so far) is 80 KiB (81920 bytes), more than the limit of 64 KiB" in msg


def test_many_members_are_refused_from_the_directory(tmp_path, capsys):
    many = _zip(tmp_path / "many.reqifz", {f"d{i:04d}.reqif": POLARION.encode()
                                           for i in range(reqif_archive.MAX_REQIFZ_DOCUMENTS + 1)})
    rc, err = _cli(tmp_path, many, capsys)
    assert rc == 2
    assert (f"{many}: error: the archive holds {reqif_archive.MAX_REQIFZ_DOCUMENTS + 1} .reqif "
            f"documents, more than the limit of {reqif_archive.MAX_REQIFZ_DOCUMENTS} "
            "(MAX_REQIFZ_DOCUMENTS)") in err


def test_the_total_of_the_members_is_bounded(tmp_path, monkeypatch):
    monkeypatch.setattr(reqif_archive, "MAX_REQIFZ_TOTAL_BYTES", 30_000)
    arch = _zip(tmp_path / "t.reqifz", {f"d{i}.reqif": POLARION.encode() for i in range(3)})
    msg = _errors(arch)
    assert msg.startswith(f"{arch}: error: the total of its 3 .reqif documents is ")
    assert "(MAX_REQIFZ_TOTAL_BYTES = 30000 bytes)" in msg


def test_a_plain_file_over_the_document_limit_is_refused_unread(tmp_path, monkeypatch):
    monkeypatch.setattr(reqif_archive, "MAX_REQIF_DOCUMENT_BYTES", 10_000)
    path = tmp_path / "in.reqif"
    path.write_text(POLARION, encoding="utf-8")
    assert _errors(path).startswith(f"{path}: error: the document is 12.") \
        and "(MAX_REQIF_DOCUMENT_BYTES = 10000 bytes)" in _errors(path)


def test_an_archive_within_the_bounds_still_reads(tmp_path):
    arch = _zip(tmp_path / "ok.reqifz", {"a.reqif": POLARION.encode(), "img/x.png": b"\x89PNG"})
    assert [d.label for d in read_reqif(arch)] == [f"{arch}!a.reqif"]


# -- values -----------------------------------------------------------------------------------
def _with_paragraph(tmp_path: Path, chars: int) -> Path:
    path = tmp_path / "in.reqif"
    path.write_text(POLARION.replace(SENTENCE, SENTENCE + " " + "x" * chars, 1),
                    encoding="utf-8")
    return path


def test_an_attribute_longer_than_a_spec_string_is_refused_naming_the_requirement(
        tmp_path, capsys):
    path = _with_paragraph(tmp_path, MAX_STRING_CHARS + 100)
    rc, err = _cli(tmp_path, path, capsys)
    line = POLARION[:POLARION.index("<ATTRIBUTE-VALUE-XHTML><DEFINITION>")].count("\n") + 1
    assert rc == 2
    head = f"{path}:{line}:13: error: requirement GBT-100: attribute 'description' is "
    assert head in err
    chars = int(err.split(head)[1].split()[0])
    assert MAX_STRING_CHARS + 100 < chars < MAX_STRING_CHARS + 300     # the text's length
    assert (f"characters long, more than the limit of {MAX_STRING_CHARS} per value "
            "(MAX_STRING_CHARS") in err
    ok = _with_paragraph(tmp_path, MAX_STRING_CHARS - 200)      # just under: imported
    result = import_documents(read_reqif(ok), load_mapping("polarion"))
    assert len(result.requirements[0].data["statement"]) <= MAX_STRING_CHARS


def test_a_huge_xhtml_value_is_refused_without_rendering_it(tmp_path, monkeypatch):
    monkeypatch.setattr(reqif_values_in, "MAX_XHTML_SOURCE_CHARS", MAX_STRING_CHARS * 2)

    def never(node):
        raise AssertionError("an over-long XHTML value was rendered")

    path = _with_paragraph(tmp_path, MAX_STRING_CHARS * 3)
    monkeypatch.setattr(reqif_values_in, "xhtml_to_text", never)
    msg = _errors(path)
    assert "requirement GBT-100: attribute 'description' is " in msg


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet=" \t\r\nab\u00a0", max_size=40))
def test_the_white_space_collapse_equals_the_one_substitution_per_run(text):
    assert xhtml._WS_RUN.sub(" ", text) == xhtml._WS.sub(" ", text)


# -- XML: namespace, entities, XInclude -------------------------------------------------------
def _file(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "in.reqif"
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize("replacement, found", [
    ("", "no namespace"), ('xmlns="http://example.com/reqif" ', "namespace 'http://example.com/reqif'")])
def test_a_wrong_namespace_warns_naming_both_and_strict_refuses(tmp_path, capsys,
                                                                 replacement, found):
    path = _file(tmp_path, POLARION.replace(NS, replacement))
    line = POLARION[:POLARION.index("<REQ-IF ")].count("\n") + 1
    expected = (f"{path}:{line}:1: warning: the root <REQ-IF> is in {found}; ReqIF's is "
                "'http://www.omg.org/spec/ReqIF/20110401/reqif.xsd'")
    rc, err = _cli(tmp_path, path, capsys, "--dry-run")
    assert rc == 0 and expected in err
    rc, err = _cli(tmp_path, path, capsys, "--strict")
    assert rc == 2 and expected.replace("warning", "error") in err


def test_a_wrong_namespace_without_reqif_structure_is_an_error(tmp_path):
    path = _file(tmp_path, '<?xml version="1.0"?>\n<REQ-IF xmlns="urn:x"><A/></REQ-IF>\n')
    assert _errors(path) == (f"{path}:2:1: error: the root <REQ-IF> is in namespace 'urn:x'; "
                             "ReqIF's is 'http://www.omg.org/spec/ReqIF/20110401/reqif.xsd', "
                             "and it has no <THE-HEADER> and <CORE-CONTENT>: not a ReqIF "
                             "document")


def test_an_external_entity_is_a_located_error_and_is_never_resolved(tmp_path, capsys):
    secret = tmp_path / "secret.txt"
    secret.write_text("TOP-SECRET-CONTENT-1234")
    text = POLARION.replace('<?xml version="1.0" encoding="UTF-8"?>',
                            '<?xml version="1.0" encoding="UTF-8"?>\n<!DOCTYPE REQ-IF [\n'
                            f'  <!ENTITY xxe SYSTEM "file://{secret}">\n]>', 1)
    text = text.replace(SENTENCE, SENTENCE + " &xxe;", 1)
    path = _file(tmp_path, text)
    rc, err = _cli(tmp_path, path, capsys)
    assert rc == 2
    assert (f"{path}:3:3: error: the DOCTYPE declares the entity 'xxe', an external entity "
            f"(SYSTEM 'file://{secret}')") in err
    ref_line = text[:text.index("&xxe;")].count("\n") + 1
    assert f"{path}:{ref_line}:" in err and "entity reference &xxe; in <span>" in err
    assert "TOP-SECRET" not in err and "TypeError" not in err and "cython" not in err


def test_an_internal_entity_is_refused_too(tmp_path):
    text = POLARION.replace('<?xml version="1.0" encoding="UTF-8"?>',
                            '<?xml version="1.0" encoding="UTF-8"?>\n'
                            '<!DOCTYPE REQ-IF [<!ENTITY fgs "Fine Guidance">]>', 1)
    path = _file(tmp_path, text.replace(SENTENCE, SENTENCE + " &fgs;", 1))
    msg = _errors(path)
    assert f"{path}:2:19: error: the DOCTYPE declares the entity 'fgs', an internal entity" in msg


def test_an_xinclude_is_warned_located_and_never_fetched(tmp_path, capsys):
    secret = tmp_path / "secret.txt"
    secret.write_text("TOP-SECRET-CONTENT-1234")
    inc = (f'<xi:include xmlns:xi="http://www.w3.org/2001/XInclude" href="{secret}" '
           'parse="text"><xi:fallback>FALLBACK-TEXT</xi:fallback></xi:include>')
    path = _file(tmp_path, POLARION.replace(SENTENCE, SENTENCE + inc, 1))
    line = POLARION[:POLARION.index(SENTENCE)].count("\n") + 1
    result = import_documents(read_reqif(path), load_mapping("polarion"))
    warnings = [w.format() for w in result.warnings]
    assert any(w.startswith(f"{path}:{line}:") and f"XInclude <include href='{secret}'> is not "
               "processed" in w for w in warnings)
    statement = result.requirements[0].data["statement"]
    assert "TOP-SECRET" not in statement and "FALLBACK" not in statement
    assert statement.startswith("The OTA shall deliver")
    rc, err = _cli(tmp_path, path, capsys, "--strict")
    assert rc == 2 and "error: XInclude <include" in err
