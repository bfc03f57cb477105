"""A project's input files, walked once: their digests and validated contents, and the
field-level changes between two contents.

::

    files = input_files(project)          # [InputFile(path, kind, sha256, content, digest)]
    provenance_files(files)               # {path: sha256:<hex> of the bytes} (provenance.files)
    inputs_record(files)                  # {path: {"kind", "digest", "content"}} (inputs;
                                          #  long texts by digest, condensed())
    field_changes(old, new)               # ["sensors.gyro.arw_deg_per_sqrt_h", ...]

Two inputs are "the same" when their *validated* content is equal: a YAML comment, key
order, quoting or ``1`` vs ``1.0`` never changes a content digest (``sha256:`` of the
canonical JSON, :func:`fgs_verify.campaign.fingerprint.digest`). The bytes' digest
(``provenance.files``, what ``report`` checks for staleness; also ``sha256:<hex>``, made by
:func:`~fgs_verify.campaign.fingerprint.file_digest`) is the loader's, computed once when
the file was read; replayed telemetry is a data file, compared by its bytes alone.

The project is anything with the :class:`ProjectFiles` attributes (verify's ``Project``),
so this room does not import :mod:`fgs_verify.verify`, which sits above it.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Protocol

from ..campaign.fingerprint import digest, file_digest, model_content


class ProjectFiles(Protocol):
    """What :func:`input_files` reads of a loaded project (``verify.project.Project``)."""

    root: Path
    requirements: dict
    objectives: dict
    cases: dict
    models: dict
    model_hashes: dict


@dataclass(frozen=True)
class InputFile:
    """One input file: project-relative ``path``, ``kind`` (requirement | objectives | case |
    model | telemetry), the bytes' digest ``sha256`` (``sha256:<hex>``), the validated
    ``content`` (None for telemetry) and its ``digest`` (``sha256:`` of the canonical
    content; of the bytes for telemetry)."""

    path: str
    kind: str
    sha256: str
    content: Any
    digest: str


@lru_cache(maxsize=4096)
def _resolved(path: str) -> Path:
    return Path(path).resolve()


def relative_path(path: str | Path, root: str | Path) -> str:
    """``path`` relative to ``root`` when inside it (posix separators), else as given."""
    p, r = _resolved(str(path)), _resolved(str(root))
    try:
        return p.relative_to(r).as_posix()
    except ValueError:
        return Path(path).as_posix()


def _file(path: str, kind: str, sha256: str, content: Any) -> InputFile:
    return InputFile(path, kind, sha256, content, digest(content))


def input_files(project: ProjectFiles) -> list[InputFile]:
    """Every requirement, objectives, case and model file of ``project`` and the telemetry
    its cases replay, sorted by path (one entry per file)."""
    root = project.root
    out: dict[str, InputFile] = {}
    for r in project.requirements.values():
        rel = relative_path(r.path, root)
        out[rel] = _file(rel, "requirement", r.sha256, r.spec.model_dump(mode="json"))
    by_file: dict[str, tuple[str, dict]] = {}
    for o in project.objectives.values():
        rel = relative_path(o.document.path, root)
        by_file.setdefault(rel, (o.sha256, {}))[1][o.id] = {
            "title": o.title, "statement": o.statement, "parents": list(o.parents)}
    for rel, (sha, objectives) in by_file.items():
        out[rel] = _file(rel, "objectives", sha, {"objectives": objectives})
    for c in project.cases.values():
        rel = relative_path(c.path, root)
        out[rel] = _file(rel, "case", c.sha256, c.spec.model_dump(mode="json"))
    for path, model in project.models.items():
        rel = relative_path(path, root)
        content = model_content(model)
        ident = identification_data(path, getattr(model, "spec", model))
        if ident:   # the identified parameters' source files, re-hashed: status sees changes
            content = {**content, "identification_data": ident}
        out[rel] = _file(rel, "model", project.model_hashes[path], content)
    for c in project.cases.values():
        tele = getattr(c, "disturbance_path", None)   # resolved by the loader
        if tele is not None and Path(tele).is_file():
            rel = relative_path(tele, root)
            sha = file_digest(tele)
            out[rel] = InputFile(rel, "telemetry", sha, None, sha)
    return [out[k] for k in sorted(out)]


def identification_data(model_path: str | Path, spec) -> dict[str, str]:
    """``{recorded source path: current file digest | "missing"}`` of the files the model's
    identified parameters came from (issue 21; relative paths from the model file; empty:
    nothing identified). Added to the model's input record, so that a changed or removed
    source file makes the verdicts resting on that model stale."""
    from ..spec.pedigree import identified_sources

    out = {}
    base = Path(model_path).parent
    for s in identified_sources(spec):
        p = Path(s["file"])
        p = p if p.is_absolute() else base / p
        out[s["file"]] = file_digest(p) if p.is_file() else "missing"
    return out


def provenance_files(files: Iterable[InputFile]) -> dict[str, str]:
    """``{path: sha256:<hex> of the bytes}`` (``provenance.files``; ``report`` and
    :func:`~.provenance.stale_files` compare it with the files on disk)."""
    return {f.path: f.sha256 for f in files}


#: Texts longer than this (characters) are recorded by digest in ``inputs[].content``.
LONG_TEXT_CHARS = 32


def condensed(content: Any) -> Any:
    """``content`` with every string longer than :data:`LONG_TEXT_CHARS` replaced by
    ``<text HEX16>`` (16 hex digits of the UTF-8 bytes' sha256; 23 characters). ``status``
    and ``diff`` only name the field that changed, never its old text, so the record keeps
    what tells a change (ids, numbers, short values verbatim; a changed text changes its
    digest) at a fraction of the size: the texts themselves are in ``requirements[]`` and
    ``cases[]``. Idempotent (a condensed text is short), so an older document's full
    contents condense to the same record."""
    import hashlib

    if isinstance(content, str):
        if len(content) <= LONG_TEXT_CHARS:
            return content
        return f"<text {hashlib.sha256(content.encode('utf-8')).hexdigest()[:16]}>"
    if isinstance(content, dict):
        return {k: condensed(v) for k, v in content.items()}
    if isinstance(content, list):
        return [condensed(v) for v in content]
    return content


def inputs_record(files: Iterable[InputFile]) -> dict[str, dict]:
    """``{path: {"kind", "digest", "content"}}`` (the results' ``inputs``; ``status`` and
    ``diff`` compare it field by field): ``digest`` of the whole validated content,
    ``content`` :func:`condensed`."""
    return {f.path: {"kind": f.kind, "digest": f.digest, "content": condensed(f.content)}
            for f in files}


def project_inputs(project: ProjectFiles) -> dict[str, dict]:
    """:func:`inputs_record` of :func:`input_files` (what ``status`` compares a results
    document with)."""
    return inputs_record(input_files(project))


# --- field-level differences -------------------------------------------------------------

def _keyed(items: list) -> dict | None:
    """A list of dicts with unique ``id`` values as ``{id: item}`` (criteria), else None."""
    if not items or not all(isinstance(i, dict) and isinstance(i.get("id"), str)
                            for i in items):
        return None
    ids = [i["id"] for i in items]
    return dict(zip(ids, items, strict=True)) if len(set(ids)) == len(ids) else None


def field_changes(old: Any, new: Any, prefix: str | None = None) -> list[str]:
    """Dotted paths (``criteria.rms.threshold``, ``sensors.gyro.arw_deg_per_sqrt_h``) where
    ``new`` differs from ``old``; lists of items with ids are compared by id, other lists of
    equal length by index, else as a whole. ``[]`` when equal."""
    if old == new:
        return []
    if isinstance(old, dict) and isinstance(new, dict):
        out = []
        for k in sorted(set(old) | set(new), key=str):
            path = f"{prefix}.{k}" if prefix is not None else str(k)
            if k not in old:
                out.append(f"{path} added")
            elif k not in new:
                out.append(f"{path} removed")
            else:
                out.extend(field_changes(old[k], new[k], path))
        return out
    if isinstance(old, list) and isinstance(new, list):
        ko, kn = _keyed(old), _keyed(new)
        if ko is not None and kn is not None:
            return field_changes(ko, kn, prefix)
        if len(old) == len(new):
            out = []
            for i, (a, b) in enumerate(zip(old, new, strict=True)):
                out.extend(field_changes(a, b, f"{prefix}.{i}" if prefix is not None
                                         else str(i)))
            return out
    return [prefix if prefix is not None else "(content)"]


def top_field(change: str) -> str:
    """The first component of a :func:`field_changes` path (``criteria``, ``sensors``)."""
    return change.split(" ", 1)[0].split(".", 1)[0]
