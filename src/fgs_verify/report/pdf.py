"""PDF report: the same HTML, paginated by WeasyPrint (A4, page numbers from the CSS).

What the PDF needs from the system: WeasyPrint draws text with Pango (``libpango-1.0-0``,
``libpangoft2-1.0-0``) and HarfBuzz (``libharfbuzz0b``); without Pango it cannot start and
the PDF is not written (the other reports are, see the README). ``libharfbuzz-subset0``
(HarfBuzz-Subset, for font subsetting) is optional in WeasyPrint 70: without it WeasyPrint
warns at import and embeds whole fonts — that warning is a note of the run
(:func:`pdf_backend_notes`), never a failure.
"""

from __future__ import annotations

import logging
from functools import lru_cache

from .notes import capture_renderer_warnings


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


def render_pdf(html: str) -> bytes:
    """PDF bytes of ``html`` (a self-contained document; no network access is needed)."""
    html_class, _ = _backend()
    return html_class(string=html, base_url=".").write_pdf()
