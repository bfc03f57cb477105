"""What a rerun with unchanged results reuses from the figure cache folder: the time shown in
the report, the PDF, and the PDF backend's import-time notes.

* :func:`stable_time` — the HTML and PDF show the time these exact results (same content
  apart from ``generated_at``) were first rendered, so an unchanged rerun gives the same
  report (results.json and junit.xml keep the run's own time);
* :func:`load_pdf` / :func:`store_pdf` — the PDF keyed by the sha256 of its print HTML (a
  damaged entry is ignored and rendered again);
* :func:`known_backend_notes` / :func:`store_backend_notes` — the notes WeasyPrint raised
  when it was last imported (per WeasyPrint version), so a run whose PDF comes from the
  cache need not import it (~1 s): the notes then describe the render that made that PDF.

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


def _pdf_path(cache_dir: str | Path, print_html: str) -> Path:
    return Path(cache_dir) / f"report-{_digest(print_html.encode())[:32]}.pdf"


def load_pdf(cache_dir: str | Path | None, print_html: str) -> bytes | None:
    """The cached PDF of ``print_html``, or None."""
    if cache_dir is None:
        return None
    try:
        data = _pdf_path(cache_dir, print_html).read_bytes()
    except OSError:
        return None
    return data if data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF") else None


def store_pdf(cache_dir: str | Path | None, print_html: str, data: bytes) -> None:
    if cache_dir is not None:
        _store(_pdf_path(cache_dir, print_html), data)


def _notes_path(cache_dir: str | Path) -> Path | None:
    try:
        from importlib.metadata import version

        v = version("weasyprint")
    except Exception:   # not installed: the import will say so
        return None
    return Path(cache_dir) / f"pdf-backend-notes-weasyprint-{v}.json"


def known_backend_notes(cache_dir: str | Path | None) -> list[str] | None:
    """The backend's notes recorded at its last import, or None when unknown."""
    path = _notes_path(cache_dir) if cache_dir is not None else None
    if path is None:
        return None
    try:
        notes = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return notes if isinstance(notes, list) and all(isinstance(n, str) for n in notes) \
        else None


def store_backend_notes(cache_dir: str | Path | None, notes: list[str]) -> None:
    path = _notes_path(cache_dir) if cache_dir is not None else None
    if path is not None:
        _store(path, json.dumps(list(notes)).encode("utf-8"))
