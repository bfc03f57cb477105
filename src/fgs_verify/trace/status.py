"""Freshness of a results document against the project as it is now.

Each requirement and case of ``results.json`` is

* ``current`` — nothing it depends on changed (a YAML comment, key order or free-text edit
  such as a title is not a change: contents are compared after validation);
* ``stale`` — an input its verdict depends on changed: the case file (scenario, metric,
  statistic...), its model (any simulated or optical field), a replayed telemetry file,
  the simulation code or numeric environment (cases with simulations), a linked
  requirement's ``criteria`` (thresholds); for a requirement also its own criteria or its
  set of cases, or one of its cases being stale. The reason names the file and field:
  ``stale: models/gigabit.yaml sensors.gyro.arw_deg_per_sqrt_h changed``;
* ``suspect`` (as Doorstop's suspect links) — the normative text it answers to changed
  while the numbers did not: a parent's ``statement`` / ``criteria`` / ``parents`` (a
  parent requirement or science objective), or the requirement's own ``statement`` /
  ``parents`` (for its cases too): ``suspect: parent GB-FGS-010 statement changed since
  the evidence``;
* ``never run`` — in the project but not in the results (new, or outside ``--only``).

Stale wins over suspect. Inputs are compared through the ``inputs`` section of the results
(:func:`~fgs_verify.trace.inputs.project_inputs`, recorded at run time) and
``provenance.simulation_code``. The results are read through their typed model
(:class:`~fgs_verify.trace.document.ResultsDocument`); the project through the
:class:`~fgs_verify.trace.inputs.ProjectFiles` attributes and its cases' links.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..campaign.fingerprint import identity_mismatch
from .document import Case, InputRecord, Requirement, ResultsDocument
from .inputs import field_changes, relative_path, top_field

STATES = ("current", "stale", "suspect", "never run")

#: Requirement fields whose change makes the verdicts stale / the evidence suspect.
REQ_VERDICT = frozenset({"criteria"})
REQ_NORMATIVE = frozenset({"statement", "parents"})
#: Case fields that cannot change a result (free text).
CASE_INFORMATIVE = frozenset({"title", "description", "assumptions", "tags"})
#: Model fields that cannot change a result.
MODEL_INFORMATIVE = frozenset({"description", "pedigree"})


@dataclass(frozen=True)
class Change:
    """One changed field of one input file: ``effect`` verdict | normative | informative."""

    path: str
    field: str
    effect: str


_ORDER = {"current": 0, "suspect": 1, "stale": 2, "never run": 3}


@dataclass
class Freshness:
    """The state of one requirement or case; ``reasons`` as ``(state, text)``, most
    severe first; ``notes``: informative edits seen (no effect on the state)."""

    kind: str
    id: str
    state: str = "current"
    reasons: list[tuple[str, str]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def mark(self, state: str, reason: str) -> None:
        if (state, reason) not in self.reasons:
            self.reasons.append((state, reason))
            self.reasons.sort(key=lambda r: -_ORDER[r[0]])   # stable: stale, then suspect
        if _ORDER[state] > _ORDER[self.state]:
            self.state = state

    def as_json(self) -> dict:
        return {"kind": self.kind, "id": self.id, "state": self.state,
                "reasons": [{"state": st, "reason": why} for st, why in self.reasons],
                "notes": list(self.notes)}


def _effect(kind: str, fld: str) -> str:
    top = top_field(fld)
    if kind == "requirement":
        return ("verdict" if top in REQ_VERDICT else "normative" if top in REQ_NORMATIVE
                else "informative")
    if kind == "objectives":   # objectives.<ID>.<field>
        parts = fld.split(" ", 1)[0].split(".")
        return "normative" if len(parts) < 3 or parts[2] in REQ_NORMATIVE else "informative"
    if kind == "case":
        return "informative" if top in CASE_INFORMATIVE else "verdict"
    if kind == "model":
        return "informative" if top in MODEL_INFORMATIVE else "verdict"
    return "verdict"


def input_changes(recorded: Mapping[str, InputRecord], current: Mapping[str, InputRecord]
                  ) -> dict[str, list[Change]]:
    """Changed fields per input path between two ``inputs`` sections."""
    out: dict[str, list[Change]] = {}
    for path in sorted(set(recorded) | set(current)):
        old, new = recorded.get(path), current.get(path)
        if old is not None and new is not None and old.digest == new.digest:
            continue
        if old is None or new is None:
            out[path] = [Change(path, "added" if old is None else "removed", "verdict")]
        elif old.content is None or new.content is None:
            out[path] = [Change(path, "content", "verdict")]
        else:
            out[path] = [Change(path, f, _effect(new.kind, f))
                         for f in field_changes(old.content, new.content)]
    return out


def _file_text(c: Change) -> str:
    if c.field in ("added", "removed"):
        return f"{c.path} {c.field}"
    if c.field == "content":
        return f"{c.path} changed"
    return f"{c.path} {c.field} changed"


def _objective_changes(changes: dict[str, list[Change]], oid: str) -> list[Change]:
    prefix = f"objectives.{oid}"
    return [c for cs in changes.values() for c in cs
            if c.field == prefix or c.field.startswith(prefix + ".")
            or c.field.startswith(prefix + " ")]


@dataclass
class _Context:
    results: ResultsDocument
    project: Any
    changes: dict[str, list[Change]]
    code_change: str
    req_files: dict[str, str]


def _check_case(ctx: _Context, rec: Case) -> Freshness:
    f = Freshness("case", rec.id)
    if rec.id not in ctx.project.cases:
        f.mark("stale", "removed from the project")
        return f
    for path in (rec.file, rec.model_file):
        for c in ctx.changes.get(path, []) if path is not None else []:
            if c.effect == "informative":
                f.notes.append(_file_text(c))
            else:
                f.mark("stale", _file_text(c))
    overrides = ctx.results.provenance.options.get("overrides")
    if overrides and rec.model_file:
        sets = ", ".join(f"{o.get('path')}={o.get('value')}" if isinstance(o, dict) else str(o)
                         for o in overrides)
        f.mark("stale", f"run with --set {sets}: evidence of a changed {rec.model_file}, "
                        "not of the model in the project")
    if rec.seeds:
        tele = _telemetry_of(ctx, rec)
        for path in tele:
            for c in ctx.changes.get(path, []):
                f.mark("stale", _file_text(c))
        if ctx.code_change:
            f.mark("stale", f"simulation code or environment changed since the run: "
                            f"{ctx.code_change}")
    for rid in rec.verifies:
        if rid not in ctx.project.requirements:
            f.mark("stale", f"requirement {rid} removed from the project")
            continue
        for c in ctx.changes.get(ctx.req_files.get(rid, ""), []):
            if c.effect == "verdict":
                f.mark("stale", _file_text(c))
            elif c.effect == "normative":
                f.mark("suspect", f"requirement {rid} {top_field(c.field)} changed since the "
                                  "evidence")
    return f


def _telemetry_of(ctx: _Context, rec: Case) -> list[str]:
    """Input paths of the telemetry files a case's scenarios replayed."""
    ids = set(rec.scenario_ids)
    used = {_resolved(Path(s.disturbance)) for s in ctx.results.scenarios
            if s.id in ids and s.disturbance != "synthetic"} - {None}
    root = Path(ctx.project.root)
    return [p for p, entry in ctx.results.inputs.items()
            if entry.kind == "telemetry"
            and _resolved(Path(p) if Path(p).is_absolute() else root / p) in used]


def _resolved(path: Path) -> str | None:
    """``path`` resolved, None when it cannot name a file (a NUL byte, a loop)."""
    try:
        return str(path.resolve())
    except (OSError, ValueError, RuntimeError):
        return None


def _check_requirement(ctx: _Context, rec: Requirement, cases: dict[str, Freshness]
                       ) -> Freshness:
    rid = rec.id
    f = Freshness("requirement", rid)
    req = ctx.project.requirements.get(rid)
    if req is None:
        f.mark("stale", "removed from the project")
        return f
    for c in ctx.changes.get(ctx.req_files.get(rid, ""), []):
        if c.effect == "verdict":
            f.mark("stale", _file_text(c))
        elif c.effect == "normative":
            f.mark("suspect", f"{top_field(c.field)} changed since the evidence")
        else:
            f.notes.append(_file_text(c))
    now = {c.spec.id for c in ctx.project.cases_for(rid)}
    then = set(rec.cases)
    for cid in sorted(now - then):
        f.mark("stale", f"case {cid} now verifies it (not in the results)")
    for cid in sorted(then - now):
        f.mark("stale", f"case {cid} no longer verifies it")
    stale = [cid for cid in sorted(then & now) if cid in cases and cases[cid].state == "stale"]
    if stale:
        f.mark("stale", f"case{'s' if len(stale) > 1 else ''} {', '.join(stale)} "
                        f"{'are' if len(stale) > 1 else 'is'} stale")
    for parent in req.spec.parents:
        if parent in ctx.project.requirements:
            for c in ctx.changes.get(ctx.req_files.get(parent, ""), []):
                if c.effect in ("verdict", "normative"):
                    f.mark("suspect", f"parent {parent} {top_field(c.field)} changed since "
                                      "the evidence")
        else:
            for c in _objective_changes(ctx.changes, parent):
                if c.effect == "normative":
                    what = c.field.split(" ", 1)[0].split(".")
                    f.mark("suspect", f"parent {parent} "
                                      f"{what[2] if len(what) > 2 else 'objective'} changed "
                                      "since the evidence")
    return f


def freshness(results: ResultsDocument, project: Any,
              current_inputs: Mapping[str, InputRecord | dict],
              current_code: Mapping | None = None) -> list[Freshness]:
    """Requirements then cases (id order) of ``results`` and of ``project``, each with its
    state (see the module docstring). ``current_inputs``: ``project_inputs(project)``;
    ``current_code``: ``code_identity()`` (None: not compared)."""
    recorded = results.inputs
    reqs = sorted(results.requirements, key=lambda r: r.id)
    case_recs = sorted(results.cases, key=lambda c: c.id)
    out_cases: dict[str, Freshness] = {}
    if not recorded:   # an older results.json: nothing to compare field by field
        why = "the results record no input contents (made by an older fgs-verify); run again"
        rows = [Freshness("requirement", r.id) for r in reqs]
        rows += [Freshness("case", c.id) for c in case_recs]
        for row in rows:
            row.mark("stale", why)
    else:
        then_code = results.provenance.simulation_code.model_dump()
        code_change = identity_mismatch(then_code, current_code) if current_code else ""
        root = project.root
        req_files = {r.id: r.file for r in reqs}
        for rid, r in project.requirements.items():
            req_files.setdefault(rid, relative_path(r.path, root))
        current = {p: e if isinstance(e, InputRecord) else InputRecord.model_validate(e)
                   for p, e in current_inputs.items()}
        ctx = _Context(results, project, input_changes(recorded, current), code_change,
                       req_files)
        for c in case_recs:
            out_cases[c.id] = _check_case(ctx, c)
        rows = [_check_requirement(ctx, r, out_cases) for r in reqs] + list(out_cases.values())
    seen = {(f.kind, f.id) for f in rows}
    for rid in sorted(project.requirements):
        if ("requirement", rid) not in seen:
            rows.append(Freshness("requirement", rid, "never run",
                                  [("never run", "not in the results")]))
    for cid in sorted(project.cases):
        if ("case", cid) not in seen:
            rows.append(Freshness("case", cid, "never run", [("never run", "not in the results")]))
    return sorted(rows, key=lambda f: (f.kind != "requirement", f.id))


def summary(rows: list[Freshness]) -> dict:
    """Counts per kind and state, and the exit code (0 when everything is current)."""
    out = {kind: {s: sum(r.kind == kind and r.state == s for r in rows) for s in STATES}
           for kind in ("requirement", "case")}
    out["exit_code"] = 0 if rows and all(r.state == "current" for r in rows) else 1
    return out


def format_text(rows: list[Freshness], source: str) -> str:
    """One line per requirement and case (state and first reason), more reasons indented."""
    lines = []
    for kind in ("requirement", "case"):
        group = [r for r in rows if r.kind == kind]
        if not group:
            continue
        lines.append(f"{kind}s:")
        for r in group:
            if r.state == "never run":
                lines.append(f"  {r.id:<16} never run")
                continue
            if not r.reasons:
                note = f"  (informative edits: {'; '.join(r.notes)})" if r.notes else ""
                lines.append(f"  {r.id:<16} current{note}")
            for i, (st, why) in enumerate(r.reasons):
                lines.append(f"  {r.id if i == 0 else '':<16} {st}: {why}")
    s = summary(rows)
    counts = "; ".join(f"{kind}s " + ", ".join(f"{n} {st}" for st, n in s[kind].items() if n)
                       for kind in ("requirement", "case") if any(s[kind].values()))
    lines.append(f"status of {source}: {counts or 'nothing recorded'}")
    return "\n".join(lines)
