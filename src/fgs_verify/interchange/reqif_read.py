"""Read a ``.reqif`` or ``.reqifz`` file into ``reqif`` library bundles, with located errors.

The XML is parsed once with lxml (no network, no external entities), repaired into what the
library reads (:mod:`.reqif_repair`: legal forms it does not know normalised, broken parts
skipped with a located warning each, kept in ``ReqIFDocument.repairs``), then handed to the
library. What stops the read (malformed XML, another root element, an archive without a
document) is a :class:`SpecError` naming the file (``ARCHIVE!MEMBER`` for a member of a
``.reqifz``), the line and the column.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from io import BytesIO
from pathlib import Path

from lxml import etree

from ..errors import NO_PLACE, Issue, SpecError
from .reqif_archive import is_zip, read_archive_documents, read_document_file
from .reqif_repair import Repairs, local, repair
from .reqif_xml import check_root, check_tree

@dataclass
class ReqIFDocument:
    """One parsed ReqIF document: the library bundle and where it came from."""

    label: str           # file path, or ARCHIVE!MEMBER
    text_lines: list[str]
    bundle: object       # reqif.reqif_bundle.ReqIFBundle
    repairs: Repairs = field(default_factory=Repairs)   # what was skipped to read it
    header: dict[str, str] = field(default_factory=dict)   # REQ-IF-HEADER child texts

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


def _header(root) -> dict[str, str]:
    header = next((el for el in root.iter() if local(el) == "REQ-IF-HEADER"), None)
    return {local(c): (c.text or "").strip() for c in header if local(c)} \
        if header is not None else {}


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
    root = tree.getroot()
    check_tree(tree, doc)                         # entities: refused before anything reads
    found = check_root(root, doc)                 # namespace: a warning, or refused
    doc.header = _header(root)
    doc.repairs = repair(root, doc.issue)
    doc.repairs.warnings[:0] = found
    try:
        doc.bundle = ReqIFParser._parse_reqif(tree)   # the tree parsed safely above
    except Exception as exc:   # the library is a tolerant first-stage parser; say where
        el = _element_in_traceback(exc)
        where = doc.locate(el) if el is not None else NO_PLACE
        what = f" in <{local(el)}>" if el is not None else ""
        raise SpecError(Issue(label, *where, f"the reqif library cannot read this "
                                             f"document{what}: {type(exc).__name__}"
                                             f"{': ' + str(exc) if str(exc) else ''}")) from None
    return doc


def read_reqif(path: str | Path) -> list[ReqIFDocument]:
    """The ReqIF documents of a ``.reqif`` file or of every ``*.reqif`` in a ``.reqifz``,
    read within the bounds of :mod:`.reqif_archive`."""
    p = Path(path)
    if not is_zip(p):
        if p.suffix.lower() == ".reqifz" and p.exists():
            raise SpecError(Issue(str(p), *NO_PLACE, "not a .reqifz archive (a zip file "
                                                     "holding .reqif documents)"))
        return [parse_reqif_bytes(read_document_file(p), str(p))]
    return [parse_reqif_bytes(data, label) for label, data in read_archive_documents(p)]


def attribute_names(docs: list[ReqIFDocument]) -> set[str]:
    """The LONG-NAMEs of every attribute definition of the documents' SPEC-OBJECT-TYPEs."""
    names: set[str] = set()
    for doc in docs:
        content = doc.bundle.core_content.req_if_content if doc.bundle.core_content else None
        for spec_type in (content.spec_types or []) if content is not None else []:
            for d in getattr(spec_type, "attribute_definitions", None) or []:
                if d.long_name:
                    names.add(d.long_name)
    return names
