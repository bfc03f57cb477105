"""Load and validate a project folder, reporting every problem in one pass.

``load_project(dir)`` reads ``requirements/*.yaml`` (``_*.yaml`` there hold science
objectives), ``verification/*.yaml`` and the model files the cases name, and returns a
:class:`Project` whose ``issues`` hold every error and warning as located
:class:`~fgs_verify.errors.Issue` records (``path:line:col``). It never raises for bad
input; :meth:`Project.raise_for_errors` turns errors into one :class:`SpecError`.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..campaign.fingerprint import file_digest
from ..errors import NO_PLACE, Issue, SpecError
from ..spec.yaml_source import YamlDocument, load_yaml
from ..spec.validation import validate_document
from .links import ResolvedLink, claimed_links, resolve_case
from .metrics import MetricRegistry
from .schema import POINTING_METRIC, CaseSpec, ObjectivesFile, RequirementSpec


@dataclass(frozen=True)
class LoadedRequirement:
    """A validated requirement, its document and its file's digest (``sha256:<hex>``)."""

    spec: RequirementSpec
    document: YamlDocument
    sha256: str

    @property
    def path(self) -> str:
        return self.document.path


@dataclass(frozen=True)
class LoadedObjective:
    """A science objective and the document it came from."""

    id: str
    title: str
    statement: str
    parents: tuple[str, ...]
    document: YamlDocument
    index: int
    sha256: str


@dataclass(frozen=True)
class LoadedCase:
    """A validated case with its resolved links and merged, validated conditions."""

    spec: CaseSpec
    document: YamlDocument
    sha256: str
    links: tuple[ResolvedLink, ...] = ()
    conditions: Any = None          # the metric's condition model instance (None if invalid)
    model_path: str | None = None   # resolved model file
    disturbance_path: str | None = None   # replayed telemetry file (None: synthetic)
    #: Monte Carlo runs per elevation (``runs: auto`` resolved from the statistical criteria)
    runs: int = 1
    uncertainty: float = 0.0        # in the metric's unit
    #: (requirement, criterion) pairs the case links to, even when a link could not be
    #: resolved further (bad threshold unit, unknown metric): the coverage warnings use it.
    claimed: tuple[tuple[str, str], ...] = ()
    #: model changes of this case alone on top of ``model_path`` (a trade point's factors;
    #: ``Override``), part of its scenarios (``Project.overrides`` apply to every case)
    model_changes: tuple = ()

    @property
    def path(self) -> str:
        return self.document.path

    @property
    def seeds(self) -> list[int]:
        """The Monte Carlo seeds of the case (``runs`` of them from ``monte_carlo.seed``)."""
        return self.spec.scenario.monte_carlo.seeds_for(self.runs)

    @property
    def is_robust(self) -> bool:
        """True for a robust case (``uncertainty:`` a mapping): run by ``run --robust``."""
        return self.spec.robust is not None

    @property
    def is_statistical(self) -> bool:
        """True when the case's links are confidence-bounded criteria."""
        return bool(self.links) and all(link.is_statistical for link in self.links)

    @property
    def requirement_ids(self) -> tuple[str, ...]:
        """Linked requirement ids, in order, without repeats."""
        return tuple(dict.fromkeys(link.requirement_id for link in self.links))


@dataclass(frozen=True)
class Project:
    """Everything ``validate`` and ``run`` need, plus every issue found."""

    root: Path
    requirements: dict[str, LoadedRequirement]
    objectives: dict[str, LoadedObjective]
    cases: dict[str, LoadedCase]
    models: dict[str, Any]          # resolved model path -> LoadedModel
    model_hashes: dict[str, str]    # resolved model path -> file digest (sha256:<hex>)
    issues: tuple[Issue, ...] = field(default_factory=tuple)
    overrides: tuple = ()           # the --set overrides applied to every model (Override)

    @property
    def errors(self) -> list[Issue]:
        return [i for i in self.issues if i.severity == "error"]

    @property
    def warnings(self) -> list[Issue]:
        return [i for i in self.issues if i.severity == "warning"]

    def raise_for_errors(self) -> None:
        """Raise :class:`SpecError` with every issue (warnings too) if any error exists."""
        if self.errors:
            raise SpecError(list(self.issues))

    def cases_for(self, requirement_id: str) -> list[LoadedCase]:
        """Cases linked to ``requirement_id``, in id order."""
        return [c for _, c in sorted(self.cases.items())
                if requirement_id in c.requirement_ids]


def _load(path: Path, issues: list[Issue]) -> YamlDocument | None:
    try:
        return load_yaml(path)
    except SpecError as exc:
        issues.extend(exc.issues)
        return None


def _validate(doc: YamlDocument, model, issues: list[Issue]):
    try:
        return validate_document(doc, model)
    except SpecError as exc:
        issues.extend(exc.issues)
        return None


def _check_file_name(doc: YamlDocument, ident: str, path: Path, issues: list[Issue]) -> None:
    if path.stem != ident:
        issues.append(doc.issue(("id",), f"id {ident!r} does not match the file name "
                                         f"{path.name!r}; rename the file to {ident}.yaml"))


def _duplicate(kind: str, ident: str, doc: YamlDocument, key: tuple, first: YamlDocument,
               first_key: tuple, issues: list[Issue]) -> None:
    line, col = first.locate(first_key)
    issues.append(doc.issue(key, f"duplicate {kind} id {ident!r}: also defined in "
                                 f"{first.path}:{line}:{col}"))


def _load_requirements(root: Path, issues: list[Issue]):
    reqs: dict[str, LoadedRequirement] = {}
    objectives: dict[str, LoadedObjective] = {}
    broken: set[str] = set()
    folder = root / "requirements"
    if not folder.is_dir():
        issues.append(Issue(str(folder), *NO_PLACE, "no requirements/ folder in the project "
                                               "(use --project DIR to name the project)"))
        return reqs, objectives, broken
    for path in sorted(folder.glob("*.yaml")):
        doc = _load(path, issues)
        if doc is None:
            broken.add(path.stem)  # unreadable (reported): links to its id are not re-reported
            continue
        sha = file_digest(path)
        if path.name.startswith("_"):
            spec = _validate(doc, ObjectivesFile, issues)
            for i, obj in enumerate(spec.objectives if spec else []):
                key = ("objectives", i, "id")
                if obj.id in objectives or obj.id in reqs:
                    first = objectives.get(obj.id) or reqs[obj.id]
                    fkey = ("objectives", first.index, "id") if obj.id in objectives else ("id",)
                    _duplicate("objective", obj.id, doc, key, first.document, fkey, issues)
                    continue
                objectives[obj.id] = LoadedObjective(obj.id, obj.title, obj.statement,
                                                     tuple(obj.parents), doc, i, sha)
            continue
        spec = _validate(doc, RequirementSpec, issues)
        if spec is None:
            if isinstance(doc.data, dict) and isinstance(doc.data.get("id"), str):
                broken.add(doc.data["id"])   # reported already; links to it are not re-reported
            continue
        _check_file_name(doc, spec.id, path, issues)
        if spec.id in reqs or spec.id in objectives:
            first = reqs.get(spec.id) or objectives[spec.id]
            fkey = ("id",) if spec.id in reqs else ("objectives", first.index, "id")
            _duplicate("requirement", spec.id, doc, ("id",), first.document, fkey, issues)
            continue
        seen: dict[str, int] = {}
        for i, crit in enumerate(spec.criteria):
            if crit.id in seen:
                issues.append(doc.issue(("criteria", i, "id"),
                                        f"duplicate criterion id {crit.id!r} (also criteria"
                                        f"[{seen[crit.id]}])"))
            seen.setdefault(crit.id, i)
        reqs[spec.id] = LoadedRequirement(spec, doc, sha)
    return reqs, objectives, broken


def _check_criteria(reqs, registry: MetricRegistry, issues: list[Issue]) -> None:
    """Criterion checks that need no case: metric known, threshold unit, condition keys."""
    from .links import threshold_in_unit

    for r in reqs.values():
        for i, crit in enumerate(r.spec.criteria):
            if crit.metric not in registry:
                issues.append(r.document.issue(("criteria", i, "metric"),
                                               registry.unknown_message(crit.metric)))
                continue
            metric = registry[crit.metric]
            if (crit.index is None) == (crit.metric == POINTING_METRIC):
                issues.append(r.document.issue(
                    ("criteria", i, "index" if crit.index is not None else "metric"),
                    f"metric {POINTING_METRIC} and a pointing index go together: "
                    + ("give index (APE, MPE, RPE, PDE, AKE, MKE, RKE, KDE) and window_s"
                       if crit.index is None else
                       f"index {crit.index} needs metric: {POINTING_METRIC}")))
            try:
                threshold_in_unit(crit.threshold, metric.unit)
            except ValueError as exc:
                issues.append(r.document.issue(("criteria", i, "threshold"), str(exc)))
            known = list(metric.conditions.model_fields)
            for key in crit.conditions:
                if key not in known:
                    issues.append(r.document.issue(
                        ("criteria", i, "conditions", key),
                        f"unknown condition {key!r} for metric {metric.name} (known: "
                        f"{', '.join(known) or 'none'})"))


def _close(name: str, known) -> str:
    close = difflib.get_close_matches(name, sorted(known), n=3, cutoff=0.6)
    return f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""


def _check_parents(reqs, objectives, issues: list[Issue], broken: set[str] = frozenset()
                   ) -> None:
    """Parents must exist (a broken requirement file is reported on its own: links to it are
    not reported again) and form no cycle."""
    known = set(reqs) | set(objectives)
    graph: dict[str, tuple[str, ...]] = {}
    where: dict[str, tuple[YamlDocument, tuple]] = {}
    for rid, r in reqs.items():
        graph[rid] = tuple(r.spec.parents)
        where[rid] = (r.document, ("parents",))
        for i, p in enumerate(r.spec.parents):
            if p not in known and p not in broken:
                issues.append(r.document.issue(
                    ("parents", i), f"unknown parent {p!r} (not a requirement or science "
                                    f"objective){_close(p, known)}"))
    for oid, o in objectives.items():
        graph[oid] = o.parents
        where[oid] = (o.document, ("objectives", o.index, "parents"))
        for i, p in enumerate(o.parents):
            if p not in known:
                issues.append(o.document.issue(("objectives", o.index, "parents", i),
                                               f"unknown parent {p!r}{_close(p, known)}"))
    state: dict[str, int] = {}   # 1 on the stack, 2 done
    reported: set[frozenset] = set()

    def visit(node: str, stack: list[str]) -> None:
        state[node] = 1
        stack.append(node)
        for p in graph.get(node, ()):
            if p not in graph:
                continue
            if state.get(p) == 1:
                cycle = stack[stack.index(p):] + [p]
                key = frozenset(cycle)
                if key not in reported:
                    reported.add(key)
                    doc, kp = where[node]
                    issues.append(doc.issue(kp, "parent cycle: " + " -> ".join(cycle)))
            elif state.get(p) is None:
                visit(p, stack)
        stack.pop()
        state[node] = 2

    for node in sorted(graph):
        if state.get(node) is None:
            visit(node, [])


def _load_cases(root: Path, reqs, registry: MetricRegistry, issues: list[Issue],
                models: dict, model_hashes: dict, broken: set[str],
                overrides=()) -> dict[str, LoadedCase]:
    cases: dict[str, LoadedCase] = {}
    folder = root / "verification"
    if not folder.is_dir():
        issues.append(Issue(str(folder), *NO_PLACE, "no verification/ folder in the project"))
        return cases
    for path in sorted(folder.glob("*.yaml")):
        doc = _load(path, issues)
        if doc is None:
            continue
        spec = _validate(doc, CaseSpec, issues)
        if spec is None:
            continue
        _check_file_name(doc, spec.id, path, issues)
        if spec.id in cases:
            _duplicate("case", spec.id, doc, ("id",), cases[spec.id].document, ("id",), issues)
            continue
        resolved = resolve_case(root, spec, doc, reqs, registry, issues, models, model_hashes,
                                broken, overrides=overrides)
        cases[spec.id] = LoadedCase(spec=spec, document=doc, sha256=file_digest(path),
                                    claimed=claimed_links(spec, reqs), **resolved)
        if spec.robust is not None:
            from .robust_check import robust_issues

            issues.extend(robust_issues(cases[spec.id], models, registry))
    return cases


def _coverage_warnings(reqs, cases, issues: list[Issue]) -> None:
    covered: dict[str, set[str]] = {}
    for c in cases.values():
        if not c.spec.verifies:
            issues.append(c.document.issue(("verifies",), f"case {c.spec.id} is linked to no "
                                                          "requirement", "warning"))
        for rid, cid in c.claimed:
            covered.setdefault(rid, set()).add(cid)
    for rid, r in sorted(reqs.items()):
        if not r.spec.criteria:   # only a draft may have none (the schema checks it)
            issues.append(r.document.issue(("id",), f"requirement {rid} has no criteria yet "
                                                    "(a draft; its status is not_verified "
                                                    "until criteria and cases are added)",
                                           "warning"))
            continue
        if rid not in covered:
            issues.append(r.document.issue(("id",), f"requirement {rid} has no verification "
                                                    "case", "warning"))
            continue
        for i, crit in enumerate(r.spec.criteria):
            if crit.id not in covered[rid]:
                issues.append(r.document.issue(("criteria", i, "id"),
                                               f"criterion {rid}#{crit.id} has no verification "
                                               "case", "warning"))


def load_project(project_dir: str | Path = ".", registry: MetricRegistry | None = None,
                 overrides=()) -> Project:
    """Read and cross-check every input file under ``project_dir`` (all problems, one pass).

    ``overrides`` (``--set``, :class:`~fgs_verify.spec.overrides.Override`) apply to every
    model the cases use."""
    if registry is None:
        from .builtin import default_registry
        registry = default_registry()
    root = Path(project_dir)
    issues: list[Issue] = []
    reqs, objectives, broken = _load_requirements(root, issues)
    _check_parents(reqs, objectives, issues, broken)
    _check_criteria(reqs, registry, issues)
    models: dict[str, Any] = {}
    model_hashes: dict[str, str] = {}
    cases = _load_cases(root, reqs, registry, issues, models, model_hashes, broken,
                        overrides)
    _coverage_warnings(reqs, cases, issues)
    seen: set[Issue] = set()
    unique = [i for i in issues if not (i in seen or seen.add(i))]
    return Project(root=root, requirements=reqs, objectives=objectives, cases=cases,
                   models=models, model_hashes=model_hashes, issues=tuple(unique),
                   overrides=tuple(overrides))
