"""``status``: an identified model's source data, re-hashed now.

:func:`identification_inputs` gives, per model file of the project, ``{source file:
current sha256 or "missing"}`` of the files its identified parameters came from, added to
the model's entry in ``results.json`` ``inputs``: when a source file changes (or the model
is re-identified), the model input changes and ``status`` marks the verdicts resting on
that model stale.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from .pedigree import identified_sources


def _sha256(p: Path) -> str:
    h = hashlib.sha256()
    with p.open("rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def identification_data(model_path: str | Path, spec) -> dict[str, str]:
    """``{recorded source path: current sha256 | "missing"}`` (empty: nothing identified)."""
    out = {}
    base = Path(model_path).parent
    for s in identified_sources(spec):
        p = Path(s["file"])
        p = p if p.is_absolute() else base / p
        out[s["file"]] = _sha256(p) if p.is_file() else "missing"
    return out


__all__ = ["identification_data"]
