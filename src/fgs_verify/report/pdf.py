"""PDF report: the report view typeset by Typst (the ``typst`` package, in this process).

The template ``templates/report.typ`` (package data) reads the view as data:
``json(bytes(sys.inputs.report))`` and each figure's SVG as ``sys.inputs."fig-KEY"``. No
user string (statement, id, assumption) is ever spliced into markup, so nothing needs
escaping and a hostile string prints verbatim. Only the fonts Typst embeds are used
and, for the figures' text, matplotlib's own DejaVu fonts (``ignore_system_fonts``): the
same inputs give a byte-identical PDF on every machine, and nothing is loaded from the
system (no Pango, HarfBuzz or fontconfig). The document is
PDF/A-2b, its bookmarks are the headings' outline; it is untagged unless the project asks
for tags (``project.yaml`` ``document.pdf_tags``: PDF/A-2b needs none, and Typst's
structure tags were three quarters of a 682-case report's bytes).

A figure is printed the first time it is shown; a later place showing the same drawing
names that figure and its page (``first`` in the data, :func:`_mark_first_uses`), because
Typst writes an SVG's paths into every page that shows it.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import warnings
from collections.abc import Mapping
from datetime import datetime, UTC
from functools import lru_cache
from importlib import resources
from pathlib import Path

from .figures import FigureRequest, font_dirs
from .view import STATUS_TEXT, VERDICT_TEXT, ReportView

#: The PDF standard the document claims (checked by Typst while it writes it).
PDF_STANDARDS = ("a-2b",)
TEMPLATE = "templates/report.typ"


class PdfError(RuntimeError):
    """Typst rejected the document (a defect of the template or of the view, not of the
    user's input: every value is data)."""


def _plain(value):
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def report_data(view: ReportView) -> dict:
    """The view as the template's JSON document: every field but the figures' payloads
    (``figure_sizes``: each figure's design size, inches, by key), the verdict and status
    texts, and the cover's date."""
    data = {f.name: _plain(getattr(view, f.name)) for f in dataclasses.fields(view)
            if f.name != "figures"}
    data["figure_sizes"] = {r.key: list(r.size_in) for r in view.figures}
    _mark_first_uses(data)
    data["verdict_text"] = {str(k).lower() if k else "none": v for k, v in VERDICT_TEXT.items()}
    data["status_text"] = dict(STATUS_TEXT)
    data["date"] = view.generated_at[:10] or "undated"
    return data


def _mark_first_uses(data: dict) -> None:
    """Give each shown figure ``first``: True where the template prints it first (the
    summary's margin chart, then the requirements' cases in order), False where it only
    refers to that print (the same drawing shown again). Trade and robust figures are
    their own drawings: always printed."""
    printed: set[str] = set()
    uses = [data["margin_figure"]] if data.get("margin_figure") else []
    uses += [f for r in data["requirements"] for c in r["cases"] for f in c["figures"]]
    for f in uses:
        f["first"] = f["key"] not in printed
        printed.add(f["key"])


@lru_cache(maxsize=1)
def template_text() -> str:
    return resources.files("fgs_verify.report").joinpath(TEMPLATE).read_text(encoding="utf-8")


def _timestamp(generated_at: str) -> int:
    """The document's date (PDF metadata), seconds since the epoch, from the results' time:
    a fixed date keeps the PDF identical for identical results (0, the epoch, if unknown)."""
    try:
        when = datetime.strptime(generated_at, "%Y-%m-%dT%H:%M:%SZ")
    except ValueError:
        return 0
    return int(when.replace(tzinfo=UTC).timestamp())


def document_key(view: ReportView) -> str:
    """sha256 of everything the PDF is made from but the figures' bytes (their keys are in
    the view): the view's data, the template and the Typst version."""
    from importlib.metadata import version

    h = hashlib.sha256()
    for part in (json.dumps(report_data(view), sort_keys=True, ensure_ascii=False),
                 template_text(), version("typst"), repr(PDF_STANDARDS)):
        h.update(part.encode("utf-8"))
        h.update(b"\0")
    return h.hexdigest()


def render_pdf(view: ReportView, svgs: Mapping[str, bytes]) -> bytes:
    """The PDF of ``view``; ``svgs``: every figure's SVG by key (:attr:`RenderedFigure.
    print_svg`). Raises :class:`KeyError` for a figure not given (never a PDF without one)
    and :class:`PdfError` when Typst rejects the document."""
    import typst

    missing = [r.key for r in view.figures if r.key not in svgs]
    if missing:
        raise KeyError(f"figure {missing[0][:12]} was not drawn for the PDF")
    inputs = {"report": json.dumps(report_data(view), ensure_ascii=False)}
    inputs.update({f"fig-{r.key}": svgs[r.key].decode("utf-8") for r in _distinct(view)})
    with resources.as_file(resources.files("fgs_verify.report").joinpath(TEMPLATE)) as path:
        try:
            pdf, notes = typst.compile_with_warnings(
                str(path), root=str(Path(path).parent), sys_inputs=inputs,
                ignore_system_fonts=True, font_paths=list(font_dirs()),
                pdf_standards=list(PDF_STANDARDS), timestamp=_timestamp(view.generated_at),
                pdf_tags=bool(view.document.get("pdf_tags", False)))
        except typst.TypstError as exc:
            raise PdfError(f"Typst could not typeset the report: {exc}") from None
    for note in notes:   # a template defect (the view is data): an error in the tests
        warnings.warn(f"Typst: {note}", RuntimeWarning, stacklevel=2)
    return pdf


def _distinct(view: ReportView) -> list[FigureRequest]:
    seen: dict[str, FigureRequest] = {}
    for r in view.figures:
        seen.setdefault(r.key, r)
    return list(seen.values())
