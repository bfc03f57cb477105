"""Canonical content and digests: what a result depends on, independent of file bytes.

Two inputs are "the same" when their *validated* content is equal: a YAML comment, key
order, quoting or ``1`` vs ``1.0`` never changes a digest. Everything is hashed as
canonical JSON (:func:`canonical_json`: sorted keys, no whitespace, floats by ``repr``, which
round-trips exactly) with SHA-256, written ``sha256:<hex>``.

* :func:`model_content` — a model's validated spec (``ModelSpec.model_dump(mode="json")``);
* :func:`project_inputs` — every input file of a loaded project as
  ``{path: {"kind", "digest", "content"}}`` (``results.json`` records it, ``status`` and
  ``diff`` compare it field by field);
* :func:`code_identity` — the simulation code (package version + a digest of the source
  files a simulation depends on) and the numeric environment (python, numpy, scipy, numba,
  llvmlite, CPU target); a run record is only valid for the identity it was made with;
* :func:`field_changes` — the dotted paths where two contents differ
  (``sensors.gyro.arw_deg_per_sqrt_h``).

The project is read duck-typed (``requirements``, ``objectives``, ``cases``, ``models``,
``root``), so this package does not import :mod:`fgs_verify.verify`.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import platform
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

#: Top-level model fields that cannot change a simulation or a verdict (free text).
MODEL_INFORMATIVE = frozenset({"description", "pedigree"})

#: Source folders / files of ``fgs_verify`` that cannot change a run's record (CLI, reports,
#: verdict logic, interchange, trades, the campaign machinery itself). Everything else —
#: including any package added later — counts, so a new dependency of the simulation can
#: never be forgotten (at worst a harmless re-simulation).
_NOT_SIMULATION = frozenset({"commands", "report", "verify", "campaign", "interchange",
                             "trade", "templates", "cli.py", "__main__.py",
                             "model_summary.py", "model_assumptions.py"})
#: ... except these, which shape what a record holds.
_ALSO_SIMULATION = frozenset({"verify/evidence.py", "campaign/tasks.py", "campaign/record.py"})

#: Environment variables that change numba's generated code.
_NUMBA_ENV = ("NUMBA_CPU_NAME", "NUMBA_CPU_FEATURES", "NUMBA_OPT", "NUMBA_FASTMATH",
              "NUMBA_BOUNDSCHECK", "NUMBA_DISABLE_JIT")


def canonical_json(value: Any) -> bytes:
    """UTF-8 canonical JSON: sorted keys, ``(",", ":")`` separators, floats by ``repr``."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=False,
                      allow_nan=True).encode("utf-8")


def digest(value: Any) -> str:
    """``sha256:<hex>`` of the canonical JSON of ``value``."""
    return "sha256:" + hashlib.sha256(canonical_json(value)).hexdigest()


def file_digest(path: str | Path) -> str:
    """``sha256:<hex>`` of a file's bytes (data files such as telemetry)."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return "sha256:" + h.hexdigest()


def model_content(model: Any) -> dict:
    """The validated content of a ``LoadedModel`` / ``ModelSpec`` (JSON types)."""
    spec = getattr(model, "spec", model)
    return spec.model_dump(mode="json")


def model_simulation_content(model: Any) -> dict:
    """:func:`model_content` without the free-text fields (:data:`MODEL_INFORMATIVE`)."""
    return {k: v for k, v in model_content(model).items() if k not in MODEL_INFORMATIVE}


# --- code and environment ----------------------------------------------------------------

def _package_dir() -> Path:
    import fgs_verify

    return Path(fgs_verify.__file__).resolve().parent


def _simulation_sources(root: Path) -> Iterator[Path]:
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root).as_posix()
        if rel in _ALSO_SIMULATION or rel.split("/", 1)[0] not in _NOT_SIMULATION:
            yield path


@functools.lru_cache(maxsize=1)
def source_digest() -> str:
    """``sha256:`` over (relative path, bytes) of every source file a simulation depends
    on (computed once per process; a few ms)."""
    root = _package_dir()
    h = hashlib.sha256()
    for path in _simulation_sources(root):
        h.update(path.relative_to(root).as_posix().encode() + b"\0")
        h.update(hashlib.sha256(path.read_bytes()).digest())
    return "sha256:" + h.hexdigest()


def _version(dist: str) -> str | None:
    from importlib import metadata

    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return None


@functools.lru_cache(maxsize=1)
def environment() -> dict:
    """The numeric environment a run's bits depend on (versions, machine, CPU target)."""
    try:
        import llvmlite.binding as llvm

        cpu = llvm.get_host_cpu_name()
    except Exception:  # no llvmlite: no numba either; the versions say so
        cpu = None
    return {"python": platform.python_version(), "implementation": platform.python_implementation(),
            "machine": platform.machine(), "cpu": cpu,
            **{name: _version(name) for name in ("numpy", "scipy", "numba", "llvmlite")},
            "numba_env": {k: os.environ[k] for k in _NUMBA_ENV if k in os.environ}}


def code_identity() -> dict:
    """``{"version", "source_digest", "environment"}`` of this process."""
    from .. import __version__

    return {"version": __version__, "source_digest": source_digest(),
            "environment": environment()}


def _short(value: Any) -> str:
    text = str(value)
    return text[7:19] if text.startswith("sha256:") else text


def identity_mismatch(a: Mapping, b: Mapping) -> str:
    """The first difference between two :func:`code_identity` records as text, e.g.
    ``simulation source 1a2b3c4d5e6f -> 9f8e7d6c5b4a`` or ``numpy 2.4.6 -> 2.5.0``
    ('' when they are equal)."""
    names = {"version": "fgs-verify", "source_digest": "simulation source"}
    for k in ("version", "source_digest"):
        if a.get(k) != b.get(k):
            return f"{names[k]} {_short(a.get(k))} -> {_short(b.get(k))}"
    ea, eb = a.get("environment", {}), b.get("environment", {})
    for k in sorted(set(ea) | set(eb)):
        if ea.get(k) != eb.get(k):
            return f"{k} {ea.get(k)} -> {eb.get(k)}"
    return ""


# --- project inputs ----------------------------------------------------------------------

def relative_path(path: str | Path, root: str | Path) -> str:
    """``path`` relative to ``root`` when inside it (posix separators), else as given."""
    p, r = Path(path).resolve(), Path(root).resolve()
    try:
        return p.relative_to(r).as_posix()
    except ValueError:
        return Path(path).as_posix()


def _entry(kind: str, content: Any) -> dict:
    return {"kind": kind, "digest": digest(content), "content": content}


def project_inputs(project: Any) -> dict[str, dict]:
    """``{path: {"kind", "digest", "content"}}`` for the project's requirement, objective,
    case and model files (validated canonical content) and replayed telemetry (``content``
    None: a data file, compared by digest). Paths are project-relative, sorted."""
    root = project.root
    out: dict[str, dict] = {}
    for r in project.requirements.values():
        out[relative_path(r.path, root)] = _entry("requirement", r.spec.model_dump(mode="json"))
    by_file: dict[str, dict] = {}
    for o in project.objectives.values():
        by_file.setdefault(relative_path(o.document.path, root), {})[o.id] = {
            "title": o.title, "statement": o.statement, "parents": list(o.parents)}
    for rel, objectives in by_file.items():
        out[rel] = _entry("objectives", {"objectives": objectives})
    for c in project.cases.values():
        out[relative_path(c.path, root)] = _entry("case", c.spec.model_dump(mode="json"))
        tele = getattr(c, "disturbance_path", None)   # resolved by the loader
        if tele is not None and Path(tele).is_file():
            out[relative_path(tele, root)] = {"kind": "telemetry", "digest": file_digest(tele),
                                     "content": None}
    from ..credibility.sources import identification_data   # issue 21 hook
    for path, model in project.models.items():
        content = model_content(model)
        ident = identification_data(path, getattr(model, "spec", model))
        if ident:   # the identified parameters' source files, re-hashed: status sees changes
            content = {**content, "identification_data": ident}
        out[relative_path(path, root)] = _entry("model", content)
    return dict(sorted(out.items()))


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
