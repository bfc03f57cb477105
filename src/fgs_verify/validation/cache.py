"""Cached validation-case results: ``<cache dir>/validation/<k[:2]>/<k>.json``.

A validation case's entry (:func:`~fgs_verify.validation.cases.run_validation_case`) is a
deterministic function of the case's content, the model's validated content, the data
file's bytes (sha256) and the code (:func:`fgs_verify.campaign.fingerprint.code_identity`:
version, source digest, numeric environment). The key is the digest of those four, so a
rerun with nothing changed reads the entry (~ms) instead of simulating it again, and any
change recomputes it. Writes are atomic (temporary file + ``os.replace``); an entry that
does not parse or does not carry its own key is a miss, recomputed and overwritten.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

#: Bump when the entry's layout changes.
FORMAT = "fgs-verify validation-case v1"
SUBDIR = "validation"


def case_key(case, project_dir: str | Path) -> str:
    """The cache key (``sha256:`` hex) of a loaded validation case (module docstring)."""
    from ..campaign.fingerprint import code_identity, digest, file_digest, model_content
    from ..spec import load_model

    s = case.spec
    loaded = load_model(s.model, project_dir)
    data = None
    if s.data is not None:
        p = (case.path.parent / s.data).resolve()
        data = file_digest(p) if p.is_file() else None   # missing: the run names it
    return digest({"format": FORMAT, "case": s.model_dump(mode="json"),
                   "case_file": str(case.path), "model": model_content(loaded),
                   "model_file": str(loaded.path), "data": data, "code": code_identity()})


def _path(root: Path, key: str) -> Path:
    h = key.split(":", 1)[-1]
    return root / SUBDIR / h[:2] / f"{h}.json"


def cached_validation_case(case, project_dir: str | Path, cache_root: str | Path | None
                           ) -> tuple[dict, bool]:
    """(the case's results entry, whether it came from the cache); ``cache_root`` None:
    always run it (``--no-cache``)."""
    from .cases import run_validation_case

    if cache_root is None:
        return run_validation_case(case, project_dir), False
    from ..campaign.cache import ResultCache

    runs = ResultCache(cache_root)      # an FGS-on record's closed-loop runs
    key = case_key(case, project_dir)
    path = _path(Path(cache_root), key)
    try:
        stored = json.loads(path.read_text(encoding="utf-8"))
        if isinstance(stored, dict) and stored.get("key") == key and "entry" in stored:
            return stored["entry"], True
    except (OSError, ValueError):
        pass
    entry = run_validation_case(case, project_dir, cache=runs)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=".json")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump({"key": key, "entry": entry}, fh, sort_keys=True)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return entry, False


def cached_entry_path(case, project_dir: str | Path, cache_root: str | Path) -> Path:
    """Where the entry of ``case`` is (or would be) kept under ``cache_root``."""
    return _path(Path(cache_root), case_key(case, project_dir))


__all__ = ["FORMAT", "cached_entry_path", "cached_validation_case", "case_key"]
