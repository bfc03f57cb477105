"""Render every output in memory, then move them into the output folder atomically.

Each file is written to a temporary folder next to ``out_dir`` and moved with
``os.replace`` only after ALL renderers succeeded, so a crash never leaves a half-written
report (an old report stays complete until every new file is ready).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Sequence
from pathlib import Path

#: Output names by format.
OUTPUTS = {"html": "report.html", "pdf": "report.pdf", "junit": "junit.xml",
           "json": "results.json", "csv": "traceability.csv"}


def render_all(results: dict, formats: Sequence[str] = tuple(OUTPUTS),
               stale: list[str] | None = None) -> dict[str, bytes]:
    """``{file name: bytes}`` for the requested formats."""
    from .html import render_html
    from .junit import render_junit
    from .tables import render_csv, render_json
    from .view import build_view

    out: dict[str, bytes] = {}
    if "json" in formats:
        out[OUTPUTS["json"]] = render_json(results).encode("utf-8")
    if "csv" in formats:
        out[OUTPUTS["csv"]] = render_csv(results).encode("utf-8")
    if "junit" in formats:
        out[OUTPUTS["junit"]] = render_junit(results)
    if "html" in formats or "pdf" in formats:
        html = render_html(build_view(results, stale))
        if "html" in formats:
            out[OUTPUTS["html"]] = html.encode("utf-8")
        if "pdf" in formats:
            from .pdf import render_pdf
            out[OUTPUTS["pdf"]] = render_pdf(html)
    return out


def write_atomically(files: dict[str, bytes], out_dir: str | Path) -> list[Path]:
    """Write ``files`` into ``out_dir`` (created if needed); returns the paths written."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".fgs-verify-", dir=out))
    try:
        staged = []
        for name, data in files.items():
            p = tmp / name
            with open(p, "wb") as fh:
                fh.write(data)
                fh.flush()
                os.fsync(fh.fileno())
            staged.append(p)
        written = []
        for p in staged:
            target = out / p.name
            os.replace(p, target)
            written.append(target)
        return written
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def write_reports(results: dict, out_dir: str | Path, formats: Sequence[str] = tuple(OUTPUTS),
                  stale: list[str] | None = None) -> list[Path]:
    """Render and write the requested outputs of ``results`` into ``out_dir``."""
    return write_atomically(render_all(results, formats, stale), out_dir)
