"""PDF report: the same HTML, paginated by WeasyPrint (A4, page numbers from the CSS).

What the PDF needs from the system: WeasyPrint draws text with Pango (``libpango-1.0-0``,
``libpangoft2-1.0-0``) and HarfBuzz (``libharfbuzz0b``); without Pango it cannot start and
the PDF is not written (the other reports are, see the README). ``libharfbuzz-subset0``
(HarfBuzz-Subset, for font subsetting) is optional in WeasyPrint 70: without it WeasyPrint
warns at import and subsets the fonts with fontTools (slower) — that warning is a note of
the run
(:func:`pdf_backend_notes`), never a failure.
"""

from __future__ import annotations

import logging
import re
from functools import lru_cache

from .figure_source import SCHEME, FigureFolder, FigureMemory, FigureUnavailable, key_of
from .notes import capture_renderer_warnings

#: What :func:`render_pdf` takes the figures from.
FigureSource = FigureMemory | FigureFolder


class PdfUnavailable(RuntimeError):
    """The PDF backend cannot start on this machine (a system library is missing)."""


def _import_html_class() -> type:
    try:
        from weasyprint import HTML
    except (OSError, ImportError) as exc:   # OSError: cffi cannot dlopen Pango / HarfBuzz
        first = " ".join(str(exc).split())[:200]
        raise PdfUnavailable(
            f"WeasyPrint cannot start ({type(exc).__name__}: {first}); the PDF needs the "
            "system libraries Pango and HarfBuzz (Debian/Ubuntu: apt-get install "
            "libpango-1.0-0 libpangoft2-1.0-0 libharfbuzz0b)") from None
    return HTML


@lru_cache(maxsize=1)
def _backend() -> tuple[type, tuple[str, ...]]:
    """WeasyPrint's ``HTML`` class and the notes its import raised (once per process: a
    module warns only when first imported, so the notes are kept for later renders)."""
    notes: list[str] = []
    with capture_renderer_warnings(notes):
        html_class = _import_html_class()
    for name in ("weasyprint", "fontTools"):
        logging.getLogger(name).setLevel(logging.ERROR)
    return html_class, tuple(notes)


def pdf_backend_notes() -> list[str]:
    """Notes raised when the PDF backend was loaded (e.g. HarfBuzz-Subset missing)."""
    return list(_backend()[1])


@lru_cache(maxsize=1)
def _fetcher_class() -> type:
    """WeasyPrint's URL fetcher, answering ``fgsfig:`` URLs from a figure source and keeping
    what it gave and what failed (WeasyPrint logs a failed SVG image and draws on)."""
    from weasyprint.urls import FatalURLFetchingError, URLFetcher, URLFetcherResponse

    class FigureFetcher(URLFetcher):
        def __init__(self, figures: FigureSource | None) -> None:
            super().__init__()
            self._figures = figures
            self.given: set[str] = set()
            self.failed: list[str] = []

        def fetch(self, url, headers=None):
            key = key_of(url)
            if key is None:
                return super().fetch(url, headers)
            try:
                if self._figures is None:
                    raise FigureUnavailable(f"figure {key[:12]}: no figures were given")
                png = self._figures.print_png(key)
            except FigureUnavailable as exc:   # stop the render where WeasyPrint lets it
                self.failed.append(str(exc))
                raise FatalURLFetchingError(str(exc)) from exc
            self.given.add(key)
            return URLFetcherResponse(url, png, {"Content-Type": "image/png"})

    return FigureFetcher


_FIGURE_KEYS = re.compile(re.escape(SCHEME) + r"([0-9A-Za-z_-]+)")


def render_pdf(html: str, figures: FigureSource | None = None) -> bytes:
    """PDF bytes of ``html`` (a self-contained document but for its figures, which
    ``figures`` gives by key as the PDF is painted; no network access is needed). Raises
    :class:`~.figure_source.FigureUnavailable` unless every figure was painted: never a PDF
    with a figure missing."""
    from weasyprint.urls import FatalURLFetchingError

    html_class, _ = _backend()
    fetcher = _fetcher_class()(figures)
    try:
        pdf = html_class(string=html, base_url=".", url_fetcher=fetcher).write_pdf()
    except FatalURLFetchingError:   # a BaseException: made an ordinary error below
        pass
    else:
        unpainted = set(_FIGURE_KEYS.findall(html)) - fetcher.given
        if not fetcher.failed and not unpainted:
            return pdf
        if not fetcher.failed:
            fetcher.failed.append(f"figure {min(unpainted)[:12]} was not painted")
    raise FigureUnavailable(fetcher.failed[0])
