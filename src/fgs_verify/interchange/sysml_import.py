"""SysML v2 models (parsed by ``longeron``) -> requirement, objective and case records.

What maps (every requirement definition and usage, every verification with ``verify``):

* short name -> id (sanitised like a ReqIF id; without one, the name with the prefix
  ``REQ-`` / ``VC-``), name -> title, ``doc`` (else the body's comments, else the doc of
  the definition a usage is typed by) -> statement.
* ``require constraint`` that compares a feature with an attribute (or a value) carrying a
  unit -> a threshold: ``attributes["sysml thresholds"]`` (``{constraint, expression,
  operator, threshold}``); a criterion that ``export sysml`` wrote (``@FgsCriterion``)
  comes back whole as a criterion.
* a requirement nested in another, ``require R;`` inside a requirement, and
  ``#derivation connection`` ends (``#original`` / ``#derive``, or the roles of the
  connection definition it is typed by) -> parents.
* ``@FgsRequirement`` (method, status, source, rationale, notes, tags, attributes) -> those
  fields; ``kind = "objective"`` -> a science objective.
* verification definitions / usages with ``objective { verify X; }`` -> case stubs linked to
  the requirements they verify (``@FgsCase`` of an export -> the case itself).

What does not map is listed (``file:line:col``) and skipped: ``satisfy``, ``assume``
constraints, concerns and frames, constraints that are not a comparison with a value,
anonymous requirements, verifications without a ``verify``.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field

from pydantic import ValidationError

from ..errors import Issue
from ..verify.schema import ID_PATTERN, CaseSpec, Criterion
from .reqif_ids import unique_id
from .reqif_result import ImportResult, Record
from .sysml_model import kind, literal, metadata, text_of, where

_REVERSE_UNITS = {"arcsec": "arcsec", "″": "arcsec", "arcmin": "arcmin", "′": "arcmin",
                  "°": "deg", "degree": "deg", "rad": "rad", "sr": "sr", "nm": "nm",
                  "mm": "mm", "m": "m", "s": "s", "Hz": "Hz", "kg": "kg", "ms": "ms"}
_COMPARE = ("<", "<=", ">", ">=", "==")
_SKIP_KINDS = {"satisfy": "satisfy (fgs-verify has no 'satisfied by' link)",
               "concern": "concern", "stakeholder": "stakeholder", "actor": "actor"}


@dataclass
class CaseRecord:
    """A case stub (or an exported case) read from a verification."""

    id: str
    title: str
    description: str
    verifies: list[str]
    where: Issue
    spec: dict | None = None            # the full case of an export (@FgsCase)


@dataclass
class SysmlImport(ImportResult):
    cases: list[CaseRecord] = field(default_factory=list)
    unmapped: list[Issue] = field(default_factory=list)


def _id(short: str | None, name: str | None, prefix: str) -> tuple[str | None, str]:
    raw = short or name or ""
    if re.fullmatch(ID_PATTERN, raw):
        return raw, raw
    words = re.sub(r"[^A-Z0-9]+", "-", raw.upper()).strip("-")
    if not words:
        return None, raw
    rid = words if re.fullmatch(ID_PATTERN, words) else prefix + words
    return (rid if re.fullmatch(ID_PATTERN, rid) else None), raw


def _unit_text(expr) -> str | None:
    from longeron import ast as A

    if isinstance(expr, A.FeatureRef):
        return _REVERSE_UNITS.get(expr.parts[-1].strip("'"), expr.parts[-1].strip("'"))
    if isinstance(expr, A.Binary) and expr.op == "^":
        base, power = _unit_text(expr.left), literal(expr.right)
        return f"{base}{power}" if base and power is not None else None
    return None


def _quantity(expr) -> str | None:
    """``"0.03 arcsec"`` for ``0.03 [arcsec]``, ``"0.85"`` for ``0.85``, else None."""
    from longeron import ast as A

    if isinstance(expr, A.QuantityOp):
        value, unit = literal(expr.base), _unit_text(expr.unit)
        return f"{value} {unit}" if isinstance(value, (int, float)) and unit else None
    value = literal(expr)
    return str(value) if isinstance(value, (int, float)) and not isinstance(value, bool) \
        else None


def _attribute_values(element) -> dict[str, str]:
    from longeron import model as M

    out = {}
    for m in getattr(element, "members", []):
        if isinstance(m, M.Usage) and m.kind == "attribute" and m.name and m.value is not None:
            q = _quantity(m.value.expr)
            if q is not None:
                out[m.name] = q
    return out


class _Reader:
    def __init__(self, models, label: str):
        self.models, self.label = models, label
        self.out = SysmlImport()
        self.records: dict[int, Record] = {}            # id(element) -> record
        self.by_name: dict[str, list] = {}               # name / short name -> elements
        self.defs_used: set[str] = set()

    def issue(self, element, message: str, severity: str = "warning") -> Issue:
        return Issue(*where(element, self.label), message, severity)

    def unmapped(self, element, what: str) -> None:
        self.out.unmapped.append(self.issue(element, f"not mapped: {what}: skipped"))

    # -- pass 1: requirements -------------------------------------------------------------
    def collect(self) -> None:
        from longeron import model as M

        for model in self.models:
            for e in model.iter_tree():
                for n in (e.name, e.short_name):
                    if n:
                        self.by_name.setdefault(n, []).append(e)
                if isinstance(e, M.Usage) and e.kind == "requirement":
                    self.defs_used.update(t.split("::")[-1] for t in e.types)
        taken: set[str] = set()
        for model in self.models:
            for e in model.iter_tree():
                k = kind(e)
                if k in ("requirement", "requirement def"):
                    self._requirement(e, k, taken)
                elif k in _SKIP_KINDS:
                    self.unmapped(e, _SKIP_KINDS[k])

    def _pure_type(self, e, k: str) -> bool:
        """A definition with nothing of its own, only used to type usages."""
        return (k == "requirement def" and (e.name or "") in self.defs_used
                and not text_of(e) and not e.short_name
                and not any(getattr(m, "kind", None) == "constraint" for m in e.members))

    def _requirement(self, e, k: str, taken: set[str]) -> None:
        if self._pure_type(e, k):
            return
        fields = metadata(e, "FgsRequirement")
        objective = fields.get("kind") == "objective"
        rid, raw = _id(e.short_name, e.name, "REQ-")
        if rid is None:
            self.unmapped(e, f"{'anonymous ' if not raw else ''}{k} without a usable id "
                             f"({raw!r})")
            return
        new = unique_id(rid, e.qualified_name or raw, taken)
        if new != rid:
            self.out.warnings.append(self.issue(e, f"id {rid!r} is taken: imported as {new!r}"))
            self.out.renamed.append((rid, new))
        taken.add(new)
        title = e.name or e.short_name or new
        if title.endswith(f" [{new}]"):          # made unique by the export
            title = title[:-len(f" [{new}]")]
        statement = str(fields.get("statement") or text_of(e) or self._type_doc(e) or "")
        if not statement:
            statement = title
            self.out.warnings.append(self.issue(e, f"{k} {title!r} has no doc: its name is "
                                                   "the statement"))
        data: dict = {"id": new, "title": title}
        rec_kind = "objective" if objective else "requirement"
        if objective:
            if statement != title or text_of(e):
                data["statement"] = statement
        else:
            data["statement"] = statement
            for key in ("rationale", "source", "notes"):
                if fields.get(key):
                    data[key] = str(fields[key])
            data["method"] = str(fields.get("method") or "analysis")
            criteria, thresholds = self._criteria(e)
            data["status"] = str(fields.get("status") or "draft") if criteria else "draft"
            if fields.get("tags"):
                data["tags"] = json.loads(str(fields["tags"]))
            if criteria:
                data["criteria"] = criteria
            attributes = json.loads(str(fields["attributes"])) if fields.get("attributes") \
                else {}
            if thresholds:
                attributes["sysml thresholds"] = thresholds
            if raw != new:
                attributes["original id"] = raw
            if attributes:
                data["attributes"] = attributes
        self.records[id(e)] = Record(rec_kind, new, data, self.issue(e, ""))
        self.out.objects_read += 1

    def _type_doc(self, e) -> str:
        for t in getattr(e, "types", []):
            for d in self.by_name.get(t.split("::")[-1], []):
                if kind(d) == "requirement def" and text_of(d):
                    return text_of(d)
        return ""

    def _criteria(self, e) -> tuple[list[dict], list[dict]]:
        from longeron import ast as A
        from longeron import model as M

        criteria, thresholds = [], []
        values = _attribute_values(e)
        for m in e.members:
            if not (isinstance(m, M.Usage) and m.kind == "constraint"):
                continue
            if m.constraint_kind == "assume":
                self.unmapped(m, "assume constraint")
                continue
            if m.subsets and m.result is None:      # `require R;`: a link (second pass)
                continue
            exported = metadata(m, "FgsCriterion").get("json")
            if isinstance(exported, str):
                try:
                    item = json.loads(exported)
                    Criterion.model_validate(item)
                    criteria.append(item)
                    continue
                except (ValueError, ValidationError) as exc:
                    self.out.warnings.append(self.issue(m, f"@FgsCriterion is not a criterion: "
                                                           f"{str(exc).splitlines()[0]}"))
            r = m.result
            local = {**values, **_attribute_values(m)}
            if isinstance(r, A.Binary) and r.op in _COMPARE:
                bound = next((x for x in (_side(r.right, local), _side(r.left, local)) if x),
                             None)
                if bound is not None:
                    thresholds.append({"constraint": m.short_name or m.name or "",
                                       "expression": r.to_text(), "operator": r.op,
                                       "threshold": bound})
                    continue
            if r is not None or not m.types:
                self.unmapped(m, "require constraint that is not a comparison with a value"
                                 + (f" ({r.to_text()})" if r is not None else ""))
        return criteria, thresholds

    # -- pass 2: links ----------------------------------------------------------------------
    def resolve(self, ref: str):
        for e in self.by_name.get(ref.split("::")[-1].strip("'"), []):
            if id(e) in self.records:
                return self.records[id(e)]
        return None

    def link(self) -> None:
        from longeron import model as M

        for model in self.models:
            for e in model.iter_tree():
                rec = self.records.get(id(e))
                if rec is not None:
                    parent = self._owner_record(e)
                    if parent is not None:
                        _add_parent(rec, parent)
                if isinstance(e, M.ConnectionUsage) and "derivation" in e.metadata:
                    self._derivation(e)
                if kind(e) in ("verification", "verification def"):
                    self._verification(e)
        # `require R;` inside a requirement (required by reference): R flows down from it
        for model in self.models:
            for e in model.iter_tree():
                if getattr(e, "constraint_kind", None) == "require" and e.subsets \
                        and e.result is None and id(e.owner) in self.records:
                    child = self.resolve(e.subsets[0])
                    if child is None:
                        self.unmapped(e, f"require {e.subsets[0]!r}, which is not an imported "
                                         "requirement")
                    else:
                        _add_parent(child, self.records[id(e.owner)])

    def _owner_record(self, e):
        node = e.owner
        while node is not None:
            if id(node) in self.records:
                return self.records[id(node)]
            node = node.owner
        return None

    def _derivation(self, e) -> None:
        roles = self._roles(e)
        original = [self.resolve(r) for r, role in roles if role == "original"]
        derived = [self.resolve(r) for r, role in roles if role == "derive"]
        if not original or None in original + derived:
            self.unmapped(e, "#derivation connection whose ends are not imported requirements")
            return
        for child in derived:
            for parent in original:
                _add_parent(child, parent)

    def _roles(self, e) -> list[tuple[str, str]]:
        def_roles: dict[str, str] = {}
        for t in e.types:
            for d in self.by_name.get(t.split("::")[-1], []):
                for m in getattr(d, "members", []):
                    tags = set(getattr(m, "metadata", []))
                    if m.name and tags & {"original", "derive"}:
                        def_roles[m.name] = "original" if "original" in tags else "derive"
        out = []
        for m in e.members:
            ref = getattr(m, "references", None)
            tags = set(getattr(m, "metadata", []))
            role = ("original" if "original" in tags else "derive" if "derive" in tags
                    else def_roles.get(m.name or ""))
            if ref and role:
                out.append((ref, role))
        return out

    def _verification(self, e) -> None:
        from longeron import model as M

        verifies = []
        for obj in [m for m in e.members if getattr(m, "kind", None) == "objective"]:
            for v in obj.members:
                if isinstance(v, M.Usage) and v.kind == "verify":
                    refs = [r for r in [*v.subsets, v.name or "", *v.types] if r]
                    target = next((self.resolve(r) for r in refs if self.resolve(r)), None)
                    if target is None:
                        self.unmapped(v, f"verify of {', '.join(refs) or 'nothing'!r}, which "
                                         "is not an imported requirement")
                    elif target.id not in verifies:
                        verifies.append(target.id)
        exported = metadata(e, "FgsCase").get("json")
        if not verifies and not isinstance(exported, str):
            if kind(e) == "verification def" or not e.types:
                self.unmapped(e, f"{kind(e)} {e.label!r} without objective {{ verify ... }}")
            return
        cid, raw = _id(e.short_name, e.name, "VC-")
        if cid is None:
            self.unmapped(e, f"{kind(e)} without a usable id ({raw!r})")
            return
        spec = None
        if isinstance(exported, str):
            try:
                spec = json.loads(exported)
                CaseSpec.model_validate(spec)
            except (ValueError, ValidationError) as exc:
                self.out.warnings.append(self.issue(e, f"@FgsCase is not a case: "
                                                       f"{str(exc).splitlines()[0]}"))
                spec = None
        self.out.cases.append(CaseRecord(cid, e.name or cid, text_of(e), verifies,
                                         self.issue(e, ""), spec))


def _side(expr, values: dict[str, str]) -> str | None:
    from longeron import ast as A

    if isinstance(expr, A.FeatureRef):
        return values.get(expr.parts[-1].strip("'"))
    return _quantity(expr)


def _add_parent(child: Record, parent: Record) -> None:
    if parent is not child and parent.id not in child.parents:
        child.parents.append(parent.id)


def import_models(models, label: str) -> SysmlImport:
    """The records of longeron ``models`` (one per file; ``label`` names the input)."""
    r = _Reader(models, label)
    r.collect()
    r.link()
    out = r.out
    for rec in r.records.values():
        if rec.parents:
            rec.data = _with_parents(rec.data, rec.parents)
        (out.objectives if rec.kind == "objective" else out.requirements).append(rec)
    return out


def _with_parents(data: dict, parents: list[str]) -> dict:
    from .reqif_import import _with_parents as place

    return place(data, parents)
