"""Results documents for the tests of their readers: schema 1 written from a schema-2
document, independently of :mod:`fgs_verify.trace.reading` (so its upgrade is checked
against a transformation it did not make)."""

from __future__ import annotations

import copy

PREFIX = "sha256:"


def _bare(value):
    assert isinstance(value, str) and value.startswith(PREFIX), value
    return value[len(PREFIX):]


def as_schema_1(doc: dict) -> dict:
    """``doc`` (schema 2) as fgs-verify 320f10e wrote it: the file digests of
    ``provenance.files``, ``requirements[].sha256``, ``cases[].sha256`` and
    ``cases[].model_sha256`` as bare hex, ``schema_version`` 1."""
    old = copy.deepcopy(doc)
    old["schema_version"] = 1
    old["provenance"]["files"] = {k: _bare(v) for k, v in old["provenance"]["files"].items()}
    for r in old["requirements"]:
        r["sha256"] = _bare(r["sha256"])
    for c in old["cases"]:
        c["sha256"] = _bare(c["sha256"])
        if c["model_sha256"] is not None:
            c["model_sha256"] = _bare(c["model_sha256"])
    return old
