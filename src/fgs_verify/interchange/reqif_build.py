"""Building blocks of a ReqIF document with the ``reqif`` library: deterministic
identifiers, data types, attribute definitions and attribute values.

Identifiers are ``xsd:ID`` (an NCName). Those of fgs-verify objects are made from the ids
(``[A-Z0-9-]``, already NCName characters) joined by ``.``, which ids never contain, so
they are unique and the same on every export: ``_REQ.GB-FGS-010``,
``_PARENT.GB-FGS-010.SCI-WL-01``. Free text (attribute names, tags) is sanitised and
suffixed with 8 hex digits of its sha1: ``_AD.REQ.X.Created-On.1f0c2a9e``.
"""

from __future__ import annotations

import hashlib
import math
import re
from dataclasses import dataclass, field

from reqif.models.reqif_data_type import (
    ReqIFDataTypeDefinitionBoolean,
    ReqIFDataTypeDefinitionDateIdentifier,
    ReqIFDataTypeDefinitionEnumeration,
    ReqIFDataTypeDefinitionInteger,
    ReqIFDataTypeDefinitionReal,
    ReqIFDataTypeDefinitionString,
    ReqIFDataTypeDefinitionXHTML,
    ReqIFEnumValue,
)
from reqif.models.reqif_spec_object import SpecObjectAttribute
from reqif.models.reqif_spec_object_type import SpecAttributeDefinition
from reqif.models.reqif_types import SpecObjectAttributeType as T

from .xhtml import text_to_xhtml

_UNSAFE = re.compile(r"[^A-Za-z0-9_.-]+")

#: Kinds of attribute value and their ReqIF type.
KINDS = {"string": T.STRING, "xhtml": T.XHTML, "integer": T.INTEGER, "real": T.REAL,
         "boolean": T.BOOLEAN, "date": T.DATE, "enum": T.ENUMERATION}
_PLAIN_TYPES = {"string": "_DT.STRING", "xhtml": "_DT.XHTML", "integer": "_DT.INTEGER",
                "real": "_DT.REAL", "boolean": "_DT.BOOLEAN", "date": "_DT.DATE"}


def ident(*parts: str) -> str:
    """``_A.B.C`` from id-like parts (upper-case ids, fixed words)."""
    return "_" + ".".join(parts)


def text_ident(prefix: str, text: str) -> str:
    """A stable identifier for free text: sanitised, shortened, plus 8 hex of its sha1."""
    safe = _UNSAFE.sub("-", text).strip("-.")[:40] or "x"
    return f"_{prefix}.{safe}.{hashlib.sha1(text.encode('utf-8')).hexdigest()[:8]}"


def real_text(value: float) -> str:
    """An ``xsd:double`` lexical form (``NaN``, ``INF``, ``-INF`` for non-finite values)."""
    if math.isnan(value):
        return "NaN"
    if math.isinf(value):
        return "INF" if value > 0 else "-INF"
    return repr(float(value))


def plain_datatypes(last_change: str) -> list:
    """The non-enumerated data types every export declares."""
    return [
        ReqIFDataTypeDefinitionString(identifier="_DT.STRING", last_change=last_change,
                                      long_name="fgs-verify string", max_length="1000000"),
        ReqIFDataTypeDefinitionXHTML(identifier="_DT.XHTML", last_change=last_change,
                                     long_name="fgs-verify formatted text",
                                     is_self_closed=True),
        ReqIFDataTypeDefinitionInteger(identifier="_DT.INTEGER", last_change=last_change,
                                       long_name="fgs-verify integer",
                                       min_value="-9223372036854775808",
                                       max_value="9223372036854775807"),
        ReqIFDataTypeDefinitionReal(identifier="_DT.REAL", last_change=last_change,
                                    long_name="fgs-verify real", accuracy=17,
                                    min_value="-1.7976931348623157e+308",
                                    max_value="1.7976931348623157e+308",
                                    is_self_closed=True),
        ReqIFDataTypeDefinitionBoolean(identifier="_DT.BOOLEAN", last_change=last_change,
                                       long_name="fgs-verify boolean"),
        ReqIFDataTypeDefinitionDateIdentifier(identifier="_DT.DATE", last_change=last_change,
                                              long_name="fgs-verify date"),
    ]


def enum_datatype(key: str, values: list[str], last_change: str, long_name: str):
    """An enumeration ``_DT.<key>`` whose values are ``values`` (in that order)."""
    return ReqIFDataTypeDefinitionEnumeration(
        identifier=f"_DT.{key}", last_change=last_change, long_name=long_name,
        values=[ReqIFEnumValue(identifier=enum_value_ident(key, v), key=str(i),
                               long_name=v, other_content="", last_change=last_change)
                for i, v in enumerate(values)])


def enum_value_ident(key: str, value: str) -> str:
    """The identifier of enumeration value ``value`` of ``_DT.<key>``."""
    if re.fullmatch(r"[a-z0-9_]+", value):
        return f"_EV.{key}.{value}"
    return text_ident(f"EV.{key}", value)


@dataclass
class TypeBuilder:
    """Attribute definitions of one SPEC-OBJECT-TYPE, created in first-use order.

    ``define(name, kind, datatype)`` returns the definition identifier; ``value(...)``
    makes an attribute value of a defined attribute.
    """

    prefix: str                      # e.g. "REQ": definitions are _AD.REQ.<name>
    last_change: str
    definitions: dict[tuple[str, str], SpecAttributeDefinition] = field(default_factory=dict)

    def define(self, name: str, kind: str, datatype: str | None = None, *,
               multi: bool | None = None, extra: bool = False) -> str:
        key = (name, kind)
        if key not in self.definitions:
            if extra:
                identifier = text_ident(f"AD.{self.prefix}.X", f"{name}\x00{kind}")
            else:
                identifier = ident("AD", self.prefix, name)
            self.definitions[key] = SpecAttributeDefinition(
                attribute_type=KINDS[kind], identifier=identifier,
                datatype_definition=datatype or _PLAIN_TYPES[kind], long_name=name,
                last_change=self.last_change, multi_valued=multi)
        return self.definitions[key].identifier

    def value(self, name: str, kind: str, value) -> SpecObjectAttribute:
        """An attribute value; ``value`` is text (string, xhtml), a number, a bool, or for
        ``enum`` the list of enumeration-value identifiers."""
        ref = self.definitions[(name, kind)].identifier
        if kind == "xhtml":
            value = text_to_xhtml(value)
        elif kind == "boolean":
            value = "true" if value else "false"
        elif kind == "real":
            value = real_text(value)
        elif kind == "integer":
            value = str(int(value))
        return SpecObjectAttribute(attribute_type=KINDS[kind], definition_ref=ref,
                                   value=value)


def text_kind(text: str) -> str:
    """``string`` for a one-line text that an XML attribute keeps exactly, else ``xhtml``."""
    return "string" if not any(c in text for c in "\t\n\r") else "xhtml"

