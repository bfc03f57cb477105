"""Make a schema-legal (or slightly broken) ReqIF tree readable by the ``reqif`` library,
saying where each thing it had to skip was.

Two kinds of change, on the lxml tree before the library sees it:

* **Legal forms the library does not read** (no message): ``*-REF`` element texts are
  ``xsd:IDREF`` (white space collapsed by the schema), so a pretty-printed
  ``<SPEC-OBJECT-TYPE-REF>\\n  _t1\\n</SPEC-OBJECT-TYPE-REF>`` names ``_t1`` (the library
  compared the raw text: "unknown type"); the children of ``ATTRIBUTE-VALUE-*`` are an
  ``xsd:all`` group (any order; the library read the first child as ``DEFINITION``);
  comments anywhere (the library indexes children).
* **Broken parts** (a located warning each, the part skipped): a value without a
  ``DEFINITION`` reference, without ``THE-VALUE``, whose reference resolves to nothing, or
  whose text does not parse as its type; an enumeration reference to no ``ENUM-VALUE``; an
  attribute definition whose datatype is unknown (and the values that use it); a
  ``SPEC-OBJECT`` without ``IDENTIFIER`` or of an unknown type; a relation or hierarchy node
  whose object is unknown (a hierarchy node's children move up to its place).

:func:`repair` returns the warnings with a reason per skipped object class, so an import
can count them and ``--strict`` can turn them into errors.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass, field

from lxml import etree

from ..errors import Issue

KINDS = ("BOOLEAN", "DATE", "ENUMERATION", "INTEGER", "REAL", "STRING", "XHTML")
_DATE = re.compile(r"^-?\d{4,}-\d\d-\d\d(T\d\d:\d\d:\d\d(\.\d+)?)?(Z|[+-]\d\d:\d\d)?$")
#: Elements the library needs an IDENTIFIER on (a missing one on these stops the read).
_NEED_ID = {"SPEC-OBJECT-TYPE", "SPEC-RELATION-TYPE", "SPECIFICATION-TYPE",
            "RELATION-GROUP-TYPE", "SPECIFICATION", "RELATION-GROUP", "ENUM-VALUE"}


def local(el) -> str:
    return etree.QName(el).localname if isinstance(el.tag, str) else ""


def child(el, name: str):
    return next((c for c in el if local(c) == name), None)


def ref_text(el, container: str) -> str | None:
    """The (collapsed) text of the single ``*-REF`` inside ``el``'s ``container`` child."""
    box = child(el, container)
    ref = next((c for c in box if local(c).endswith("-REF")), None) if box is not None else None
    return (ref.text or "").strip() or None if ref is not None else None


@dataclass
class Repairs:
    """What :func:`repair` skipped: located warnings and counts per skipped object class."""

    warnings: list[Issue] = field(default_factory=list)
    skipped: Counter = field(default_factory=Counter)


class _Repair:
    def __init__(self, root, issue):
        self.root, self.issue, self.out = root, issue, Repairs()
        self.ids: dict[str, object] = {}

    def warn(self, el, message: str, reason: str | None = None) -> None:
        self.out.warnings.append(self.issue(el, message, "warning"))
        if reason:
            self.out.skipped[reason] += 1

    def remove(self, el) -> None:
        parent = el.getparent()
        if parent is not None:
            parent.remove(el)

    def target(self, ref: str | None, tag: str):
        el = self.ids.get(ref or "")
        return el if el is not None and local(el) == tag else None

    # -- passes ---------------------------------------------------------------------------
    def normalise(self) -> None:
        for comment in list(self.root.iter(etree.Comment)):
            _drop_keeping_tail(comment)
        for el in list(self.root.iter()):       # a list: moving children stops iter()
            name = local(el)
            if name.endswith("-REF") and el.text is not None:
                el.text = el.text.strip()
            elif name.startswith("ATTRIBUTE-VALUE-"):
                d = child(el, "DEFINITION")
                if d is not None and el.index(d) != 0:
                    el.remove(d)
                    el.insert(0, d)
            if el.get("IDENTIFIER"):
                self.ids.setdefault(el.get("IDENTIFIER"), el)

    def identifiers(self) -> None:
        for el in list(self.root.iter()):
            name = local(el)
            if el.get("IDENTIFIER") or el.getparent() is None:
                continue
            if name == "SPEC-OBJECT":
                self.warn(el, "<SPEC-OBJECT> has no IDENTIFIER attribute: skipped",
                          "objects without IDENTIFIER")
                self.remove(el)
            elif name in _NEED_ID or name == "SPEC-RELATION":
                self.warn(el, f"<{name}> has no IDENTIFIER attribute: skipped")
                self.remove(el)

    def datatypes(self) -> None:
        for el in list(self.root.iter()):
            name = local(el)
            if name.startswith("DATATYPE-DEFINITION-") and not name.endswith("-REF") \
                    and name[len("DATATYPE-DEFINITION-"):] not in KINDS:
                self.warn(el, f"unknown datatype <{name}> (ReqIF 1.2 knows "
                              f"{', '.join(KINDS)}): skipped with its attributes")
                self.remove(el)
        for el in list(self.root.iter()):
            name = local(el)
            if not name.startswith("ATTRIBUTE-DEFINITION-") or name.endswith("-REF"):
                continue
            kind = name[len("ATTRIBUTE-DEFINITION-"):]
            if kind not in KINDS:
                self.warn(el, f"unknown attribute definition <{name}>: skipped")
                self.remove(el)
                continue
            ref = ref_text(el, "TYPE")
            if self.target(ref, f"DATATYPE-DEFINITION-{kind}") is None:
                self.warn(el, f"attribute {el.get('LONG-NAME') or el.get('IDENTIFIER')!r}: "
                              f"its datatype {ref!r} is not a DATATYPE-DEFINITION-{kind} of "
                              "this file: the attribute and its values are skipped")
                self.remove(el)
            else:
                _drop_default_value(el)

    def objects(self) -> None:
        for el in list(self.root.iter()):
            if local(el) != "SPEC-OBJECT" or el.getparent() is None:
                continue
            ref = ref_text(el, "TYPE")
            if self.target(ref, "SPEC-OBJECT-TYPE") is None:
                self.warn(el, f"SPEC-OBJECT {el.get('IDENTIFIER')}: its type {ref!r} is no "
                              "SPEC-OBJECT-TYPE of this file: skipped",
                              "objects of an unknown type")
                self.remove(el)

    def values(self) -> None:
        defs = {i: e for i, e in self.ids.items() if local(e).startswith("ATTRIBUTE-DEFINITION-")
                and e.getparent() is not None and _attached(e)}
        for el in list(self.root.iter()):
            name = local(el)
            if not name.startswith("ATTRIBUTE-VALUE-") or el.getparent() is None:
                continue
            if any(local(a) == "DEFAULT-VALUE" for a in el.iterancestors()):
                continue
            owner = _owner(el)
            what = f"SPEC-OBJECT {owner.get('IDENTIFIER')}" if owner is not None else "value"
            problem = self._value_problem(el, name, defs)
            if problem:
                self.warn(el, f"{what}: <{name}> {problem}: value skipped")
                self.remove(el)

    def _value_problem(self, el, name: str, defs) -> str | None:
        kind = name[len("ATTRIBUTE-VALUE-"):]
        if kind not in KINDS:
            return "is not a ReqIF 1.2 value"
        ref = ref_text(el, "DEFINITION")
        if ref is None:
            return "has no <DEFINITION> reference"
        definition = defs.get(ref)
        if definition is None or local(definition) != f"ATTRIBUTE-DEFINITION-{kind}":
            return f"refers to {ref!r}, which is no ATTRIBUTE-DEFINITION-{kind} of this file"
        if kind == "XHTML":
            return None if child(el, "THE-VALUE") is not None else "has no <THE-VALUE>"
        if kind == "ENUMERATION":
            box = child(el, "VALUES")
            for r in list(box) if box is not None else []:
                if self.target((r.text or "").strip(), "ENUM-VALUE") is None:
                    self.warn(r, f"enumeration value {r.text!r} is no ENUM-VALUE of this file: "
                                 "skipped")
                    box.remove(r)
            return None
        value = el.get("THE-VALUE")
        if value is None:
            return "has no THE-VALUE attribute"
        if not _parses(kind, value):
            return f"THE-VALUE {value!r} is not a valid {kind.lower()}"
        return None

    def links(self) -> None:
        for el in list(self.root.iter()):
            name = local(el)
            if name == "SPEC-RELATION" and el.getparent() is not None:
                ends = [ref_text(el, "SOURCE"), ref_text(el, "TARGET")]
                rtype = ref_text(el, "TYPE")
                bad = [r for r in ends if self.target(r, "SPEC-OBJECT") is None]
                if bad or self.target(rtype, "SPEC-RELATION-TYPE") is None:
                    what = (f"object {bad[0]!r} is unknown" if bad
                            else f"relation type {rtype!r} is unknown")
                    self.warn(el, f"SPEC-RELATION {el.get('IDENTIFIER')}: {what}: skipped",
                              "relations with an unknown end or type")
                    self.remove(el)
        for el in list(self.root.iter()):
            if local(el) == "SPEC-HIERARCHY" and el.getparent() is not None:
                ref = ref_text(el, "OBJECT")
                if self.target(ref, "SPEC-OBJECT") is None or not _attached(self.ids[ref]):
                    self.warn(el, f"SPEC-HIERARCHY {el.get('IDENTIFIER')}: object {ref!r} is "
                                  "unknown or skipped: its children move up")
                    _lift(el)
        for el in list(self.root.iter()):
            if local(el) == "SPEC-HIERARCHY" and not el.get("IDENTIFIER"):
                el.set("IDENTIFIER", "_fgs_sh_" + str(el.sourceline or id(el)))


def _attached(el) -> bool:
    """``el`` is still in the tree (not under a removed element)."""
    top = el
    while top.getparent() is not None:
        top = top.getparent()
    return local(top) == "REQ-IF"


def _owner(el):
    return next((a for a in el.iterancestors() if local(a) in ("SPEC-OBJECT", "SPEC-RELATION",
                                                               "SPECIFICATION")), None)


def _parses(kind: str, value: str) -> bool:
    text = value.strip()
    try:
        if kind == "INTEGER":
            int(text)
        elif kind == "REAL":
            float(text)
        elif kind == "BOOLEAN":
            return text.lower() in ("true", "false", "1", "0")
        elif kind == "DATE":
            return bool(_DATE.match(text))
    except ValueError:
        return False
    return True


def _drop_keeping_tail(node) -> None:
    parent, tail = node.getparent(), node.tail or ""
    if parent is None:
        return
    prev = node.getprevious()
    if prev is not None:
        prev.tail = (prev.tail or "") + tail
    else:
        parent.text = (parent.text or "") + tail
    parent.remove(node)


def _drop_default_value(definition) -> None:
    """Default values are not imported; a malformed one must not stop the read."""
    d = child(definition, "DEFAULT-VALUE")
    if d is not None:
        definition.remove(d)


def _lift(node) -> None:
    parent = node.getparent()
    kids = child(node, "CHILDREN")
    at = parent.index(node)
    parent.remove(node)
    for i, k in enumerate(list(kids) if kids is not None else []):
        parent.insert(at + i, k)


def repair(root, issue) -> Repairs:
    """Repair the ReqIF tree ``root`` in place; ``issue(element, message, severity)`` makes a
    located :class:`Issue`. Returns the warnings and skip counts."""
    r = _Repair(root, issue)
    r.normalise()
    r.identifiers()
    r.datatypes()
    r.objects()
    r.values()
    r.links()
    return r.out
