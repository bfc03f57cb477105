"""HTML report: jinja2 with autoescape, inline CSS and inline (data-URI) figures."""

from __future__ import annotations

from functools import lru_cache
from importlib import resources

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


def render_html(view: ReportView) -> str:
    """The self-contained HTML document of ``view`` (readable offline)."""
    from markupsafe import Markup

    template = _environment().get_template("report.html.j2")
    # The stylesheet is package data (never user input); escaping it would break its quotes.
    return template.render(v=view, css=Markup(stylesheet()))
