"""Cached outcomes of the runs without a simulation (optics metrics):
``<cache dir>/static/<k[:2]>/<k>.json``.

A metric that needs no simulation (PSF FWHM, Strehl ratio, throughput, field of view...)
reads only the model, the case's validated conditions and the elevation, so its value,
status, reason and evidence curve are a function of those and of the code. The key is the
digest of the four (the model by its validated content, as the run keys take it; the code
by :func:`fgs_verify.campaign.fingerprint.code_identity`), so a rerun with nothing changed
reads the entry instead of evaluating the optics again (issue 24: the shipped project's
cached rerun spent 0.9 s of its 2.5 s importing and evaluating them), and any change
evaluates it again.

Like the run cache, this one only costs speed: an entry that does not parse or does not
carry its own key is a miss (evaluated and overwritten); a cache that cannot be written
(:attr:`~fgs_verify.campaign.cache.ResultCache.unusable`, or a failed write) stores
nothing and says nothing more than the run cache already said.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

from ..file_modes import follow_umask

#: Bump when an entry's layout changes.
FORMAT = "fgs-verify static-outcome v1"
SUBDIR = "static"

#: (value, status, reason) of one run, and the metric's evidence (None: none, or not "ok").
Outcome = tuple[tuple[float | None, str, str], dict | None]


class StaticOutcomeCache:
    """Outcomes of simulation-free runs by key, beside the run cache's records."""

    def __init__(self, cache) -> None:
        """``cache``: the run's :class:`~fgs_verify.campaign.cache.ResultCache` (anything
        without a ``root``, or None: nothing is kept)."""
        self._cache = cache
        root = getattr(cache, "root", None)
        self._root = Path(root) / SUBDIR if root is not None else None
        self._models: dict[str, str] = {}

    def key(self, metric: str, model, model_path, conditions: Any,
            elevation_deg: float | None) -> str | None:
        """The key of one run (None when nothing is kept)."""
        if self._root is None:
            return None
        from ..campaign.fingerprint import code_identity, digest, model_content

        path = str(model_path)
        if path not in self._models:
            self._models[path] = digest(model_content(model))
        return digest({"format": FORMAT, "metric": metric, "model": self._models[path],
                       "conditions": conditions, "elevation_deg": elevation_deg,
                       "code": code_identity()})

    def _path(self, key: str) -> Path:
        h = key.split(":", 1)[-1]
        return self._root / h[:2] / f"{h}.json"

    def get(self, key: str | None) -> Outcome | None:
        """The stored outcome of ``key``, or None (not kept, missing or unreadable)."""
        if key is None:
            return None
        try:
            stored = json.loads(self._path(key).read_text(encoding="utf-8"))
            value, status, reason = stored["outcome"]
            if stored.get("key") != key or not isinstance(status, str):
                return None
            return (value, status, reason), stored.get("evidence")
        except (OSError, ValueError, KeyError, TypeError):
            return None

    def put(self, key: str | None, outcome: tuple, evidence: dict | None) -> None:
        """Keep ``outcome`` and ``evidence`` under ``key`` (atomically; never an error)."""
        if key is None or getattr(self._cache, "unusable", None):
            return
        try:
            text = json.dumps({"key": key, "outcome": list(outcome), "evidence": evidence},
                              allow_nan=False)
        except (TypeError, ValueError):   # not JSON (a non-finite value): not kept
            return
        path = self._path(key)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-", suffix=".json")
            follow_umask(fd)
            try:
                with os.fdopen(fd, "w", encoding="utf-8") as fh:
                    fh.write(text)
                os.replace(tmp, path)
            except BaseException:
                Path(tmp).unlink(missing_ok=True)
                raise
        except OSError:
            return


__all__ = ["FORMAT", "SUBDIR", "StaticOutcomeCache"]
