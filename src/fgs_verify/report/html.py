"""HTML report: jinja2 with autoescape, inline CSS, figures embedded once.

Two renderings of one view:

* ``screen`` (report.html): each distinct figure is embedded once, as a palette PNG in an
  SVG ``<image id="fig-...">`` at the first place that shows it; every later place draws
  that element again with ``<svg><use href="#fig-..."/></svg>`` (a same-document reference:
  no script, no request), so a figure shown under three requirements costs its bytes once
  and is still seen in full where each requirement discusses it.
* ``print`` (the input of the PDF): an SVG box of each figure's design size whose
  ``<image>`` names the figure (``fgsfig:KEY``, :mod:`.figure_source`): the document needs
  no figure to be drawn, and :func:`.pdf.render_pdf` takes the 150-dpi RGB PNGs as it paints.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import lru_cache
from importlib import resources
from pathlib import Path

from .figures import MEDIA, RenderedFigure, render_figures
from .view import ReportView


@lru_cache(maxsize=1)
def _environment():
    import jinja2

    return jinja2.Environment(
        loader=jinja2.PackageLoader("fgs_verify.report", "templates"),
        autoescape=True, undefined=jinja2.StrictUndefined, trim_blocks=True,
        lstrip_blocks=True, keep_trailing_newline=True)


def stylesheet() -> str:
    """The report's CSS (shipped with the package)."""
    return resources.files("fgs_verify.report").joinpath("templates/report.css").read_text(
        encoding="utf-8")


def render_html(view: ReportView, medium: str = "screen",
                figures: Mapping[str, RenderedFigure] | None = None,
                figure_cache_dir: str | Path | None = None) -> str:
    """The HTML document of ``view`` for ``medium``: "screen" (report.html, self-contained;
    ``figures``: the rendered figures by key, when None rendered here, reading and filling
    ``figure_cache_dir`` if given) or "print" (the PDF's input; it needs no figure)."""
    from markupsafe import Markup

    if medium not in MEDIA:
        raise ValueError(f"unknown medium {medium!r}; expected one of {MEDIA}")
    if figures is None and medium == "screen":
        figures = render_figures(view.figures, [medium], figure_cache_dir)
    template = _environment().get_template("report.html.j2")
    embedded: set[str] = set()

    def first_use(key: str) -> bool:
        """True the first time the template shows figure ``key`` (it embeds it there)."""
        new = key not in embedded
        embedded.add(key)
        return new

    # The stylesheet is package data (never user input); escaping it would break its quotes.
    boxes = {req.key: req.print_box for req in view.figures} if medium == "print" else {}
    return template.render(v=view, css=Markup(stylesheet()), medium=medium, figs=figures,
                           boxes=boxes, first_use=first_use)


def render_documents(view: ReportView, media: Sequence[str] = MEDIA,
                     figure_cache_dir: str | Path | None = None,
                     worker=None) -> dict[str, str]:
    """``{medium: HTML}`` for ``media``, the screen's figures drawn (or loaded) once, part
    of them by ``worker`` (a :class:`~.render_worker.RenderWorker`) when given."""
    figures = (render_figures(view.figures, ["screen"], figure_cache_dir, worker)
               if "screen" in media else {})
    return {m: render_html(view, m, figures) for m in media}
