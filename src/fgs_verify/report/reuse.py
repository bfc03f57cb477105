"""What a rerun with unchanged results reuses from the figure cache folder: the time shown in
the report, the PDF and the HTML.

* :func:`stable_time` — the HTML and PDF show the time these exact results (same content
  apart from ``generated_at``) were first rendered, so an unchanged rerun gives the same
  report (results.json and junit.xml keep the run's own time);
* :func:`load_pdf` / :func:`store_pdf` — the PDF keyed by its document key (the sha256 of
  the view's data, the template and the Typst version, :func:`.pdf.document_key`; a
  damaged entry is ignored and rendered again);
* :func:`load_html` / :func:`store_html` — report.html keyed by its document key
  (:func:`.html.document_key`), stored with the sha256 of its bytes: an entry whose bytes
  do not match is ignored and rendered again.

A folder that cannot be read or written only costs speed, never the report.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path

from ..file_modes import follow_umask


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _store(path: Path, data: bytes) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=path.parent)
        follow_umask(fd)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except OSError:
        pass


def stable_time(results: dict, cache_dir: str | Path | None) -> dict:
    """``results`` with the ``generated_at`` the report shows (see the module docstring)."""
    if cache_dir is None or not results.get("generated_at"):
        return results
    body = json.dumps({k: v for k, v in results.items() if k != "generated_at"},
                      sort_keys=True, default=str).encode()
    stamp = Path(cache_dir) / f"results-{_digest(body)[:32]}.time"
    try:
        first = stamp.read_text(encoding="ascii").strip()
    except (OSError, UnicodeDecodeError):
        first = ""
    if not first:
        first = results["generated_at"]
        _store(stamp, first.encode("ascii"))
    return {**results, "generated_at": first}


def _pdf_path(cache_dir: str | Path, key: str) -> Path:
    return Path(cache_dir) / f"report-{key[:32]}.pdf"


def load_pdf(cache_dir: str | Path | None, key: str) -> bytes | None:
    """The cached PDF of document ``key``, or None."""
    if cache_dir is None:
        return None
    try:
        data = _pdf_path(cache_dir, key).read_bytes()
    except OSError:
        return None
    return data if data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF") else None


def store_pdf(cache_dir: str | Path | None, key: str, data: bytes) -> None:
    if cache_dir is not None:
        _store(_pdf_path(cache_dir, key), data)


def _html_paths(cache_dir: str | Path, key: str) -> tuple[Path, Path]:
    base = Path(cache_dir) / f"report-{key[:32]}.html"
    return base, base.with_suffix(".html.sha256")


def load_html(cache_dir: str | Path | None, key: str) -> bytes | None:
    """The cached report.html of document ``key`` when its bytes match their stored
    sha256, else None."""
    if cache_dir is None:
        return None
    page, seal = _html_paths(cache_dir, key)
    try:
        data = page.read_bytes()
        ok = seal.read_text(encoding="ascii").strip() == _digest(data)
    except (OSError, UnicodeDecodeError):
        return None
    return data if ok else None


def store_html(cache_dir: str | Path | None, key: str, data: bytes) -> None:
    """Keep report.html under ``key`` (the bytes, then their sha256)."""
    if cache_dir is not None:
        page, seal = _html_paths(cache_dir, key)
        _store(page, data)
        _store(seal, _digest(data).encode("ascii"))
