"""Read a ``.reqif`` or ``.reqifz`` file into ``reqif`` library bundles, with located errors.

The XML is parsed once with lxml (no network, no external entities), checked for what the
library needs (IDENTIFIERs, TYPE and DEFINITION references, THE-VALUE), then handed to the
library. Every problem becomes a :class:`SpecError` naming the file (``ARCHIVE!MEMBER`` for a
member of a ``.reqifz``), the line and the column.
"""

from __future__ import annotations

import re
import zipfile
from dataclasses import dataclass
from io import BytesIO
from pathlib import Path

from lxml import etree

from ..errors import NO_PLACE, Issue, SpecError

#: Elements that need an IDENTIFIER (ReqIF Identifiable) and the library relies on.
_IDENTIFIED = {"SPEC-OBJECT", "SPEC-RELATION", "SPEC-HIERARCHY", "SPECIFICATION",
               "SPEC-OBJECT-TYPE", "SPEC-RELATION-TYPE", "SPECIFICATION-TYPE",
               "RELATION-GROUP", "RELATION-GROUP-TYPE", "ENUM-VALUE", "REQ-IF-HEADER"}
_VALUE_ATTR = {"ATTRIBUTE-VALUE-STRING", "ATTRIBUTE-VALUE-INTEGER", "ATTRIBUTE-VALUE-REAL",
               "ATTRIBUTE-VALUE-BOOLEAN", "ATTRIBUTE-VALUE-DATE"}


@dataclass
class ReqIFDocument:
    """One parsed ReqIF document: the library bundle and where it came from."""

    label: str           # file path, or ARCHIVE!MEMBER
    text_lines: list[str]
    bundle: object       # reqif.reqif_bundle.ReqIFBundle

    def locate(self, element) -> tuple[int, int]:
        """``(line, column)`` of an element (column of its ``<TAG`` on that line)."""
        line = getattr(element, "sourceline", None) or 0
        if line <= 0:
            return NO_PLACE
        tag = etree.QName(element).localname if isinstance(element.tag, str) else ""
        text = self.text_lines[line - 1] if line <= len(self.text_lines) else ""
        m = re.search(r"<([\w.-]+:)?" + re.escape(tag) + r"[\s/>]", text) if tag else None
        return line, (m.start() + 1 if m else 1)

    def issue(self, element, message: str, severity: str = "error") -> Issue:
        return Issue(self.label, *self.locate(element), message, severity)


def _local(el) -> str:
    return etree.QName(el).localname if isinstance(el.tag, str) else ""


def child(el, name: str):
    return next((c for c in el if _local(c) == name), None)


def _structure_issues(root, doc: ReqIFDocument) -> list[Issue]:
    issues = []
    if _local(root) != "REQ-IF":
        return [doc.issue(root, f"not a ReqIF document: the root element is "
                                f"<{_local(root)}>, expected <REQ-IF>")]
    for el in root.iter():
        tag = _local(el)
        if not tag or tag == "THE-VALUE":
            continue
        if tag in _IDENTIFIED and not el.get("IDENTIFIER"):
            issues.append(doc.issue(el, f"<{tag}> has no IDENTIFIER attribute"))
        if tag == "SPEC-OBJECT":
            t = child(el, "TYPE")
            if t is None or child(t, "SPEC-OBJECT-TYPE-REF") is None:
                issues.append(doc.issue(el, "<SPEC-OBJECT> has no <TYPE><SPEC-OBJECT-TYPE-REF>"))
        elif tag == "SPEC-RELATION-TYPE" and not el.get("LONG-NAME"):
            issues.append(doc.issue(el, "<SPEC-RELATION-TYPE> has no LONG-NAME (needed to "
                                        "map relations)"))
        elif tag.startswith("ATTRIBUTE-VALUE-"):
            d = child(el, "DEFINITION")
            if d is None or len([c for c in d if _local(c)]) == 0:
                issues.append(doc.issue(el, f"<{tag}> has no <DEFINITION> reference"))
            if tag in _VALUE_ATTR and el.get("THE-VALUE") is None:
                issues.append(doc.issue(el, f"<{tag}> has no THE-VALUE attribute"))
            if tag == "ATTRIBUTE-VALUE-XHTML" and child(el, "THE-VALUE") is None:
                issues.append(doc.issue(el, "<ATTRIBUTE-VALUE-XHTML> has no <THE-VALUE>"))
    return issues


def _drop_xhtml_comments(root) -> None:
    """Remove XML comments inside ``THE-VALUE`` (they carry no content, and the library
    cannot stringify them: reqif issue #205), keeping the text around them."""
    for comment in list(root.iter(etree.Comment)):
        if not any(_local(a) == "THE-VALUE" for a in comment.iterancestors()):
            continue
        parent, tail = comment.getparent(), comment.tail or ""
        prev = comment.getprevious()
        if prev is not None:
            prev.tail = (prev.tail or "") + tail
        else:
            parent.text = (parent.text or "") + tail
        parent.remove(comment)


def _element_in_traceback(exc: BaseException):
    """The innermost lxml element a library function was working on when it failed."""
    tb, found = exc.__traceback__, None
    while tb is not None:
        for value in tb.tb_frame.f_locals.values():
            if isinstance(value, etree._Element) and isinstance(value.tag, str):
                found = value
        tb = tb.tb_next
    return found


def parse_reqif_bytes(data: bytes, label: str) -> ReqIFDocument:
    """Parse one ReqIF XML document (bytes) reported as ``label``."""
    from reqif.parser import ReqIFParser

    parser = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=True,
                             remove_blank_text=False)
    try:
        tree = etree.parse(BytesIO(data), parser)
    except etree.XMLSyntaxError as exc:
        line, col = exc.position if exc.position else (0, 0)
        msg = re.sub(r", line \d+, column \d+.*$", "", exc.msg or str(exc))
        raise SpecError(Issue(label, line, col, f"malformed XML: {msg}")) from None
    text = data.decode(tree.docinfo.encoding or "utf-8", errors="replace")
    doc = ReqIFDocument(label=label, text_lines=text.splitlines(), bundle=None)
    issues = _structure_issues(tree.getroot(), doc)
    if issues:
        raise SpecError(issues)
    _drop_xhtml_comments(tree.getroot())
    try:
        doc.bundle = ReqIFParser._parse_reqif(tree)   # the tree parsed safely above
    except Exception as exc:   # the library is a tolerant first-stage parser; say where
        el = _element_in_traceback(exc)
        where = doc.locate(el) if el is not None else NO_PLACE
        what = f" in <{_local(el)}>" if el is not None else ""
        raise SpecError(Issue(label, *where, f"the reqif library cannot read this "
                                             f"document{what}: {type(exc).__name__}"
                                             f"{': ' + str(exc) if str(exc) else ''}")) from None
    return doc


def read_reqif(path: str | Path) -> list[ReqIFDocument]:
    """The ReqIF documents of a ``.reqif`` file or of every ``*.reqif`` in a ``.reqifz``."""
    p = Path(path)
    try:
        data = p.read_bytes()
    except FileNotFoundError:
        raise SpecError(Issue(str(p), *NO_PLACE, "file not found")) from None
    except OSError as exc:
        raise SpecError(Issue(str(p), *NO_PLACE, f"cannot read file: {exc}")) from None
    if not zipfile.is_zipfile(BytesIO(data)):
        if p.suffix.lower() == ".reqifz":
            raise SpecError(Issue(str(p), *NO_PLACE, "not a .reqifz archive (a zip file "
                                                     "holding .reqif documents)"))
        return [parse_reqif_bytes(data, str(p))]
    try:
        with zipfile.ZipFile(BytesIO(data)) as zf:
            members = sorted(n for n in zf.namelist() if n.lower().endswith(".reqif"))
            if not members:
                raise SpecError(Issue(str(p), *NO_PLACE, "the archive holds no .reqif "
                                                         f"document (members: "
                                                         f"{', '.join(zf.namelist()) or 'none'})"))
            return [parse_reqif_bytes(zf.read(m), f"{p}!{m}") for m in members]
    except zipfile.BadZipFile as exc:
        raise SpecError(Issue(str(p), *NO_PLACE, f"broken .reqifz archive: {exc}")) from None
