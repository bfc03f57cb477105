"""One simulation run's compact result, and its self-checking file format.

A :class:`RunRecord` is what the verification needs from a run without its time series:

* ``metrics`` — ``SimResult.metrics`` (``dict[str, float]``, units in the names);
* ``products`` — named things computed from the full run in the worker: JSON values (the
  report's evidence series of a scenario's first seed) or ``dict[str, numpy.ndarray]``
  (e.g. per-window pointing statistics keyed by their request's digest).

The file (:func:`encode` / :func:`decode`) is one line ``sha256:<hex>`` followed by the
canonical JSON of the body; arrays are stored as ``{"__ndarray__": {"dtype", "shape",
"data"}}`` with the little-endian bytes in base64, so values round-trip bit for bit and no
pickle is ever loaded. :func:`decode` recomputes the digest and checks the record's key: a
truncated, edited or misplaced file raises :class:`CorruptRecord` and is never trusted.
"""

from __future__ import annotations

import base64
import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .fingerprint import canonical_json

FORMAT = "fgs-verify/run-record"
VERSION = 1


class CorruptRecord(ValueError):
    """A cache file whose digest, format or key does not check out."""


@dataclass(frozen=True)
class RunRecord:
    """A run's metrics and products (see the module docstring). Metrics read
    ``record.metrics`` exactly like ``SimResult.metrics``."""

    seed: int
    metrics: Mapping[str, float]
    products: Mapping[str, Any] = field(default_factory=dict)

    def with_products(self, more: Mapping[str, Any]) -> RunRecord:
        """The same run with ``more`` products added (replacing same-named ones)."""
        return RunRecord(self.seed, self.metrics, {**self.products, **more})


def _encode_value(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        arr = np.ascontiguousarray(value)
        if arr.dtype.kind not in "fiub":
            raise TypeError(f"record arrays hold numbers, not dtype {arr.dtype}")
        arr = arr.astype(arr.dtype.newbyteorder("<"), copy=False)
        return {"__ndarray__": {"dtype": arr.dtype.str, "shape": list(arr.shape),
                                "data": base64.b64encode(arr.tobytes()).decode("ascii")}}
    if isinstance(value, Mapping):
        return {str(k): _encode_value(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_encode_value(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def _decode_value(value: Any) -> Any:
    if isinstance(value, dict):
        if set(value) == {"__ndarray__"}:
            a = value["__ndarray__"]
            arr = np.frombuffer(base64.b64decode(a["data"]), dtype=np.dtype(a["dtype"]))
            return arr.reshape(a["shape"]).copy()
        return {k: _decode_value(v) for k, v in value.items()}
    if isinstance(value, list):   # long evidence series of plain numbers pass through as is
        if any(isinstance(v, (dict, list)) for v in value):
            return [_decode_value(v) for v in value]
    return value


def encode(key: str, record: RunRecord) -> bytes:
    """The file bytes of ``record`` stored under ``key``."""
    body = canonical_json({"format": FORMAT, "version": VERSION, "key": key,
                           "seed": int(record.seed),
                           "metrics": {k: float(v) for k, v in record.metrics.items()},
                           "products": _encode_value(dict(record.products))})
    return b"sha256:" + hashlib.sha256(body).hexdigest().encode("ascii") + b"\n" + body


def decode(data: bytes, key: str) -> RunRecord:
    """The record in ``data``; :class:`CorruptRecord` when anything does not check out."""
    head, sep, body = data.partition(b"\n")
    if not sep or not head.startswith(b"sha256:"):
        raise CorruptRecord("no digest line (truncated or not a run record)")
    if head[7:].decode("ascii", "replace") != hashlib.sha256(body).hexdigest():
        raise CorruptRecord("content does not match its digest (truncated or modified)")
    try:
        doc = json.loads(body)
    except ValueError as exc:   # cannot happen with a matching digest, unless written so
        raise CorruptRecord(f"not JSON ({exc})") from None
    if doc.get("format") != FORMAT or doc.get("version") != VERSION:
        raise CorruptRecord(f"format {doc.get('format')!r} version {doc.get('version')!r} "
                            f"is not {FORMAT} {VERSION}")
    if doc.get("key") != key:
        raise CorruptRecord(f"holds key {doc.get('key')!r}, stored as {key!r}")
    return RunRecord(int(doc["seed"]), {k: float(v) for k, v in doc["metrics"].items()},
                     _decode_value(doc["products"]))
