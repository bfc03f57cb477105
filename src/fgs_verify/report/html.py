"""HTML report (report.html): jinja2 with autoescape, inline CSS, figures embedded once.

Each distinct figure is embedded once, as a palette PNG in an SVG ``<image id="fig-...">``
at the first place that shows it; every later place draws that element again with
``<svg><use href="#fig-..."/></svg>`` (a same-document reference: no script, no request),
so a figure shown under three requirements costs its bytes once. The PDF is typeset from
the same view by Typst (:mod:`.pdf`).
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache
from importlib import resources
from pathlib import Path

from .figures import RenderedFigure, render_figures
from .view import ReportView


@lru_cache(maxsize=1)
def _environment():
    import jinja2

    return jinja2.Environment(
        loader=jinja2.PackageLoader("fgs_verify.report", "templates"),
        autoescape=True, undefined=jinja2.StrictUndefined, trim_blocks=True,
        lstrip_blocks=True, keep_trailing_newline=True)


def document_key(view: ReportView) -> str:
    """sha256 of everything report.html is made from: the view's data (its figures by their
    content keys, which carry the raster settings and the drawing libraries' versions), the
    template, the stylesheet and the Jinja2 version. An unchanged rerun reuses the HTML
    stored under this key (:func:`.reuse.load_html`)."""
    import hashlib
    import json
    from importlib.metadata import version

    from .pdf import report_data

    h = hashlib.sha256()
    template = resources.files("fgs_verify.report").joinpath("templates/report.html.j2")
    for part in ("report.html v1", json.dumps(report_data(view), sort_keys=True,
                                              ensure_ascii=False),
                 template.read_text(encoding="utf-8"), stylesheet(), version("jinja2")):
        h.update(part.encode("utf-8"))
        h.update(b"\0")
    return h.hexdigest()


def stylesheet() -> str:
    """The report's CSS (shipped with the package)."""
    return resources.files("fgs_verify.report").joinpath("templates/report.css").read_text(
        encoding="utf-8")


def render_html(view: ReportView, figures: Mapping[str, RenderedFigure] | None = None,
                figure_cache_dir: str | Path | None = None) -> str:
    """The self-contained HTML document of ``view``; ``figures``: the rendered figures by
    key (when None rendered here, reading and filling ``figure_cache_dir`` if given)."""
    from markupsafe import Markup

    if figures is None:
        figures = render_figures(view.figures, ["screen"], figure_cache_dir)
    template = _environment().get_template("report.html.j2")
    embedded: set[str] = set()

    def first_use(key: str) -> bool:
        """True the first time the template shows figure ``key`` (it embeds it there)."""
        new = key not in embedded
        embedded.add(key)
        return new

    # The stylesheet is package data (never user input); escaping it would break its quotes.
    return template.render(v=view, css=Markup(stylesheet()), figs=figures,
                           first_use=first_use)
