"""Requirement ids for imported SPEC-OBJECTs: the mapped attribute, else the object's
IDENTIFIER / LONG-NAME; sanitised to the fgs-verify id form; collisions resolved.

* :func:`sanitize_id`: upper case, every run of other characters -> ``-``, the mapping's
  ``id_prefix`` when it still does not start with a letter or has no ``-`` (``42`` ->
  ``REQ-42``, ``req_7`` -> ``REQ-7``).
* :func:`fallback_id`: from ``IDENTIFIER`` / ``LONG-NAME`` (the mapping's ``id_fallback``
  order), always with the prefix, so an id the tool made up is recognisable as one
  (``_a1b2`` -> ``REQ-A1B2``).
* :func:`unique_id`: a second object with an id already taken gets ``-`` and the first four
  hex digits of the sha256 of its IDENTIFIER (longer when those collide too): the same
  file gives the same ids whatever the order of its objects after the first.
"""

from __future__ import annotations

import hashlib
import re

from ..verify.schema import ID_PATTERN
from .mapping import MappingProfile


def sanitize_id(raw: str, mapping: MappingProfile) -> str | None:
    """A valid id for ``raw`` under the mapping's rule, or None when there is none."""
    if re.fullmatch(ID_PATTERN, raw):
        return raw
    if not mapping.sanitize_ids:
        return None
    s = _words(raw)
    if not re.fullmatch(ID_PATTERN, s):
        s = mapping.id_prefix + s
    return s if re.fullmatch(ID_PATTERN, s) else None


def _words(raw: str) -> str:
    return re.sub(r"[^A-Z0-9]+", "-", raw.upper()).strip("-")


def fallback_id(identifier: str, long_name: str | None, mapping: MappingProfile
                ) -> tuple[str, str, str] | None:
    """``(id, source, raw)`` for an object without the id attribute (``source`` is
    ``"IDENTIFIER"`` or ``"LONG-NAME"``), or None when the mapping allows none."""
    for source in mapping.id_fallback:
        raw = identifier if source == "identifier" else (long_name or "")
        words = _words(raw)
        if not words:
            continue
        rid = words if words.startswith(mapping.id_prefix) else mapping.id_prefix + words
        if re.fullmatch(ID_PATTERN, rid):
            return rid, source.upper(), raw
    return None


def unique_id(rid: str, identifier: str, taken: set[str]) -> str:
    """``rid`` when free, else ``rid-XXXX`` from the sha256 of ``identifier``."""
    if rid not in taken:
        return rid
    digest = hashlib.sha256(identifier.encode("utf-8")).hexdigest().upper()
    for n in range(4, len(digest) + 1, 2):
        candidate = f"{rid}-{digest[:n]}"
        if candidate not in taken:
            return candidate
    n = 2
    while f"{rid}-{n}" in taken:      # sha256 prefixes all taken: practically unreachable
        n += 1
    return f"{rid}-{n}"
