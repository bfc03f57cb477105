"""SPEC-OBJECTs of ReqIF documents -> requirement (and science-objective) records.

Lenient by default: what cannot be used is a located warning and is skipped; a file is
refused only when no requirement is left (saying how many objects were skipped for which
reason); ``strict`` turns every warning into an error. For each SPEC-OBJECT of a type the
mapping imports:

* an object with a statement is a requirement, even when it also has a heading (DOORS
  objects with both an ``Object Heading`` and an ``Object Text``); an object with only a
  heading (or of a heading type without a statement) is a section: it shapes the
  hierarchy, and the requirements under it keep its text as ``attributes["section"]``.
* statement: the mapped attribute, else (``statement_fallback``) the only XHTML attribute
  no field maps (a warning names it); none: skipped.
* id: the mapped attribute, else the IDENTIFIER / LONG-NAME (:mod:`.reqif_ids`, always with
  the mapping's prefix); one that is not a valid fgs-verify id is sanitised, its original
  kept as ``attributes["original id"]``. A second object with a taken id gets a stable
  suffix and a warning naming both places.
* title: the mapped attribute, else the heading attribute, else the statement's first
  sentence (<= 80 characters).
* parents: the mapped parent relations (in document order), then the nearest requirement
  above the object in each SPECIFICATION tree; a link that would close a cycle is dropped
  (warning).
* criteria: the mapped attribute holding criteria as JSON (what ``export reqif`` writes);
  without criteria a requirement is a ``draft``.
* every other attribute (not in ``drop``) under ``attributes``, by LONG-NAME (one that
  ``export reqif`` writes itself, e.g. DOORS' bare ``ReqIF.ForeignID`` beside the
  ``Object Identifier`` used as id, as ``NAME (source)``).
"""

from __future__ import annotations

import json
import re

from pydantic import ValidationError

from ..errors import Issue, SpecError
from ..spec.limits import MAX_SPEC_BYTES, MAX_STRING_CHARS
from ..verify.schema import Criterion, ObjectivesFile, RequirementSpec
from .mapping import MappingProfile
from .reqif_ids import fallback_id, sanitize_id, unique_id
from .reqif_read import ReqIFDocument
from .reqif_links import break_cycles, link_parents
from .reqif_result import ImportResult, Record
from .reqif_values import REQUIREMENT_NAMES
from .reqif_values_in import Value, is_empty, object_values
from .xhtml import normalize_line, normalize_text

_METHODS = ("analysis", "test", "inspection", "demonstration")
_STATUSES = ("draft", "proposed", "approved", "deprecated")

__all__ = ["ImportResult", "Record", "derived_title", "import_documents", "sanitize_id"]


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


def _criteria(o: _Object, doc, result: ImportResult) -> list[dict]:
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
        result.warn(doc.issue(v.element, ""), f"{v.name}: not a list of criteria: "
                                              f"{str(exc).splitlines()[0]}: criteria skipped")
        return []
    return items


def _tags(o: _Object) -> list[str]:
    v = o.take("tags")
    if v is None:
        return []
    items = v.value if isinstance(v.value, list) else str(v.value).split(",")
    return [t for t in (normalize_line(str(x)) for x in items) if t]


def _statement(doc, obj, o: _Object, result: ImportResult, heading: str) -> str:
    """The mapped statement, else the only XHTML attribute no field maps, else (an object
    without a heading) its DESC, title or LONG-NAME; a fallback is warned."""
    text = _text(o.take("statement"))
    if text or not o.mapping.statement_fallback:
        return text
    mapped = {n.casefold() for names in o.mapping.fields.values() for n in names}
    free = [v for v in o.values if v.kind == "XHTML" and v.name.casefold() not in mapped
            and v.name not in o.used and _text(v)]
    if len(free) == 1:
        o.used.add(free[0].name)
        what, text = repr(free[0].name), _text(free[0])
    else:      # the IG test cases name objects only (ReqIF.Name): the name is the text
        title = o.by_name.get(next((n.casefold() for n in o.mapping.names("title")
                                    if n.casefold() in o.by_name), ""))
        what, text = next(((w, t) for w, t in (
            ("its DESC", normalize_text(obj.description or "")),
            (f"its title {title.name!r}" if title else "", _text(title)),
            ("its LONG-NAME", normalize_text(obj.long_name or ""))) if t), ("", ""))
        if not text or len(free) > 1 or heading:
            return ""
    result.warn(doc.issue(obj.xml_node, ""),
                f"SPEC-OBJECT {obj.identifier}: no statement attribute "
                f"({', '.join(o.mapping.names('statement'))}); the text of {what} is taken "
                "as the statement (map the right attribute under fields.statement)")
    return text


def _object_id(doc, obj, o: _Object, result: ImportResult) -> tuple[str, str] | None:
    """``(id, raw)`` of an object, or None (warned, counted) when it has none."""
    m, where = o.mapping, doc.issue(obj.xml_node, "")
    id_v = o.take("id")
    if id_v is not None:
        raw = _text(id_v, one_line=True)
        rid = sanitize_id(raw, m)
        if rid is None:
            result.warn(doc.issue(id_v.element, ""),
                        f"SPEC-OBJECT {obj.identifier}: {id_v.name} {raw!r} is not a valid id "
                        "(upper-case words joined by '-', e.g. GB-FGS-010) and sanitize_ids "
                        "is off: skipped", "objects with an invalid id")
            return None
        return rid, raw
    found = fallback_id(obj.identifier, obj.long_name, m)
    if found is None:
        result.warn(where, f"SPEC-OBJECT {obj.identifier} has no id: none of the attributes "
                           f"{m.names('id')} is set and id_fallback {m.id_fallback} gives none "
                           "(name the id attribute under fields.id in a --mapping file): "
                           "skipped", "objects without an id")
        return None
    rid, source, raw = found
    result.fallback_ids[source] += 1
    result.warn(where, f"SPEC-OBJECT {obj.identifier} has no id attribute (none of "
                       f"{m.names('id')}): its id is {rid}, from its {source} {raw!r}")
    return rid, raw


def _record(doc: ReqIFDocument, obj, o: _Object, statement: str, result: ImportResult
            ) -> Record | None:
    m = o.mapping
    where = doc.issue(obj.xml_node, "")
    ident = _object_id(doc, obj, o, result)
    if ident is None:
        return None
    rid, raw = ident
    kind_v = _choice(o, "kind", ("objective", "requirement"), doc, result) or "requirement"
    title = _text(o.take("title") or o.take("heading"), one_line=True)
    if kind_v == "objective":
        data = {"id": rid, "title": title or rid}
        if statement:
            data["statement"] = statement
        return Record("objective", rid, data, where)
    data: dict = {"id": rid, "title": title or derived_title(statement),
                  "statement": statement}
    defaulted = set() if title else {"title"}
    for fld in ("rationale", "source"):
        text = _text(o.take(fld), one_line=fld == "source")
        if text:
            data[fld] = text
    method = _choice(o, "method", _METHODS, doc, result)
    status = _choice(o, "status", _STATUSES, doc, result)
    tags, criteria, notes = _tags(o), _criteria(o, doc, result), _text(o.take("notes"))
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
             records: dict, headings: dict) -> None:
    content = doc.bundle.core_content.req_if_content if doc.bundle.core_content else None
    if content is None:
        return
    types = {t.identifier: t for t in content.spec_types or []}
    datatypes = {d.identifier: d for d in content.data_types or []}
    taken = {r.id: r for r in records.values()}
    for obj in content.spec_objects or []:
        result.objects_read += 1
        spec_type = types.get(obj.spec_object_type)
        type_name = (spec_type.long_name or spec_type.identifier) if spec_type else "?"
        result.type_counts[type_name] += 1
        if spec_type is None:     # the repair pass removes these; kept for other readers
            result.warn(doc.issue(obj.xml_node, ""), f"SPEC-OBJECT {obj.identifier} has the "
                        f"unknown type {obj.spec_object_type!r}: skipped",
                        "objects of an unknown type")
            continue
        if not mapping.imports_type(type_name):
            result.skipped[f"objects of type {type_name!r} (not imported by the mapping)"] += 1
            continue
        values = object_values(doc, obj, spec_type, datatypes, result.warnings)
        o = _Object(values, mapping)
        heading = _text(o.take("heading"), one_line=True)
        statement = _statement(doc, obj, o, result, heading) if not (
            mapping.is_heading_type(type_name) and not o.take("statement")) else ""
        kind_raw = _text(o.take("kind"), one_line=True)
        objective = (mapping.map_value("kind", kind_raw) or kind_raw.lower()) == "objective"
        if not statement and not objective:
            if heading or mapping.is_heading_type(type_name):
                headings[(doc.label, obj.identifier)] = heading or obj.long_name or ""
                result.skipped["headings (kept as sections)"] += 1
            else:
                result.warn(doc.issue(obj.xml_node, ""), f"SPEC-OBJECT {obj.identifier} has no "
                            f"statement (none of {mapping.names('statement')}, and no single "
                            "unmapped XHTML attribute): skipped", "objects without a statement")
            continue
        rec = _record(doc, obj, o, statement, result)
        if rec is None:
            continue
        _check_sizes(doc, rec, values, mapping)
        first = taken.get(rec.id)
        if first is not None:
            new = unique_id(rec.id, obj.identifier, set(taken))
            result.warn(rec.where, f"id {rec.id!r} is also the id of the object at "
                                   f"{first.where.path}:{first.where.line}:{first.where.col}: "
                                   f"this one is imported as {new!r}")
            result.renamed.append((rec.id, new))
            rec.data.setdefault("attributes", {}).setdefault("original id", rec.id)
            rec.id = rec.data["id"] = new
        taken[rec.id] = rec
        records[(doc.label, obj.identifier)] = rec


def _check_sizes(doc: ReqIFDocument, rec: Record, values: list[Value],
                 mapping: MappingProfile) -> None:
    """Refuse a value longer than a spec file may hold, or a record larger than a spec file
    (``validate`` would reject the file this import writes), naming the requirement."""
    drop = {d.casefold() for d in mapping.drop}
    for v in values:
        if v.chars and v.name.casefold() not in drop:
            raise SpecError(doc.issue(v.element, f"{rec.kind} {rec.id}: attribute {v.name!r} "
                                                 f"is {v.chars} characters long, more than "
                                                 f"the limit of {MAX_STRING_CHARS} per value "
                                                 "(MAX_STRING_CHARS, the longest string a "
                                                 "spec file may hold)"))
    size = len(json.dumps(rec.data, ensure_ascii=False).encode())
    if size > MAX_SPEC_BYTES:
        w = rec.where
        raise SpecError(Issue(w.path, w.line, w.col, f"{rec.kind} {rec.id} is {size} bytes of "
                                                     "values, more than a spec file's limit "
                                                     f"of {MAX_SPEC_BYTES} bytes "
                                                     "(MAX_SPEC_BYTES)"))


def _invalid(rec: Record) -> list[str]:
    try:
        if rec.kind == "requirement":
            RequirementSpec.model_validate(rec.data)
        else:
            ObjectivesFile.model_validate({"objectives": [rec.data]})
    except ValidationError as exc:
        return [f"field {'.'.join(str(p) for p in e['loc'])}: {e['msg']}"
                for e in exc.errors(include_url=False)]
    return []


def import_documents(docs: list[ReqIFDocument], mapping: MappingProfile, *,
                     strict: bool = False) -> ImportResult:
    """Map the documents' SPEC-OBJECTs to records. Raise :class:`SpecError` when no
    requirement is left (saying why, with the counts), or with ``strict`` when there is any
    warning (each then an error)."""
    result, records, headings = ImportResult(), {}, {}
    for doc in docs:
        result.warnings += doc.repairs.warnings
        result.skipped.update(doc.repairs.skipped)
        result.objects_read += doc.repairs.skipped["objects without IDENTIFIER"] \
            + doc.repairs.skipped["objects of an unknown type"]
        _collect(doc, mapping, result, records, headings)
    for doc in docs:
        link_parents(doc, mapping, records, headings, result)
    recs = list(records.values())
    break_cycles(recs, result)
    kept = []
    for rec in recs:
        if rec.parents:
            rec.data = _with_parents(rec.data, rec.parents)
        problems = _invalid(rec)
        for problem in problems:
            result.warn(rec.where, f"{rec.id}: {problem}")
        if problems:
            result.skipped[f"{rec.kind}s with invalid fields"] += 1
        else:
            kept.append(rec)
    result.warnings.sort(key=lambda i: (i.path, i.line, i.col))
    if strict and result.warnings:
        raise SpecError([Issue(w.path, w.line, w.col, w.message, "error")
                         for w in result.warnings]
                        + [Issue(docs[0].label if docs else "?", 0, 0,
                                 f"--strict: {len(result.warnings)} warning(s) are errors")])
    result.requirements = [r for r in kept if r.kind == "requirement"]
    result.objectives = [r for r in kept if r.kind == "objective"]
    if not result.requirements:
        raise SpecError(result.warnings + [_why_empty(docs, result, mapping)])
    return result


def _with_parents(data: dict, parents: list[str]) -> dict:
    """``data`` with ``parents`` placed after the statement / source fields."""
    out, placed = {}, False
    for key, value in data.items():
        if key == "parents":
            continue
        if not placed and key in ("method", "status", "tags", "criteria", "notes",
                                  "attributes"):
            out["parents"], placed = list(parents), True
        out[key] = value
    if not placed:
        out["parents"] = list(parents)
    return out


def _why_empty(docs, result: ImportResult, mapping: MappingProfile) -> Issue:
    label = docs[0].label if docs else "?"
    if not result.objects_read:
        why = "it holds no SPEC-OBJECT"
    else:
        found = ", ".join(f"{n} of type {t!r}" for t, n in sorted(result.type_counts.items()))
        skipped = "; ".join(f"{n} {what}" for what, n in sorted(result.skipped.items()))
        why = (f"{result.objects_read} object(s) read ({found or 'none readable'}); skipped: "
               f"{skipped or 'none'} (profile {mapping.name}: types {mapping.types}, excluded "
               f"{mapping.exclude_types}, headings {mapping.heading_types}; choose another "
               "--profile or a --mapping file)")
    return Issue(label, 0, 0, f"no requirement imported: {why}")
