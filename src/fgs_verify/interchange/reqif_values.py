"""Attribute values of the exported SPEC-OBJECTs (see :mod:`.reqif_export` for the list).

Texts: one-line fields (id, title, source, metric ...) are STRING attributes with white
space collapsed; statements, rationale, notes, descriptions are XHTML
(:func:`~.xhtml.text_to_xhtml`). Criteria travel as compact JSON in ``fgs.Criteria``
(one object per criterion, the YAML keys), which the import turns back into criteria.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field

from .reqif_build import TypeBuilder, enum_datatype, enum_value_ident, text_ident, text_kind
from .xhtml import bad_xml_character, normalize_line, normalize_text

#: Attribute names the exporter writes on requirements (an ``attributes`` entry with one of
#: these names is not exported: the field it would shadow wins).
REQUIREMENT_NAMES = ("ReqIF.ForeignID", "ReqIF.Name", "ReqIF.ChapterName", "ReqIF.Text",
                     "fgs.Kind", "fgs.Rationale", "fgs.Source", "fgs.Notes", "fgs.Method",
                     "fgs.SpecStatus", "fgs.Tags", "fgs.Criteria", "fgs.VerificationStatus",
                     "fgs.Verdicts", "fgs.ResultsDigest")
#: Attributes that carry results: outputs of ``run``, never imported as inputs.
RESULT_NAMES = ("fgs.VerificationStatus", "fgs.Verdicts", "fgs.ResultsDigest", "fgs.Verdict",
                "fgs.Value", "fgs.Unit", "fgs.Threshold", "fgs.Margin", "fgs.MarginPercent",
                "fgs.Reason")


def _check_text(text: str, where: str) -> str:
    bad = bad_xml_character(text)
    if bad is not None:
        raise ValueError(f"{where} holds the character {bad!r}, which XML cannot carry")
    return text


def criteria_json(criteria) -> str:
    """Compact JSON of a requirement's criteria: every field that is not at its default,
    ``id``, ``metric``, ``operator`` and ``threshold`` first."""
    out = [c.model_dump(mode="json", exclude_defaults=True) for c in criteria]
    return json.dumps(out, ensure_ascii=False, separators=(",", ":"))


def _put(t: TypeBuilder, out: list, name: str, kind: str, value, datatype=None,
         multi=None) -> None:
    t.define(name, kind, datatype, multi=multi)
    out.append(t.value(name, kind, value))


def _text(t: TypeBuilder, out: list, name: str, text: str, *, one_line: bool = False) -> None:
    """A text attribute, left out when it is empty once normalised (NBSP is content)."""
    _check_text(text, name)
    value = normalize_line(text) if one_line else normalize_text(text)
    if value:
        _put(t, out, name, "string" if one_line else "xhtml", value)


def _tag_list(tags) -> list[str]:
    return [t for t in (normalize_line(x) for x in tags) if t]


def _fmt(v) -> str:
    return "no value" if v is None else f"{v:.6g}"


def verdict_summary(rid: str, result: dict, matrix: list[dict]) -> str:
    """One line per requirement: each criterion's status and its cases' verdicts, values
    and margins, from a results document's requirement record and trace matrix."""
    parts = []
    for crit in result.get("criteria", []):
        rows = [m for m in matrix if m.get("requirement") == rid
                and m.get("criterion") == crit["id"] and m.get("case")]
        cases = []
        for m in rows:
            margin = ("" if m.get("margin_pct") is None
                      else f", margin {m['margin_pct']:+.2f} %")
            unit = f" {m['unit']}" if m.get("unit") else ""
            cases.append(f"{m['case']} {m['verdict']}: {_fmt(m.get('value'))}{unit} "
                         f"vs {m.get('operator')} {m.get('threshold')}{margin}")
        parts.append(f"{crit['id']}: {crit['status']}" + (f" [{'; '.join(cases)}]"
                                                            if cases else " [no case]"))
    return " | ".join(parts) if parts else "no criteria"


def requirement_values(t: TypeBuilder, ev, *, kind: str, ident: str, title: str,
                       statement: str, spec=None, result=None, matrix=(), digest=None,
                       document=None) -> list:
    """Attribute values of an objective (``spec`` None) or a requirement."""
    out: list = []
    _put(t, out, "ReqIF.ForeignID", "string", ident)
    _text(t, out, "ReqIF.Name", title, one_line=True)
    _text(t, out, "ReqIF.Text", statement)
    _put(t, out, "fgs.Kind", "enum", ev("KIND", [kind]), "_DT.KIND", multi=False)
    if spec is not None:
        _text(t, out, "fgs.Rationale", spec.rationale)
        _text(t, out, "fgs.Source", spec.source, one_line=True)
        _text(t, out, "fgs.Notes", spec.notes)
        _put(t, out, "fgs.Method", "enum", ev("METHOD", [spec.method]), "_DT.METHOD",
             multi=False)
        _put(t, out, "fgs.SpecStatus", "enum", ev("SPECSTATUS", [spec.status]),
             "_DT.SPECSTATUS", multi=False)
        if _tag_list(spec.tags):
            _put(t, out, "fgs.Tags", "enum", ev("TAGS", _tag_list(spec.tags)), "_DT.TAGS",
                 multi=True)
        if spec.criteria:
            _put(t, out, "fgs.Criteria", "string", _check_text(criteria_json(spec.criteria),
                                                                "fgs.Criteria"))
    if result is not None:
        _put(t, out, "fgs.VerificationStatus", "enum", ev("VSTATUS", [result["status"]]),
             "_DT.VSTATUS", multi=False)
        _put(t, out, "fgs.Verdicts", "string", verdict_summary(ident, result, list(matrix)))
        if digest:
            _put(t, out, "fgs.ResultsDigest", "string", digest)
    return out


def _number(t: TypeBuilder, out: list, name: str, value) -> None:
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        _put(t, out, name, "real", float(value))


def case_values(t: TypeBuilder, ev, spec, result: dict | None, digest: str | None) -> list:
    """Attribute values of a verification case (with its results when given)."""
    out: list = []
    _put(t, out, "ReqIF.ForeignID", "string", spec.id)
    _text(t, out, "ReqIF.Name", spec.title, one_line=True)
    _text(t, out, "ReqIF.Text", spec.description)
    if spec.verifies:
        _put(t, out, "fgs.Verifies", "string", ", ".join(spec.verifies))
    _put(t, out, "fgs.Role", "enum", ev("ROLE", [spec.role]), "_DT.ROLE", multi=False)
    _text(t, out, "fgs.Metric", spec.metric, one_line=True)
    _put(t, out, "fgs.Statistic", "enum", ev("STATISTIC", [spec.statistic]), "_DT.STATISTIC",
         multi=False)
    _put(t, out, "fgs.Scenario", "string",
         json.dumps(spec.scenario.model_dump(mode="json"), sort_keys=True,
                    ensure_ascii=False, separators=(",", ":")))
    _text(t, out, "fgs.Assumptions", "\n".join(f"- {a}" for a in spec.assumptions))
    if _tag_list(spec.tags):
        _put(t, out, "fgs.Tags", "enum", ev("TAGS", _tag_list(spec.tags)), "_DT.TAGS",
             multi=True)
    if result is not None:
        _put(t, out, "fgs.Verdict", "enum", ev("VERDICT", [result["verdict"]]), "_DT.VERDICT",
             multi=False)
        _number(t, out, "fgs.Value", result.get("value"))
        _text(t, out, "fgs.Unit", result.get("unit") or "", one_line=True)
        if result.get("threshold_text"):
            _put(t, out, "fgs.Threshold", "string",
                 f"{result.get('operator')} {result['threshold_text']}")
        _number(t, out, "fgs.Margin", result.get("margin"))
        _number(t, out, "fgs.MarginPercent", result.get("margin_pct"))
        _text(t, out, "fgs.Reason", result.get("reason") or "", one_line=True)
        if digest:
            _put(t, out, "fgs.ResultsDigest", "string", digest)
    return out


def _value_kind(value) -> str | None:
    if value is None:
        return None
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, int):
        return "integer"
    if isinstance(value, float):
        return "real" if math.isfinite(value) else "string"
    if isinstance(value, str):
        return text_kind(value) if normalize_text(value) else None
    if isinstance(value, list) and all(isinstance(v, str) for v in value):
        return "enum"
    return "string"


@dataclass
class ExtraAttributes:
    """The ``attributes`` entries of the requirements, as extra attribute definitions."""

    last_change: str
    enum_values: dict[str, set[str]] = field(default_factory=dict)   # name -> values
    skipped: list[tuple[str, str]] = field(default_factory=list)     # (requirement, name)

    @classmethod
    def collect(cls, requirements, last_change: str) -> ExtraAttributes:
        self = cls(last_change)
        for r in sorted(requirements, key=lambda r: r.spec.id):
            for name, value in r.spec.attributes.items():
                if name in REQUIREMENT_NAMES:
                    self.skipped.append((r.spec.id, name))
                elif _value_kind(value) == "enum":
                    self.enum_values.setdefault(name, set()).update(value)
        return self

    @staticmethod
    def _key(name: str) -> str:
        return text_ident("X", name)[1:]

    @property
    def datatypes(self) -> list:
        return [enum_datatype(self._key(n), sorted(v), self.last_change, f"values of {n}")
                for n, v in sorted(self.enum_values.items())]

    def values(self, t: TypeBuilder, attributes: dict) -> list:
        out = []
        for name, value in attributes.items():
            kind = _value_kind(value)
            if name in REQUIREMENT_NAMES or kind is None:
                continue
            _check_text(name, "an attribute name")
            if kind == "enum":
                key = self._key(name)
                t.define(name, kind, f"_DT.{key}", multi=True, extra=True)
                value = [enum_value_ident(key, v) for v in value]
            else:
                t.define(name, kind, extra=True)
                if kind in ("string", "xhtml"):
                    if not isinstance(value, str):
                        value = json.dumps(value, ensure_ascii=False, sort_keys=True,
                                           default=str)
                    value = _check_text(value if kind == "string" else normalize_text(value),
                                        f"attribute {name!r}")
            out.append(t.value(name, kind, value))
        return out
