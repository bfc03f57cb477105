"""SPEC-OBJECTs of ReqIF documents -> requirement (and science-objective) records.

For each SPEC-OBJECT of a type the mapping imports: a heading (a heading type, or a
heading attribute and no statement) only shapes the hierarchy; anything else needs the id
attribute (else a located error) and a statement (else it is skipped with a warning).

* id: the mapped attribute; an id that is not a valid fgs-verify id is sanitised when the
  mapping allows it (upper case, every run of other characters -> ``-``, the mapping's
  ``id_prefix`` when it still does not start with a letter or has no ``-``: ``42`` ->
  ``REQ-42``, ``req_7`` -> ``REQ-7``), its original kept as ``attributes["original id"]``;
  else it is rejected. Duplicates (after sanitising) are errors naming both places.
* title: the mapped attribute, else the heading attribute (a DOORS object with both a
  heading and a text), else the statement's first sentence (<= 80 characters).
* parents: the mapped parent relations (in document order), then the nearest requirement
  above the object in each SPECIFICATION tree.
* criteria: the mapped attribute holding criteria as JSON (what ``export reqif`` writes);
  without criteria a requirement is a ``draft``.
* every other attribute (not in ``drop``) under ``attributes``, by LONG-NAME (one that
  ``export reqif`` writes itself, e.g. DOORS' bare ``ReqIF.ForeignID`` beside the
  ``Object Identifier`` used as id, as ``NAME (source)``).
"""

from __future__ import annotations

import json
import re
from collections import Counter
from dataclasses import dataclass, field

from pydantic import ValidationError

from ..errors import Issue, SpecError
from ..verify.schema import ID_PATTERN, Criterion, ObjectivesFile, RequirementSpec
from .mapping import MappingProfile
from .reqif_read import ReqIFDocument
from .reqif_values import REQUIREMENT_NAMES
from .reqif_values_in import Value, is_empty, object_values
from .xhtml import normalize_line, normalize_text

_METHODS = ("analysis", "test", "inspection", "demonstration")
_STATUSES = ("draft", "proposed", "approved", "deprecated")


@dataclass
class Record:
    """One imported requirement or objective (``data`` in YAML key order)."""

    kind: str                          # "requirement" | "objective"
    id: str
    data: dict
    where: Issue                       # location of the SPEC-OBJECT (message unused)
    defaulted: set[str] = field(default_factory=set)   # keys not given by the source
    parents: list[str] = field(default_factory=list)


@dataclass
class ImportResult:
    """What an import found: records, warnings, counts of what it skipped and why."""

    requirements: list[Record] = field(default_factory=list)
    objectives: list[Record] = field(default_factory=list)
    warnings: list[Issue] = field(default_factory=list)
    skipped: Counter = field(default_factory=Counter)
    type_counts: Counter = field(default_factory=Counter)
    sanitized: list[tuple[str, str]] = field(default_factory=list)


def sanitize_id(raw: str, mapping: MappingProfile) -> str | None:
    """A valid id for ``raw`` under the mapping's rule, or None when there is none."""
    if re.fullmatch(ID_PATTERN, raw):
        return raw
    if not mapping.sanitize_ids:
        return None
    s = re.sub(r"[^A-Z0-9]+", "-", raw.upper()).strip("-")
    if not re.fullmatch(ID_PATTERN, s):
        s = mapping.id_prefix + s
    return s if re.fullmatch(ID_PATTERN, s) else None


def derived_title(statement: str, limit: int = 80) -> str:
    """The statement's first sentence, cut at a word boundary to ``limit`` characters."""
    first = normalize_line(re.split(r"(?<=[.!?])\s|\n", statement.strip(), maxsplit=1)[0])
    if len(first) <= limit:
        return first
    cut = first[:limit - 1].rsplit(" ", 1)[0].rstrip(",;:")
    return (cut or first[:limit - 1]) + "…"


class _Object:
    """Field lookups on one object's values, remembering which attributes were used."""

    def __init__(self, values: list[Value], mapping: MappingProfile):
        self.values, self.mapping, self.used = values, mapping, set()
        self.by_name: dict[str, Value] = {}
        for v in values:                      # names match case-insensitively; first wins
            self.by_name.setdefault(v.name.casefold(), v)

    def take(self, fld: str) -> Value | None:
        for name in self.mapping.names(fld):
            v = self.by_name.get(name.casefold())
            if v is not None and not is_empty(v.value):
                self.used.add(v.name)
                return v
        return None

    def rest(self) -> dict:
        """The attributes no field used (an export would write a name of its own, e.g. a
        second ``ReqIF.ForeignID``, as ``NAME (source)``: re-exports stay stable)."""
        drop = {d.casefold() for d in self.mapping.drop}
        return {(f"{v.name} (source)" if v.name in REQUIREMENT_NAMES else v.name): v.value
                for v in self.values if v.name not in self.used
                and v.name.casefold() not in drop and not is_empty(v.value)}


def _text(v: Value | None, one_line: bool = False) -> str:
    if v is None:
        return ""
    text = v.value if isinstance(v.value, str) else (", ".join(map(str, v.value))
                                                     if isinstance(v.value, list)
                                                     else str(v.value))
    return normalize_line(text) if one_line else normalize_text(text)


def _choice(o: _Object, fld: str, allowed, doc, result: ImportResult) -> str | None:
    v = o.take(fld)
    if v is None:
        return None
    raw = _text(v, one_line=True)
    mapped = o.mapping.map_value(fld, raw) or (raw.lower() if raw.lower() in allowed else None)
    if mapped not in allowed:
        o.used.discard(v.name)       # kept under attributes
        result.warnings.append(doc.issue(v.element, f"{v.name} {raw!r} is not a {fld} "
                                                    f"({', '.join(allowed)}); map it under "
                                                    f"values.{fld} in a --mapping file",
                                         "warning"))
        return None
    return mapped


def _criteria(o: _Object, doc, issues: list[Issue]) -> list[dict]:
    v = o.take("criteria")
    if v is None:
        return []
    try:
        items = json.loads(v.value) if isinstance(v.value, str) else None
        if not isinstance(items, list):
            raise ValueError("expected a JSON list of criteria")
        for item in items:
            Criterion.model_validate(item)
    except (ValueError, ValidationError) as exc:
        issues.append(doc.issue(v.element, f"{v.name}: not a list of criteria: "
                                           f"{str(exc).splitlines()[0]}"))
        return []
    return items


def _tags(o: _Object) -> list[str]:
    v = o.take("tags")
    if v is None:
        return []
    items = v.value if isinstance(v.value, list) else str(v.value).split(",")
    return [t for t in (normalize_line(str(x)) for x in items) if t]


def _record(doc: ReqIFDocument, obj, o: _Object, result: ImportResult,
            issues: list[Issue]) -> Record | None:
    m = o.mapping
    where = doc.issue(obj.xml_node, "")
    id_v = o.take("id")
    if id_v is None:
        issues.append(doc.issue(obj.xml_node, f"SPEC-OBJECT {obj.identifier} has no id: none "
                                              f"of the attributes {m.names('id')} is set "
                                              "(name the id attribute under fields.id in a "
                                              "--mapping file)"))
        return None
    raw = _text(id_v, one_line=True)
    rid = sanitize_id(raw, m)
    if rid is None:
        issues.append(doc.issue(id_v.element, f"{id_v.name} {raw!r} is not a valid id "
                                              "(upper-case words joined by '-', e.g. "
                                              "GB-FGS-010) and sanitize_ids is off"))
        return None
    kind_v = _choice(o, "kind", ("objective", "requirement"), doc, result) or "requirement"
    statement = _text(o.take("statement"))
    title = _text(o.take("title") or o.take("heading"), one_line=True)
    if kind_v == "objective":
        data = {"id": rid, "title": title or rid}
        if statement:
            data["statement"] = statement
        return Record("objective", rid, data, where)
    if not statement:
        result.warnings.append(doc.issue(obj.xml_node, f"SPEC-OBJECT {obj.identifier} "
                                                       f"({rid}) has no statement: skipped",
                                         "warning"))
        result.skipped["objects without a statement"] += 1
        return None
    data: dict = {"id": rid, "title": title or derived_title(statement),
                  "statement": statement}
    defaulted = set() if title else {"title"}
    for fld in ("rationale", "source"):
        text = _text(o.take(fld), one_line=fld == "source")
        if text:
            data[fld] = text
    method = _choice(o, "method", _METHODS, doc, result)
    status = _choice(o, "status", _STATUSES, doc, result)
    tags, criteria, notes = _tags(o), _criteria(o, doc, issues), _text(o.take("notes"))
    data["method"] = method or m.defaults.method
    if method is None:
        defaulted.add("method")
    data["status"] = (status or m.defaults.status) if criteria else "draft"
    if tags:
        data["tags"] = tags
    if criteria:
        data["criteria"] = criteria
    if notes:
        data["notes"] = notes
    attributes = o.rest()
    if rid != raw:
        attributes["original id"] = raw
        result.sanitized.append((raw, rid))
    if attributes:
        data["attributes"] = attributes
    return Record("requirement", rid, data, where, defaulted)


def _collect(doc: ReqIFDocument, mapping: MappingProfile, result: ImportResult,
             issues: list[Issue], records: dict) -> None:
    content = doc.bundle.core_content.req_if_content if doc.bundle.core_content else None
    if content is None:
        return
    types = {t.identifier: t for t in content.spec_types or []}
    datatypes = {d.identifier: d for d in content.data_types or []}
    for obj in content.spec_objects or []:
        spec_type = types.get(obj.spec_object_type)
        type_name = (spec_type.long_name or spec_type.identifier) if spec_type else "?"
        result.type_counts[type_name] += 1
        if spec_type is None:
            issues.append(doc.issue(obj.xml_node, f"SPEC-OBJECT {obj.identifier} has the "
                                                  f"unknown type {obj.spec_object_type!r}"))
            continue
        if not mapping.imports_type(type_name):
            result.skipped[f"objects of type {type_name!r} (not imported by the mapping)"] += 1
            continue
        o = _Object(object_values(doc, obj, spec_type, datatypes, issues), mapping)
        if mapping.is_heading_type(type_name) or (o.take("heading") and not o.take("statement")):
            result.skipped["headings"] += 1
            continue
        rec = _record(doc, obj, o, result, issues)
        if rec is None:
            continue
        first = next((r for r in records.values() if r.id == rec.id), None)
        if first is not None:
            issues.append(Issue(rec.where.path, rec.where.line, rec.where.col,
                                f"duplicate id {rec.id!r}: also at {first.where.path}:"
                                f"{first.where.line}:{first.where.col}"))
            continue
        records[(doc.label, obj.identifier)] = rec


def _link(records: dict, child_key, parent_key) -> None:
    child, parent = records.get(child_key), records.get(parent_key)
    if child is not None and parent is not None and parent is not child \
            and parent.id not in child.parents:
        child.parents.append(parent.id)


def _parents(doc: ReqIFDocument, mapping: MappingProfile, records: dict,
             result: ImportResult) -> None:
    content = doc.bundle.core_content.req_if_content if doc.bundle.core_content else None
    if content is None:
        return
    rel_types = {t.identifier: (t.long_name or t.identifier) for t in content.spec_types or []}
    for rel in content.spec_relations or []:
        name = rel_types.get(rel.relation_type_ref, rel.relation_type_ref)
        rule = mapping.relation_rule(name)
        if rule is None:
            result.skipped[f"relations of type {name!r} (not parent links in the mapping)"] += 1
            continue
        src, dst = (doc.label, rel.source), (doc.label, rel.target)
        _link(records, *((src, dst) if rule.source_is == "child" else (dst, src)))
    if not mapping.hierarchy_parents:
        return

    def walk(nodes, above) -> None:
        for node in nodes or []:
            key = (doc.label, node.spec_object)
            if key in records and above is not None:
                _link(records, key, above)
            walk(node.children, key if key in records else above)

    for spec in content.specifications or []:
        walk(spec.children, None)


def _check_cycles(records: list[Record], issues: list[Issue]) -> None:
    graph = {r.id: r for r in records}
    state: dict[str, int] = {}

    def visit(rid: str, stack: list[str]) -> None:
        state[rid] = 1
        for p in graph[rid].parents:
            if state.get(p) == 1:
                w = graph[rid].where
                cycle = " -> ".join(stack[stack.index(p):] + [rid, p])
                issues.append(Issue(w.path, w.line, w.col, f"parent cycle: {cycle}"))
            elif state.get(p) is None and p in graph:
                visit(p, stack + [rid])
        state[rid] = 2

    for rid in graph:
        if rid not in state:
            visit(rid, [])


def _validate(rec: Record, issues: list[Issue]) -> None:
    model = RequirementSpec if rec.kind == "requirement" else None
    try:
        if model is not None:
            model.model_validate(rec.data)
        else:
            ObjectivesFile.model_validate({"objectives": [rec.data]})
    except ValidationError as exc:
        for err in exc.errors(include_url=False):
            loc = ".".join(str(p) for p in err["loc"])
            issues.append(Issue(rec.where.path, rec.where.line, rec.where.col,
                                f"{rec.id}: field {loc}: {err['msg']}"))


def import_documents(docs: list[ReqIFDocument], mapping: MappingProfile) -> ImportResult:
    """Map the documents' SPEC-OBJECTs to records; raise :class:`SpecError` on errors
    (every problem at once) or when no requirement was found (saying why)."""
    result, issues, records = ImportResult(), [], {}
    for doc in docs:
        _collect(doc, mapping, result, issues, records)
    for doc in docs:
        _parents(doc, mapping, records, result)
    recs = list(records.values())
    for rec in recs:
        if rec.parents:
            rec.data = _with_parents(rec.data, rec.parents)
    _check_cycles(recs, issues)
    for rec in recs:
        _validate(rec, issues)
    if issues:
        raise SpecError(issues + result.warnings)
    result.requirements = [r for r in recs if r.kind == "requirement"]
    result.objectives = [r for r in recs if r.kind == "objective"]
    if not result.requirements:
        raise SpecError(result.warnings + [_why_empty(docs, result, mapping)])
    return result


def _with_parents(data: dict, parents: list[str]) -> dict:
    """``data`` with ``parents`` placed after the statement / source fields."""
    out, placed = {}, False
    for key, value in data.items():
        if not placed and key in ("method", "status", "tags", "criteria", "notes",
                                  "attributes"):
            out["parents"], placed = list(parents), True
        out[key] = value
    if not placed:
        out["parents"] = list(parents)
    return out


def _why_empty(docs, result: ImportResult, mapping: MappingProfile) -> Issue:
    label = docs[0].label if docs else "?"
    if not result.type_counts:
        why = "it holds no SPEC-OBJECT"
    else:
        found = ", ".join(f"{n} of type {t!r}" for t, n in sorted(result.type_counts.items()))
        skipped = "; ".join(f"{n} {what}" for what, n in sorted(result.skipped.items()))
        why = (f"found {found}; skipped: {skipped or 'none'} (profile {mapping.name}: "
               f"types {mapping.types}, excluded {mapping.exclude_types}, headings "
               f"{mapping.heading_types}; choose another --profile or a --mapping file)")
    return Issue(label, 0, 0, f"no requirement imported: {why}")
