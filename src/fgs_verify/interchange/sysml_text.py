"""Lexical pieces of SysML v2 textual notation shared by the export and its tests: quoted
names, string literals, doc comments, and the ISQ / SI typing of a threshold.

Names and strings escape ``\\`` and the quote (the OMG grammar's escapes, which
``longeron`` reads back); a doc comment cannot hold ``*/`` (written ``* /``) and loses the
leading ``*`` and indentation of its lines (what every SysML v2 reader strips), so the
export carries a statement that would not come back verbatim in its metadata as well.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from decimal import Decimal

_NUMBER = re.compile(r"^\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(.*?)\s*$")


def name(text: str) -> str:
    """``text`` as a SysML v2 name: a basic name as is, anything else quoted."""
    if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", text) and text not in _KEYWORDS:
        return text
    return "'" + text.replace("\\", "\\\\").replace("'", "\\'") + "'"


def string(text: str) -> str:
    """A SysML v2 string literal (``"..."``) of ``text``; line breaks as ``\\n``."""
    return '"' + (text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
                  .replace("\r", "\\r").replace("\t", "\\t")) + '"'


def doc_body(text: str) -> str:
    """The body of ``doc /* ... */`` for ``text``."""
    return text.replace("*/", "* /")


def doc_reads_back(text: str) -> str:
    """What a SysML v2 reader makes of :func:`doc_body` (longeron's rule: each line stripped
    of white space and leading ``*``)."""
    body = doc_body(text).strip()
    return "\n".join(line.strip().lstrip("*").strip() for line in body.splitlines()).strip()


@dataclass(frozen=True)
class Typed:
    """How a threshold is written: the attribute type and the value expression."""

    type: str            # e.g. "AngularMeasureValue", "Real"
    expr: str            # e.g. "0.03 [arcsec]", "0.85"
    library: str         # the standard-library package declaring ``type``


#: threshold unit -> (SysML unit, quantity type, its OMG library package, factor to that unit)
UNITS: dict[str, tuple[str, str, str, str]] = {
    "arcsec": ("arcsec", "AngularMeasureValue", "ISQSpaceTime", "1"),
    "mas": ("arcsec", "AngularMeasureValue", "ISQSpaceTime", "0.001"),
    "arcmin": ("arcmin", "AngularMeasureValue", "ISQSpaceTime", "1"),
    "deg": ("'°'", "AngularMeasureValue", "ISQSpaceTime", "1"),
    "rad": ("rad", "AngularMeasureValue", "ISQSpaceTime", "1"),
    "mrad": ("rad", "AngularMeasureValue", "ISQSpaceTime", "0.001"),
    "urad": ("rad", "AngularMeasureValue", "ISQSpaceTime", "0.000001"),
    "deg2": ("'°'^2", "SolidAngularMeasureValue", "ISQSpaceTime", "1"),
    "sr": ("sr", "SolidAngularMeasureValue", "ISQSpaceTime", "1"),
    "nm": ("nm", "LengthValue", "ISQBase", "1"),
    "um": ("m", "LengthValue", "ISQBase", "0.000001"),
    "mm": ("mm", "LengthValue", "ISQBase", "1"),
    "m": ("m", "LengthValue", "ISQBase", "1"),
    "s": ("s", "DurationValue", "ISQBase", "1"),
    "ms": ("s", "DurationValue", "ISQBase", "0.001"),
    "min": ("s", "DurationValue", "ISQBase", "60"),
    "h": ("s", "DurationValue", "ISQBase", "3600"),
    "Hz": ("Hz", "FrequencyValue", "ISQSpaceTime", "1"),
    "kHz": ("Hz", "FrequencyValue", "ISQSpaceTime", "1000"),
}


def typed_threshold(threshold: str) -> Typed | None:
    """The SysML v2 typing of a threshold (``"0.03 arcsec"`` -> ``AngularMeasureValue``,
    ``0.03 [arcsec]``; ``"30 mas"`` -> ``0.030 [arcsec]``; ``"0.85"`` -> ``Real``), or None
    for a unit the table does not know."""
    m = _NUMBER.match(str(threshold))
    if m is None:
        return None
    number, unit = m.group(1), m.group(2)
    if not unit:
        return Typed("Real", _decimal(Decimal(number)), "ScalarValues")
    if unit not in UNITS:
        return None
    symbol, qtype, library, factor = UNITS[unit]
    value = Decimal(number) * Decimal(factor)
    return Typed(qtype, f"{_decimal(value)} [{symbol}]", library)


def _decimal(value: Decimal) -> str:
    return format(value.normalize(), "f")


#: Reserved words of the SysML v2 textual notation (a name equal to one is quoted).
_KEYWORDS = frozenset("""about abstract accept action actor after alias all allocate allocation
analysis and as assert assign assume at attribute bind binding by calc case comment concern
connect connection constant constraint crosses decide def default defined dependency derived
do doc else end entry enum event exhibit exit expose false filter first flow for fork frame
from hastype if implies import in include individual inout interface istype item join language
library locale loop merge message meta metadata new nonunique not null objective occurrence of
or ordered out package parallel part perform port private protected public readonly redefines
ref references render rendering rep require requirement return satisfy send snapshot
specializes stakeholder standard state subject subsets succession terminate then timeslice to
transition true until use variant variation verification verify via view viewpoint when while
xor""".split())
