"""Reading a ``results.json`` from disk: the one loader every reader uses.

::

    doc = load_results("reports/results.json")        # -> ResultsDocument, or SpecError
    notes: list[str] = []
    doc = load_results(path, notes=notes)              # notes: "older results.json" lines
    doc = parse_results(data, "results.json")          # the same from bytes

A document that is not a well-formed results document is a located :class:`SpecError`
(the CLI exits 2): the file and the broken field's path, e.g.
``results.json: error: cases[3].id: Input should be a valid string, got null``. What is
checked, in order:

* the size, before anything is read: at most :data:`~fgs_verify.spec.limits.MAX_RESULTS_BYTES`;
* UTF-8 (the first bad byte's line and column);
* JSON syntax and nesting: the parser (pydantic's) refuses nesting deeper than 200 levels
  as invalid JSON, so a hostile document never reaches a Python recursion limit;
* ``"schema": "fgs-verify/results"`` and a ``schema_version`` this code reads (1, 2 or 3);
* the typed model :class:`~.document.ResultsDocument`, in strict mode: a string is never
  taken for a number (``"big"`` or ``"1.5"`` for a margin), a float never for an integer,
  numbers must be finite, closed objects take no unknown field, enumerations (verdicts,
  statuses) take only their values, digests only ``sha256:<hex>``;
* requirement, case, scenario and objective ids unique.

Older schemas are upgraded on read and the caller is told once through ``notes``: schema 1
(fgs-verify before the one-digest-format change; :func:`upgrade_v1`: the bare hex file
digests gain ``sha256:``) and schema 2 (:func:`upgrade_v2`: the PSD cross-check spectra
move to the shared ``spectra``, the inputs' long texts are recorded by digest).
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from ..campaign.fingerprint import as_digest
from ..errors import NO_PLACE, Issue, SpecError
from ..spec.limits import MAX_RESULTS_BYTES, size_text
from .document import SCHEMA, SCHEMA_VERSION, ResultsDocument

#: Schema versions this code reads (older ones are upgraded to :data:`SCHEMA_VERSION`).
READABLE_VERSIONS = (1, 2, SCHEMA_VERSION)
#: What each upgrade does, for the note.
_UPGRADED = {1: "bare hex digests read as sha256:<hex>; spectra and input texts shared",
             2: "spectra and input texts shared"}
#: How many field errors one message lists before "and N more".
SHOWN_ERRORS = 5


def load_results(path: str | Path, notes: list[str] | None = None) -> ResultsDocument:
    """The validated results document in ``path`` (module docstring). ``notes``, when given,
    receives one line when an older schema was read and upgraded."""
    return parse_results(read_bounded(path), str(path), notes)


def read_bounded(path: str | Path) -> bytes:
    """The bytes of a results file, refused (located :class:`SpecError`) when it is missing,
    not a file or larger than :data:`~fgs_verify.spec.limits.MAX_RESULTS_BYTES`."""
    p = Path(path)
    where = str(p)
    try:
        size = p.stat().st_size
    except FileNotFoundError:
        raise SpecError(Issue(where, *NO_PLACE, "file not found")) from None
    except OSError as exc:
        raise SpecError(Issue(where, *NO_PLACE, f"cannot read file: {exc}")) from None
    if not p.is_file():
        raise SpecError(Issue(where, *NO_PLACE, "not a file (a results.json of "
                                                "'fgs-verify run' is expected)"))
    if size > MAX_RESULTS_BYTES:
        raise SpecError(Issue(where, *NO_PLACE, _too_big(size)))
    try:
        with open(p, "rb") as fh:
            data = fh.read(MAX_RESULTS_BYTES + 1)   # bounded even if the file grows meanwhile
    except OSError as exc:
        raise SpecError(Issue(where, *NO_PLACE, f"cannot read file: {exc}")) from None
    if len(data) > MAX_RESULTS_BYTES:
        raise SpecError(Issue(where, *NO_PLACE, _too_big(len(data))))
    return data


def _too_big(size: int) -> str:
    return (f"{size_text(size)}: larger than the {size_text(MAX_RESULTS_BYTES)} a results.json "
            "may have (spec/limits.py MAX_RESULTS_BYTES); not read")


def parse_results(data: bytes, where: str, notes: list[str] | None = None) -> ResultsDocument:
    """:func:`load_results` of bytes already read; ``where`` names them in messages."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line, col = _place(data, exc.start)
        raise SpecError(Issue(where, line, col, f"not UTF-8 text (byte 0x{data[exc.start]:02x}"
                                                f"); a results.json is UTF-8 JSON")) from None
    try:
        doc = ResultsDocument.model_validate_json(text, strict=True)
    except ValidationError as exc:
        doc = _other_version(text, where, exc, notes)
    _check_ids(doc, where)
    return doc


def _place(data: bytes, offset: int) -> tuple[int, int]:
    """1-based line and column of a byte offset."""
    line = data.count(b"\n", 0, offset) + 1
    return line, offset - (data.rfind(b"\n", 0, offset) + 1) + 1


def _other_version(text: str, where: str, exc: ValidationError,
                   notes: list[str] | None) -> ResultsDocument:
    """A document that is not valid schema 2: invalid JSON, not a results document, an
    older schema (upgraded), or a schema-2 document with broken fields (SpecError)."""
    first = exc.errors()[0]
    if first["type"] == "json_invalid":
        raise SpecError(_json_issue(where, first["ctx"]["error"])) from None
    head = _head(text)
    if head is None:
        raise SpecError(Issue(where, *NO_PLACE, f"not an fgs-verify results document "
                                                f"(expected \"schema\": \"{SCHEMA}\"; "
                                                "write one with 'fgs-verify run')")) from None
    version = head.get("schema_version", SCHEMA_VERSION)   # missing: the model says so
    if type(version) is not int or version not in READABLE_VERSIONS:
        raise SpecError(Issue(where, *NO_PLACE, f"schema_version {json.dumps(version)} is not "
                                                f"one this fgs-verify reads "
                                                f"({', '.join(map(str, READABLE_VERSIONS))}); "
                                                "written by another version?")) from None
    if version == SCHEMA_VERSION:
        raise SpecError(_field_issues(where, exc)) from None
    import pydantic_core

    raw = pydantic_core.from_json(text)
    upgraded = upgrade_v2(upgrade_v1(raw) if version == 1 else raw)
    try:
        doc = ResultsDocument.model_validate(upgraded, strict=True)
    except ValidationError as exc1:
        raise SpecError(_field_issues(where, exc1, older=True)) from None
    if notes is not None:
        notes.append(f"{where}: an older results.json (schema {version}) was read as schema "
                     f"{SCHEMA_VERSION} ({_UPGRADED[version]})")
    return doc


def _head(text: str) -> dict | None:
    """The top-level object when it names the results schema, else None (the text is
    valid JSON here: the model's parser read it)."""
    import pydantic_core

    obj = pydantic_core.from_json(text)
    return obj if isinstance(obj, dict) and obj.get("schema") == SCHEMA else None


_AT = re.compile(r"^(?P<msg>.*?) at line (?P<line>\d+) column (?P<col>\d+)$")


def _json_issue(where: str, error: str) -> Issue:
    m = _AT.match(error)
    if m is None:
        return Issue(where, *NO_PLACE, f"invalid JSON: {error}")
    msg = m["msg"]
    if msg == "recursion limit exceeded":
        msg = "nested more than 200 levels deep (recursion limit exceeded)"
    return Issue(where, int(m["line"]), int(m["col"]), f"invalid JSON: {msg}")


def field_path(loc: tuple) -> str:
    """``("cases", 3, "id")`` -> ``cases[3].id``; keys that are not names are quoted
    (``provenance.files["models/x.yaml"]``)."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", str(part)):
            out += f".{part}" if out else str(part)
        else:
            out += f"[{json.dumps(str(part), ensure_ascii=False)}]"
    return out or "(document)"


def _shown(value: Any) -> str:
    """A short JSON-like rendering of a rejected value."""
    if isinstance(value, dict):
        return "an object"
    if isinstance(value, list):
        return "an array"
    text = json.dumps(value, ensure_ascii=False, allow_nan=True)
    return text if len(text) <= 40 else text[:37] + "..."


_OBJECT = re.compile(r"Input should be a valid dictionary or instance of \w+")


def _field_issues(where: str, exc: ValidationError, older: bool = False) -> list[Issue]:
    """One issue per field error (the first :data:`SHOWN_ERRORS`), each naming the field's
    path and what it should be; an older document says so."""
    errors = exc.errors()
    issues = []
    for e in errors[:SHOWN_ERRORS]:
        got = "" if e["type"] == "missing" else f", got {_shown(e.get('input'))}"
        msg = _OBJECT.sub("Input should be an object", e["msg"])
        issues.append(Issue(where, *NO_PLACE, f"{field_path(e['loc'])}: {msg}{got}"))
    if len(errors) > SHOWN_ERRORS:
        issues.append(Issue(where, *NO_PLACE, f"... and {len(errors) - SHOWN_ERRORS} more "
                                              "field errors"))
    if older:   # the first line says which schema was read
        first = issues[0]
        issues[0] = Issue(where, *NO_PLACE, f"{first.message} (a schema-1 results.json, "
                                            "from an older fgs-verify: run it again)")
    return issues


def _check_ids(doc: ResultsDocument, where: str) -> None:
    """Unique ids per section (readers look records up by id)."""
    for name in ("objectives", "requirements", "cases", "scenarios"):
        seen: dict[str, int] = {}
        for i, rec in enumerate(getattr(doc, name)):
            if rec.id in seen:
                raise SpecError(Issue(where, *NO_PLACE, f"{name}[{i}].id: duplicate id "
                                                        f"{json.dumps(rec.id)} (also "
                                                        f"{name}[{seen[rec.id]}])"))
            seen[rec.id] = i


def _prefixed(record: Any, key: str) -> None:
    if isinstance(record, dict) and isinstance(record.get(key), str):
        record[key] = as_digest(record[key])


def upgrade_v1(doc: Any) -> Any:
    """A schema-1 document as schema 2 (then :func:`upgrade_v2`), in place: the bare hex
    file digests (``provenance.files``, ``requirements[].sha256``, ``cases[].sha256`` and
    ``model_sha256``, a model input's ``identification_data``) gain ``sha256:``; a document
    that recorded no ``inputs`` (before fgs-verify compared contents) gets an empty one.
    Nodes of the wrong shape are left for the model to name."""
    if not isinstance(doc, dict):
        return doc
    doc["schema_version"] = 2
    prov = doc.get("provenance")
    files = prov.get("files") if isinstance(prov, dict) else None
    if isinstance(files, dict):
        for k, v in files.items():
            if isinstance(v, str):
                files[k] = as_digest(v)
    for name, keys in (("requirements", ("sha256",)), ("cases", ("sha256", "model_sha256"))):
        for rec in doc.get(name) if isinstance(doc.get(name), list) else []:
            for key in keys:
                _prefixed(rec, key)
    doc.setdefault("inputs", {})
    inputs = doc["inputs"]
    for entry in inputs.values() if isinstance(inputs, dict) else []:
        content = entry.get("content") if isinstance(entry, dict) else None
        ident = content.get("identification_data") if isinstance(content, dict) else None
        if isinstance(ident, dict):
            for k, v in ident.items():
                if isinstance(v, str):
                    ident[k] = as_digest(v)
    return doc


def upgrade_v2(doc: Any) -> Any:
    """A schema-2 document as schema 3, in place: the cross-checks' inline spectra move to
    the shared ``spectra`` (:func:`~.spectra.share_spectra`) and the inputs' contents are
    :func:`~.inputs.condensed` (what a schema-3 run records). Nodes of the wrong shape are
    left for the model to name."""
    from .inputs import condensed
    from .spectra import share_spectra

    if not isinstance(doc, dict):
        return doc
    doc["schema_version"] = SCHEMA_VERSION
    cases = doc.get("cases")
    if isinstance(cases, list) and all(isinstance(c, dict) for c in cases):
        cross = [c for c in cases if isinstance(c.get("cross_check"), list)
                 and all(isinstance(e, dict) for e in c["cross_check"])]
        doc["spectra"] = [*(doc.get("spectra") or []), *share_spectra(cross)]
    inputs = doc.get("inputs")
    for entry in inputs.values() if isinstance(inputs, dict) else []:
        if isinstance(entry, dict) and "content" in entry:
            entry["content"] = condensed(entry["content"])
    return doc


__all__ = ["READABLE_VERSIONS", "field_path", "load_results", "parse_results", "read_bounded",
           "upgrade_v1", "upgrade_v2"]
