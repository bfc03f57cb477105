"""PDF report: the same HTML, paginated by WeasyPrint (A4, page numbers from the CSS)."""

from __future__ import annotations

import logging


def render_pdf(html: str) -> bytes:
    """PDF bytes of ``html`` (a self-contained document; no network access is needed)."""
    from weasyprint import HTML

    for name in ("weasyprint", "fontTools"):
        logging.getLogger(name).setLevel(logging.ERROR)
    return HTML(string=html, base_url=".").write_pdf()
