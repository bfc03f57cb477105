"""Canonical content and digests: what a result depends on, independent of file bytes.

Two inputs are "the same" when their *validated* content is equal: a YAML comment, key
order, quoting or ``1`` vs ``1.0`` never changes a digest. Everything is hashed as
canonical JSON (:func:`canonical_json`: sorted keys, no whitespace, floats by ``repr``, which
round-trips exactly) with SHA-256, written ``sha256:<hex>``.

* :func:`model_content` — a model's validated spec (``ModelSpec.model_dump(mode="json")``);
* :func:`code_identity` — the simulation code (package version + a digest of the source
  files a simulation depends on) and the numeric environment (python, numpy, scipy, numba,
  llvmlite, CPU target); a run record is only valid for the identity it was made with.

A project's input files and their field-level changes are the record of a run, not of a
simulation: :mod:`fgs_verify.trace.inputs`.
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

#: Top-level model fields that cannot change a nominal simulation or verdict: free text, the
#: pedigree (where each value comes from) and the uncertainty section (only robust cases read
#: it, through overrides of the nominal values).
MODEL_INFORMATIVE = frozenset({"description", "pedigree", "uncertainty"})

#: Source folders / files of ``fgs_verify`` that cannot change a run's record (CLI, reports,
#: verdict logic, the record of a run, interchange, trades, robust studies, the campaign
#: machinery itself). Everything else — including any package added later — counts, so a new
#: dependency of the simulation can never be forgotten (at worst a harmless re-simulation).
_NOT_SIMULATION = frozenset({"commands", "report", "verify", "campaign", "trace", "interchange",
                             "robust",
                             "trade", "templates", "cli.py", "__main__.py",
                             "model_summary.py", "model_assumptions.py"})
#: ... except these, which shape what a record holds.
_ALSO_SIMULATION = frozenset({"verify/evidence.py", "campaign/tasks.py", "campaign/record.py"})

#: How every digest is written: ``sha256:`` and 64 lowercase hex digits.
DIGEST_PREFIX = "sha256:"

#: Environment variables that change numba's generated code.
_NUMBA_ENV = ("NUMBA_CPU_NAME", "NUMBA_CPU_FEATURES", "NUMBA_OPT", "NUMBA_FASTMATH",
              "NUMBA_BOUNDSCHECK", "NUMBA_DISABLE_JIT")


def canonical_json(value: Any) -> bytes:
    """UTF-8 canonical JSON: sorted keys, ``(",", ":")`` separators, floats by ``repr``."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=False,
                      allow_nan=True).encode("utf-8")


def digest(value: Any) -> str:
    """``sha256:<hex>`` of the canonical JSON of ``value``."""
    return DIGEST_PREFIX + hashlib.sha256(canonical_json(value)).hexdigest()


def file_digest(path: str | Path) -> str:
    """``sha256:<hex>`` of a file's bytes (read in 1 MiB blocks): the one way a file's
    digest is made (input files, telemetry, identification sources)."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return DIGEST_PREFIX + h.hexdigest()


def bytes_digest(data: bytes) -> str:
    """``sha256:<hex>`` of bytes already in memory (the same digest :func:`file_digest`
    gives for a file holding them)."""
    return DIGEST_PREFIX + hashlib.sha256(data).hexdigest()


def as_digest(value: str) -> str:
    """``value`` in the one digest format: a bare 64-digit hex SHA-256 (results.json schema
    1, a model's ``pedigree`` written by an older ``identify``) gains the ``sha256:``
    prefix; anything else is returned unchanged (already prefixed, or not a digest)."""
    if len(value) == 64 and all(c in "0123456789abcdef" for c in value):
        return DIGEST_PREFIX + value
    return value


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
    return DIGEST_PREFIX + h.hexdigest()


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
    return (text[len(DIGEST_PREFIX):len(DIGEST_PREFIX) + 12] if text.startswith(DIGEST_PREFIX)
            else text)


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
