"""XML-level checks of a parsed ReqIF document, before anything reads its content.

* **Entities**: a ReqIF document needs no DTD. An entity declared in the DOCTYPE, or an
  entity reference in the text, is a located error naming the entity; nothing is ever
  resolved (the parser runs with ``resolve_entities=False, no_network=True``, so an external
  entity's file or URL is never opened).
* **Namespace**: the root must be ``<REQ-IF>`` in :data:`REQIF_NS`. Another or no namespace
  is a located warning naming both when the structure is recognisably ReqIF's (a
  ``THE-HEADER`` and a ``CORE-CONTENT`` child), so ``--strict`` refuses it; otherwise an
  error.
* **XInclude**: an ``<xi:include>`` is never processed (a document is self-contained): a
  located warning naming its ``href``, and the element is removed so its fallback text is
  not imported as if it were content.
"""

from __future__ import annotations

import re

from lxml import etree

from ..errors import NO_PLACE, Issue, SpecError
from .reqif_repair import _drop_keeping_tail, child, local

#: The ReqIF 1.0 / 1.1 / 1.2 XML namespace (the OMG schema's targetNamespace).
REQIF_NS = "http://www.omg.org/spec/ReqIF/20110401/reqif.xsd"
XINCLUDE_NS = ("http://www.w3.org/2001/XInclude", "http://www.w3.org/2003/XInclude")


def _entity_line(doc, name: str) -> tuple[int, int]:
    pat = re.compile(r"<!ENTITY\s+(%\s+)?" + re.escape(name) + r"\s")
    for i, line in enumerate(doc.text_lines, 1):
        m = pat.search(line)
        if m:
            return i, m.start() + 1
    return NO_PLACE


def check_tree(tree, doc) -> None:
    """Refuse DTD entity declarations and entity references (located, named)."""
    issues: list[Issue] = []
    dtd = tree.docinfo.internalDTD
    for ent in (dtd.iterentities() if dtd is not None else ()):
        where = (f"an external entity (SYSTEM {ent.system_url!r})" if ent.system_url
                 else f"an internal entity ({(ent.content or '')[:40]!r})")
        issues.append(Issue(doc.label, *_entity_line(doc, ent.name),
                            f"the DOCTYPE declares the entity {ent.name!r}, {where}: a ReqIF "
                            "document uses no DTD entities; it is not resolved and the "
                            "document is refused"))
    root = tree.getroot()
    for ref in root.iter(etree.Entity):
        parent = ref.getparent()
        issues.append(doc.issue(parent if parent is not None else root,
                                f"entity reference {ref.text} in "
                                f"<{local(parent) if parent is not None else '?'}>: a ReqIF "
                                "document uses no DTD entities (write the character itself "
                                "or &#NNN;); it is not resolved and the document is refused"))
    if issues:
        raise SpecError(issues)


def check_root(root, doc) -> list[Issue]:
    """The root's namespace (warnings returned, or :class:`SpecError`) and XIncludes
    (warned, removed)."""
    name = local(root)
    if name != "REQ-IF":
        raise SpecError(doc.issue(root, f"not a ReqIF document: the root element is <{name}>, "
                                        "expected <REQ-IF>"))
    out: list[Issue] = []
    ns = etree.QName(root).namespace
    if ns != REQIF_NS:
        found = f"namespace {ns!r}" if ns else "no namespace"
        recognised = child(root, "THE-HEADER") is not None \
            and child(root, "CORE-CONTENT") is not None
        text = (f"the root <REQ-IF> is in {found}; ReqIF's is {REQIF_NS!r}")
        if not recognised:
            raise SpecError(doc.issue(root, f"{text}, and it has no <THE-HEADER> and "
                                            "<CORE-CONTENT>: not a ReqIF document"))
        out.append(doc.issue(root, f"{text}: read as ReqIF by its structure (THE-HEADER, "
                                   "CORE-CONTENT); --strict refuses it", "warning"))
    for el in list(root.iter()):
        if isinstance(el.tag, str) and etree.QName(el).namespace in XINCLUDE_NS:
            out.append(doc.issue(el, f"XInclude <{local(el)} href={el.get('href')!r}> is not "
                                     "processed (a ReqIF document is self-contained; nothing "
                                     "is fetched): removed, its content is not imported",
                                 "warning"))
            _drop_keeping_tail(el)
    return out
