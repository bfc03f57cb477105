"""Render every output in memory, then replace the output set in the folder as one set.

Order of work:

1. every requested output is rendered in memory (the results JSON last, so that it carries
   the renderers' notes);
2. the files are written to a staging folder ``.fgs-verify-stage-*`` inside ``out_dir`` and
   flushed; then a ``COMMIT`` marker is written into it: from that moment the new set is
   decided;
3. each file is moved into place with ``os.replace`` and the staging folder is removed.

A crash before the marker leaves the old set untouched (the next write removes the
incomplete staging folder); a crash between the moves leaves a committed staging folder,
which the next write — and :func:`recover` at the start of ``run``/``report`` — completes
(rolls forward), so a mixed set never outlives the crash. A target that is a folder (or
anything but a regular file) is an error before anything is moved.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from . import reuse
from .notes import capture_renderer_warnings

#: Output names by format.
OUTPUTS = {"html": "report.html", "pdf": "report.pdf", "junit": "junit.xml",
           "json": "results.json", "csv": "traceability.csv"}

STAGE_PREFIX = ".fgs-verify-stage-"
COMMIT_MARKER = "COMMIT"


class OutputError(OSError):
    """The output folder cannot take the report set (a target is a folder, not writable)."""


@dataclass(frozen=True)
class RenderedReports:
    """Rendered outputs (``{file name: bytes}``) and the renderers' notes (one line each)."""

    files: dict[str, bytes]
    notes: list[str] = field(default_factory=list)
    #: requested outputs that could not be made on this machine: name -> why
    missing: dict[str, str] = field(default_factory=dict)


def _with_notes(results: dict, notes: list[str]) -> dict:
    if not notes:
        return results
    prov = {**results.get("provenance", {}), "render_notes": list(notes)}
    return {**results, "provenance": prov}


def render_reports(results: dict, formats: Sequence[str] = tuple(OUTPUTS),
                   stale: list[str] | None = None,
                   figure_cache_dir: str | Path | None = None,
                   trades: list[dict] | None = None, worker=None,
                   document=None) -> RenderedReports:
    """Render the requested formats; third-party warnings become ``notes`` (see
    :mod:`.notes`), recorded in the results' ``provenance.render_notes``.
    ``figure_cache_dir``: folder of rendered figures (and PDFs) reused across runs (None: no
    cache). ``trades``: the project's trade studies for the HTML/PDF "Design guidance" and
    "Trade studies" sections (:func:`fgs_verify.trade.report.load_trade_results`; not part
    of results.json). ``worker``: a started :class:`~.render_worker.RenderWorker` that draws
    about half of the figures (None: all in this process; the outputs are the same).
    ``document``: the cover's :class:`~.document.DocumentSettings` (None: the defaults)."""
    from .junit import render_junit
    from .tables import render_csv, render_json

    out: dict[str, bytes] = {}
    missing: dict[str, str] = {}
    if "csv" in formats:
        out[OUTPUTS["csv"]] = render_csv(results).encode("utf-8")
    if "junit" in formats:
        out[OUTPUTS["junit"]] = render_junit(results)
    rendering: list[str] = []   # warnings raised while rendering (figures, PDF)
    if "html" in formats or "pdf" in formats:
        out.update(_documents(results, formats, stale, figure_cache_dir, trades, worker,
                              document, rendering, missing))
    notes = list(dict.fromkeys(rendering))
    if "json" in formats:
        out[OUTPUTS["json"]] = render_json(_with_notes(results, notes)).encode("utf-8")
    return RenderedReports(out, notes, missing)


def _documents(results: dict, formats: Sequence[str], stale, figure_cache_dir, trades,
               worker, document, notes: list[str], missing: dict[str, str]
               ) -> dict[str, bytes]:
    """report.html and report.pdf: one view, each figure drawn once for the media asked
    (the PDF's SVG, the HTML's raster), the PDF and the HTML reused when their inputs are
    unchanged."""
    from .figures import render_figures
    from .html import render_html
    from .view import build_view

    import importlib.util

    # typst is a core dependency: its absence is a broken install, not a failed run. Looked
    # up, not imported: a rerun served by the caches never loads it.
    if importlib.util.find_spec("typst") is None:
        why = ("report.html and report.pdf need the 'typst' package (not installed); "
               "reinstall: pip install typst")
        missing.update({OUTPUTS[f]: why for f in ("html", "pdf") if f in formats})
        return {}
    shown = reuse.stable_time(results, figure_cache_dir)
    if trades:
        shown = {**shown, "trades": trades}
    with capture_renderer_warnings(notes):
        view = build_view(shown, stale, document)
    out: dict[str, bytes] = {}
    pdf, key, want_pdf = None, "", "pdf" in formats
    if want_pdf:
        from .pdf import document_key

        key = document_key(view)
        pdf = reuse.load_pdf(figure_cache_dir, key)
    html, html_key, want_html = None, "", "html" in formats
    if want_html:
        from .html import document_key as html_key_of

        html_key = html_key_of(view)
        html = reuse.load_html(figure_cache_dir, html_key)
    media = [m for m, wanted in (("screen", want_html and html is None),
                                 ("print", want_pdf and pdf is None)) if wanted]
    with capture_renderer_warnings(notes):
        figs = render_figures(view.figures, media, figure_cache_dir, worker) if media else {}
        if want_html and html is None:
            html = render_html(view, figs).encode("utf-8")
            reuse.store_html(figure_cache_dir, html_key, html)
        if html is not None:
            out[OUTPUTS["html"]] = html
        if want_pdf and pdf is None:
            from .pdf import render_pdf
            pdf = render_pdf(view, {k: f.print_svg for k, f in figs.items()})
            reuse.store_pdf(figure_cache_dir, key, pdf)
    if pdf is not None:
        out[OUTPUTS["pdf"]] = pdf
    return out


def render_all(results: dict, formats: Sequence[str] = tuple(OUTPUTS),
               stale: list[str] | None = None,
               figure_cache_dir: str | Path | None = None) -> dict[str, bytes]:
    """``{file name: bytes}`` for the requested formats (see :func:`render_reports`)."""
    return render_reports(results, formats, stale, figure_cache_dir).files


def check_targets(out_dir: str | Path, names: Sequence[str]) -> None:
    """Raise :class:`OutputError` if an output path exists and is not a regular file."""
    out = Path(out_dir)
    for name in names:
        target = out / name
        if target.exists() and not target.is_file():
            raise OutputError(f"{target} exists and is not a file; remove it or choose "
                              "another --out folder")


def _finish(stage: Path, out: Path) -> list[Path]:
    """Move a committed staging folder's files into ``out``, then remove the folder."""
    written = []
    for p in sorted(stage.iterdir()):
        if p.name == COMMIT_MARKER:
            continue
        target = out / p.name
        os.replace(p, target)
        written.append(target)
    shutil.rmtree(stage, ignore_errors=True)
    return written


@contextlib.contextmanager
def _locked(out: Path) -> Iterator[None]:
    """Hold an exclusive lock on the folder ``out`` itself (two runs writing one folder take
    turns; no lock file is left behind)."""
    try:
        import fcntl
    except ImportError:   # not POSIX: no lock (one writer at a time assumed)
        yield
        return
    fd = os.open(out, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)   # closing releases the lock


def recover(out_dir: str | Path) -> list[str]:
    """Complete committed staging folders left in ``out_dir`` by a crash and remove
    uncommitted ones; returns one line per folder handled (for the terminal)."""
    out = Path(out_dir)
    if not out.is_dir():
        return []
    with _locked(out):
        return _recover_locked(out)


def _recover_locked(out: Path) -> list[str]:
    done: list[str] = []
    for stage in sorted(out.glob(STAGE_PREFIX + "*")):
        if not stage.is_dir():
            continue
        if (stage / COMMIT_MARKER).is_file():
            moved = _finish(stage, out)
            done.append(f"completed an interrupted report write ({len(moved)} file(s) from "
                        f"{stage.name})")
        else:
            shutil.rmtree(stage, ignore_errors=True)
            done.append(f"removed an incomplete report write ({stage.name})")
    return done


def _fsync_dir(path: Path) -> None:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def write_atomically(files: dict[str, bytes], out_dir: str | Path) -> list[Path]:
    """Replace ``files`` in ``out_dir`` (created if needed) as one set; returns the paths."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    with _locked(out):
        _recover_locked(out)
        check_targets(out, list(files))
        stage = Path(tempfile.mkdtemp(prefix=STAGE_PREFIX, dir=out))
        try:
            for name, data in files.items():
                with open(stage / name, "wb") as fh:
                    fh.write(data)
                    fh.flush()
                    os.fsync(fh.fileno())
            with open(stage / COMMIT_MARKER, "wb") as fh:
                fh.flush()
                os.fsync(fh.fileno())
            _fsync_dir(stage)
        except BaseException:
            shutil.rmtree(stage, ignore_errors=True)
            raise
        written = _finish(stage, out)
        _fsync_dir(out)
    return written


def publish_reports(results: dict, out_dir: str | Path,
                    formats: Sequence[str] = tuple(OUTPUTS),
                    stale: list[str] | None = None,
                    figure_cache_dir: str | Path | None = None,
                    trades: list[dict] | None = None, worker=None, document=None
                    ) -> tuple[list[Path], RenderedReports]:
    """Render and write the requested outputs (``worker``, ``document``: see
    :func:`render_reports`); returns (paths written, the rendering: its notes and the
    outputs this machine could not make)."""
    rendered = render_reports(results, formats, stale, figure_cache_dir, trades, worker,
                              document)
    return write_atomically(rendered.files, out_dir), rendered


def write_reports(results: dict, out_dir: str | Path, formats: Sequence[str] = tuple(OUTPUTS),
                  stale: list[str] | None = None) -> list[Path]:
    """Render and write the requested outputs of ``results`` into ``out_dir``."""
    return publish_reports(results, out_dir, formats, stale)[0]
