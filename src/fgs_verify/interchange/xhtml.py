"""Plain text <-> the XHTML that ReqIF attribute values carry (``ATTRIBUTE-VALUE-XHTML``).

Import renders any tool's XHTML (``xhtml:``, ``reqif-xhtml:`` or default-namespace elements)
as readable plain text: paragraphs separated by a blank line, ``<br/>`` as a line break,
lists as ``- item`` / ``1. item`` lines (nested lists indented by two spaces), tables as
``| a | b |`` rows (a ``| --- |`` rule under a header row), ``<pre>`` verbatim, images and
objects as ``[image: NAME]`` / ``[object: NAME]``, links as ``text <href>``; comments and
processing instructions are dropped.

Export writes :func:`normalize_text` of a text as ``<xhtml:div>`` holding one
``<xhtml:p>`` per paragraph (lines joined by ``<xhtml:br/>``), or an ``<xhtml:pre>`` for a
paragraph with an indented line (a list or code: its indentation must survive).

Round trip: ``xhtml_to_text(text_to_xhtml(s)) == normalize_text(s)`` for every text of
XML characters, and ``normalize_text`` is idempotent (tested with hypothesis).
"""

from __future__ import annotations

import re
from html import escape
from pathlib import PurePosixPath

XHTML_NS = "http://www.w3.org/1999/xhtml"

_WS = re.compile(r"[ \t\r\n]+")          # XML white space (not NBSP, which is content)
#: The runs of white space that collapsing changes (a lone space stays): ``_WS_RUN.sub(" ",
#: s) == _WS.sub(" ", s)``, without one substitution per word of a long text.
_WS_RUN = re.compile(r"[ \t\r\n]{2,}|[\t\r\n]")
_XML_WS = " \t\r\n"
_BR = "\x00"                             # a <br/> in the inline buffer (never in XML text)
_INDENT = (" ", "\t")
#: Characters XML 1.0 cannot carry (C0 controls other than tab, LF, CR; surrogates; FFFE/F).
_NOT_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")

_BLOCKS = {"p", "div", "h1", "h2", "h3", "h4", "h5", "h6", "address", "center", "dl", "dt",
           "dd", "li", "caption", "section", "article", "header", "footer"}


def bad_xml_character(text: str) -> str | None:
    """The first character of ``text`` that XML 1.0 cannot hold, else None."""
    m = _NOT_XML.search(text)
    return m.group(0) if m else None


def _is_indented(lines: list[str]) -> bool:
    return any(line.startswith(_INDENT) for line in lines)


def _paragraph(lines: list[str]) -> str:
    if _is_indented(lines):   # a list, a table or code: keep the indentation
        return "\n".join(line.rstrip(" \t") for line in lines)
    return "\n".join(_WS_RUN.sub(" ", line).strip(" ") for line in lines)


def normalize_text(text: str) -> str:
    """The canonical form of a text: what an export -> import round trip gives back.

    Line ends become ``\\n``; paragraphs are separated by exactly one blank line (no leading
    or trailing blank lines); in a paragraph none of whose lines is indented, runs of white
    space collapse to one space and lines are stripped (HTML rendering); in a paragraph
    with an indented line, lines keep their indentation and lose trailing white space.
    """
    paragraphs: list[str] = []
    current: list[str] = []
    for line in text.replace("\r\n", "\n").replace("\r", "\n").split("\n"):
        if line.strip(_XML_WS):
            current.append(line)
        elif current:
            paragraphs.append(_paragraph(current))
            current = []
    if current:
        paragraphs.append(_paragraph(current))
    return "\n\n".join(paragraphs)


def normalize_line(text: str) -> str:
    """A one-line value (a title, a STRING attribute): white space runs collapsed."""
    return _WS_RUN.sub(" ", text).strip(" ")


def text_to_xhtml(text: str, prefix: str = "xhtml") -> str:
    """``text`` (normalised) as an XHTML fragment with namespace prefix ``prefix``."""
    p = f"{prefix}:" if prefix else ""
    parts = []
    for para in normalize_text(text).split("\n\n"):
        if not para:
            continue
        lines = para.split("\n")
        if _is_indented(lines):
            parts.append(f"<{p}pre>{escape(para, quote=False)}</{p}pre>")
        else:
            body = f"<{p}br/>".join(escape(line, quote=False) for line in lines)
            parts.append(f"<{p}p>{body}</{p}p>")
    return f"<{p}div>{''.join(parts)}</{p}div>"


def _local(el) -> str | None:
    """Lower-case local name of an element; None for comments / processing instructions."""
    tag = el.tag
    if not isinstance(tag, str):
        return None
    return tag.rsplit("}", 1)[-1].split(":")[-1].lower()


def _indent(text: str, first: str, rest: str) -> list[str]:
    lines = text.split("\n") if text else [""]
    return [(first + lines[0]).rstrip(" \t")] + [(rest + line if line else line)
                                            for line in lines[1:]]


class _Renderer:
    """Collects the blocks (paragraph texts) of an XHTML subtree."""

    def __init__(self) -> None:
        self.blocks: list[str] = []
        self.inline: list[str] = []

    def flush(self) -> None:
        text = "".join(self.inline)
        self.inline = []
        lines = [_WS_RUN.sub(" ", part).strip(" ") for part in text.split(_BR)]
        while lines and not lines[0]:
            lines.pop(0)
        while lines and not lines[-1]:
            lines.pop()
        if lines:
            self.blocks.append("\n".join(lines))

    def children(self, el) -> None:
        if el.text:
            self.inline.append(el.text)
        for child in el:
            self.node(child)
            if child.tail:
                self.inline.append(child.tail)

    def node(self, el) -> None:
        tag = _local(el)
        if tag is None:               # comment or processing instruction
            return
        if tag == "br":
            self.inline.append(_BR)
        elif tag in ("ul", "ol", "table", "pre", "blockquote", "hr"):
            self.flush()
            block = {"ul": _list, "ol": _list, "table": _table, "pre": _pre,
                     "blockquote": _quote, "hr": lambda e: ""}[tag](el)
            if block:
                self.blocks.append(block)
        elif tag in ("object", "img"):
            self.inline.append(_embedded(el, tag))
        elif tag == "a":
            self.children(el)
            href = el.get("href")
            if href and href.strip() != "".join(el.itertext()).strip():
                self.inline.append(f" <{href.strip()}>")
        elif tag in _BLOCKS:
            self.flush()
            self.children(el)
            self.flush()
        else:                         # inline: span, b, i, em, strong, sub, sup, code, font...
            self.children(el)


def _render(el) -> list[str]:
    r = _Renderer()
    r.children(el)
    r.flush()
    return r.blocks


def _embedded(el, tag: str) -> str:
    text = normalize_line("".join(el.itertext()))
    if text:
        return text
    ref = el.get("data") if tag == "object" else el.get("src")
    kind = "image" if tag == "img" or (el.get("type") or "").startswith("image/") else "object"
    name = PurePosixPath(ref.replace("\\", "/")).name if ref else "embedded"
    return f"[{kind}: {name}]"


def _list(el) -> str:
    ordered = _local(el) == "ol"
    try:
        n = int(el.get("start", "1"))
    except ValueError:
        n = 1
    lines: list[str] = []
    for child in el:
        tag = _local(child)
        if tag == "li":
            marker = f"{n}. " if ordered else "- "
            n += 1
            lines += _indent("\n".join(_render(child)), marker, " " * len(marker))
        elif tag in ("ul", "ol"):     # a list nested directly in a list (invalid, common)
            lines += _indent(_list(child), "  ", "  ")
        elif tag is not None:
            text = "\n".join(_render(child))
            if text:
                lines += text.split("\n")
    return "\n".join(lines)


def _cell_text(cell) -> str:
    return normalize_line(" ".join(_render(cell)))


def _table(el) -> str:
    lines: list[str] = []
    rows = []
    for child in el:
        tag = _local(child)
        if tag == "caption":
            lines.append(_cell_text(child))
        elif tag == "tr":
            rows.append(child)
        elif tag in ("thead", "tbody", "tfoot"):
            rows += [r for r in child if _local(r) == "tr"]
    for i, row in enumerate(rows):
        cells = [c for c in row if _local(c) in ("td", "th")]
        if not cells:
            continue
        lines.append("| " + " | ".join(_cell_text(c) for c in cells) + " |")
        if i == 0 and all(_local(c) == "th" for c in cells):
            lines.append("|" + " --- |" * len(cells))
    return "\n".join(normalize_line(line) for line in lines if line)


def _pre(el) -> str:
    text = "".join(el.itertext()).replace("\r\n", "\n").replace("\r", "\n")
    return "\n".join(line.rstrip(" \t") for line in text.strip("\n").split("\n"))


def _quote(el) -> str:
    text = "\n\n".join(_render(el))
    return "\n".join(("> " + line).rstrip(" \t") for line in text.split("\n"))


def xhtml_to_text(element) -> str:
    """The plain text of an lxml element holding XHTML (e.g. a ``THE-VALUE``), normalised."""
    return normalize_text("\n\n".join(_render(element)))
