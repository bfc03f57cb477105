"""The attribute values of an imported SPEC-OBJECT as plain Python values, by LONG-NAME.

STRING -> str (white space kept; a value with line breaks is normalised like XHTML),
XHTML -> plain text (:func:`~.xhtml.xhtml_to_text`), INTEGER -> int, REAL -> float,
BOOLEAN -> bool, DATE -> the ISO text, ENUMERATION -> the value's LONG-NAME (a list when the
attribute is MULTI-VALUED). A value that does not parse as its type is kept as text.
"""

from __future__ import annotations

from dataclasses import dataclass

from reqif.models.reqif_types import SpecObjectAttributeType as T

from ..spec.limits import MAX_STRING_CHARS
from .reqif_read import ReqIFDocument
from .reqif_repair import child
from .xhtml import normalize_text, xhtml_to_text


@dataclass(frozen=True)
class Value:
    """One attribute value of an object: its name, Python value and XML element."""

    name: str
    value: object
    element: object
    kind: str = ""       # the ReqIF value kind: "XHTML", "STRING", "ENUMERATION" ...
    chars: int = 0       # > 0: the text was this long, over MAX_STRING_CHARS, and is cut


#: Longest XHTML text content converted to plain text, characters: a longer value cannot
#: collapse under :data:`MAX_STRING_CHARS` in practice and is refused without rendering it.
MAX_XHTML_SOURCE_CHARS = 16 * MAX_STRING_CHARS


def _xhtml_source_chars(attr) -> int:
    if attr.attribute_type != T.XHTML or attr.xml_node is None:
        return 0
    node = child(attr.xml_node, "THE-VALUE")
    return sum(len(t) for t in node.itertext()) if node is not None else 0


def _bounded(value) -> tuple[object, int]:
    """``value`` cut to :data:`MAX_STRING_CHARS` (so what follows costs bounded time) and its
    length when it was longer, else 0."""
    if isinstance(value, str) and len(value) > MAX_STRING_CHARS:
        return value[:MAX_STRING_CHARS], len(value)
    if isinstance(value, list) and sum(len(str(x)) for x in value) > MAX_STRING_CHARS:
        return [str(x)[:MAX_STRING_CHARS] for x in value[:1]], sum(len(str(x)) for x in value)
    return value, 0


def _enum_names(attr, definition, datatypes) -> list[str]:
    dt = datatypes.get(definition.datatype_definition)
    table = getattr(dt, "values_map", {}) or {}
    out = []
    for ref in attr.value or []:
        ev = table.get(ref)
        out.append((ev.long_name or ev.key or ref) if ev is not None else ref)
    return out


def convert(attr, definition, datatypes):
    """The Python value of one ``SpecObjectAttribute``."""
    kind, raw = attr.attribute_type, attr.value
    if kind == T.XHTML:
        node = child(attr.xml_node, "THE-VALUE") if attr.xml_node is not None else None
        return xhtml_to_text(node) if node is not None else ""
    if kind == T.ENUMERATION:
        names = _enum_names(attr, definition, datatypes)
        if definition.multi_valued or len(names) > 1:
            return names
        return names[0] if names else None
    text = raw if isinstance(raw, str) else str(raw)
    try:
        if kind == T.INTEGER:
            return int(text.strip())
        if kind == T.REAL:
            return float(text.strip())
    except ValueError:
        return text
    if kind == T.BOOLEAN:
        low = text.strip().lower()
        return True if low in ("true", "1") else False if low in ("false", "0") else text
    if any(c in text for c in "\n\r\t"):
        return normalize_text(text)
    return text


def object_values(doc: ReqIFDocument, obj, spec_type, datatypes, issues: list) -> list[Value]:
    """Every attribute value of ``obj`` (``spec_type`` its ReqIFSpecObjectType)."""
    out: list[Value] = []
    seen: set[str] = set()
    table = spec_type.attribute_map if spec_type is not None else {}
    for attr in obj.attributes:
        definition = table.get(attr.definition_ref)
        if definition is None:
            issues.append(doc.issue(attr.xml_node, f"SPEC-OBJECT {obj.identifier}: attribute "
                                                   f"value refers to {attr.definition_ref!r}, "
                                                   "which is not an attribute of the object's "
                                                   "type: value skipped", "warning"))
            continue
        name = definition.long_name or definition.identifier
        if name in seen:   # two definitions with one LONG-NAME: keep both
            name = f"{name} ({definition.identifier})"
        seen.add(name)
        raw = _xhtml_source_chars(attr)
        value, chars = ("", raw) if raw > MAX_XHTML_SOURCE_CHARS else \
            _bounded(convert(attr, definition, datatypes))
        out.append(Value(name, value, attr.xml_node, attr.attribute_type.name, chars))
    return out


def is_empty(value) -> bool:
    return value is None or value == "" or value == []
