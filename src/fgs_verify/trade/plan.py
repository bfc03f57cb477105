"""Load a trade file and check it against the project: the plan of every point to run.

``load_trade("gyro-vs-latency", project_dir)`` reads ``trades/gyro-vs-latency.yaml``,
validates it (:class:`~fgs_verify.trade.spec.TradeSpec`), loads the project, resolves the
base case and its criteria, checks every factor path against the model schema and every
factor value (and every point) against the base model, and returns a :class:`TradePlan`.
Nothing is run. Every problem is a located :class:`~fgs_verify.errors.Issue` (exit 2).
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from ..campaign.fingerprint import file_digest
from ..errors import NO_PLACE, Issue, SpecError
from ..spec.loader import LoadedModel
from ..spec.yaml_source import YamlDocument, load_yaml
from ..spec.validation import validate_document
from ..verify.project import LoadedCase, Project, load_project
from ..trace.inputs import relative_path
from .factors import (Setting, Target, checked_values, design_points, factor_targets, merge,
                      setting_of, value_locations)
from .spec import TradeSpec

TRADES_DIR = "trades"
#: Defaults of the verdict when neither the trade nor the criterion states them.
DEFAULT_PROBABILITY = 0.95
DEFAULT_CONFIDENCE = 0.90


@dataclass(frozen=True)
class Point:
    """One design point: its factor values (in factor order) and what they change."""

    index: int
    values: tuple[Any, ...]
    setting: Setting


@dataclass(frozen=True)
class TradePlan:
    """A validated trade, resolved against the project, ready to run."""

    spec: TradeSpec
    document: YamlDocument
    project: Project
    registry: Any
    case: LoadedCase                 # the base case, linked to the trade's criteria
    model: LoadedModel               # the base model (before any factor)
    points: tuple[Point, ...]
    targets: tuple[tuple[Target, ...], ...]
    seeds: tuple[int, ...]           # the same at every point (common random numbers)
    runs_needed: int                 # zero-failure runs of the confidence rule
    probability: float
    confidence: float
    needs_simulation: bool
    unit: str
    digests: dict[str, Any] = field(default_factory=dict)
    files: dict[str, str] = field(default_factory=dict)

    @property
    def path(self) -> str:
        return self.document.path

    @property
    def factor_names(self) -> list[str]:
        return [f.key for f in self.spec.factors]

    def factors_of(self, point: Point) -> dict[str, Any]:
        """``{factor name: value}`` of a point."""
        return dict(zip(self.factor_names, point.values, strict=True))


def trade_names(project_dir: str | Path) -> list[str]:
    """Names of the trades in ``<project>/trades/``."""
    folder = Path(project_dir) / TRADES_DIR
    return sorted(p.stem for p in folder.glob("*.yaml")) if folder.is_dir() else []


def resolve_trade_path(name_or_path: str, project_dir: str | Path = ".") -> Path:
    """``name_or_path`` if it is a file, else ``<project>/trades/<name>.yaml``."""
    p = Path(name_or_path)
    if p.is_file():
        return p
    folder = Path(project_dir) / TRADES_DIR
    for cand in (folder / name_or_path, folder / f"{name_or_path}.yaml"):
        if cand.is_file():
            return cand
    names = trade_names(project_dir)
    close = difflib.get_close_matches(name_or_path, names, n=3, cutoff=0.6)
    hint = (f"; did you mean {', '.join(close)}?" if close else
            f"; trades in {folder}: {', '.join(names)}" if names else
            f"; no trades in {folder} (create one with 'fgs-verify new trade NAME')")
    raise SpecError(Issue(str(name_or_path), *NO_PLACE, f"trade {name_or_path!r} not found"
                                                        f"{hint}"))


def _view(doc: YamlDocument, mapping: dict[tuple, tuple], home: tuple) -> YamlDocument:
    """``doc`` seen through a key mapping (case key prefix -> trade key prefix), so a
    problem of the synthetic case is located where the trade file wrote it."""
    locs: dict[tuple, tuple[int, int]] = {(): doc.locate(home)}
    keys: dict[tuple, tuple[int, int]] = {(): doc.locate(home, at_key=True)}
    for ours, theirs in mapping.items():
        for table, out in ((doc.locations, locs), (doc.key_locations, keys)):
            for kp, loc in table.items():
                if kp[:len(theirs)] == theirs:
                    out[ours + kp[len(theirs):]] = loc
            if theirs not in table:
                out.setdefault(ours, doc.locate(theirs, at_key=table is doc.key_locations))
    return YamlDocument(path=doc.path, data=None, locations=locs, key_locations=keys,
                        text=doc.text)


def _case_id(name: str) -> str:
    return "TRADE-" + name.upper()


def _base_case(spec: TradeSpec, doc: YamlDocument, project: Project, registry
               ) -> tuple[LoadedCase, LoadedModel]:
    from ..verify.links import resolve_case
    from ..verify.schema import CaseSpec

    base = spec.base
    if base.case is not None:
        loaded = project.cases.get(base.case)
        if loaded is None:
            close = difflib.get_close_matches(base.case, sorted(project.cases), n=3, cutoff=0.6)
            hint = (f"; did you mean {', '.join(close)}?" if close else
                    "; 'fgs-verify list cases' shows the ids")
            raise SpecError(doc.issue(("base", "case"), f"unknown verification case "
                                                        f"{base.case!r}{hint}"))
        if not spec.criteria:
            return loaded, project.models[loaded.model_path]
        data = {**loaded.spec.model_dump(mode="json"), "verifies": list(spec.criteria)}
        mapping = {("verifies",): ("criteria",)}
        home = ("base", "case")
    else:
        data = {"id": _case_id(spec.name), "title": spec.title, "verifies": list(spec.criteria),
                "scenario": base.scenario.model_dump(mode="json"),
                "window": base.window.model_dump(mode="json"), "metric": base.metric,
                "conditions": dict(base.conditions), "statistic": base.statistic}
        mapping = {("verifies",): ("criteria",), ("scenario",): ("base", "scenario"),
                   ("window",): ("base", "window"), ("metric",): ("base", "metric"),
                   ("conditions",): ("base", "conditions"),
                   ("statistic",): ("base", "statistic")}
        home = ("base",)
    view = _view(doc, mapping, home)
    case_spec = validate_document(YamlDocument(view.path, data, view.locations,
                                               view.key_locations), CaseSpec)
    issues: list[Issue] = []
    models: dict[str, Any] = {}
    hashes: dict[str, str] = {}
    resolved = resolve_case(project.root, case_spec, view, project.requirements, registry,
                            issues, models, hashes)
    if any(i.severity == "error" for i in issues):
        raise SpecError(issues)
    case = LoadedCase(spec=case_spec, document=view, sha256=file_digest(doc.path),
                      claimed=(), **resolved)
    return case, models[case.model_path]


def _model_problem(doc: YamlDocument, setting: Setting) -> str | None:
    """Why the base model with ``setting`` does not validate (None when it does)."""
    from ..spec.model import ModelSpec
    from ..spec.overrides import apply_overrides, override_data

    try:
        ModelSpec.model_validate(override_data(doc.data, setting.overrides, doc.path))
        return None
    except (ValidationError, SpecError):
        pass
    try:
        validate_document(apply_overrides(doc, setting.overrides), ModelSpec)
    except SpecError as exc:
        return "; ".join(i.message for i in exc.issues)
    return None


def scenario_with(case: LoadedCase, updates: dict[str, Any]):
    """The case's scenario with ``updates`` (a point's scenario settings), validated;
    ``ValueError`` with the field's message when a value does not fit."""
    from ..spec.validation import _describe
    from ..verify.schema import Scenario

    if not updates:
        return case.spec.scenario
    try:
        return Scenario.model_validate({**case.spec.scenario.model_dump(mode="json"),
                                        **updates})
    except ValidationError as exc:
        raise ValueError("; ".join(_describe({**e, "loc": ("scenario", *e["loc"])})
                                   for e in exc.errors(include_url=False))) from None


def _check_values(spec: TradeSpec, doc: YamlDocument, targets, case: LoadedCase,
                  model: LoadedModel) -> None:
    issues: list[Issue] = []
    for i, (f, ts) in enumerate(zip(spec.factors, targets, strict=True)):
        values = checked_values(f)
        for v, where in zip(values, value_locations(f, i, values), strict=True):
            try:
                setting = setting_of(ts, v)
                scenario_with(case, setting.scenario)
            except ValueError as exc:
                issues.append(doc.issue(where, f"factor {f.key!r} = {v!r}: {exc}"))
                continue
            problem = _model_problem(model.document, setting)
            if problem:
                issues.append(doc.issue(where, f"factor {f.key!r} = {v!r} gives an invalid "
                                               f"model: {problem}"))
    if issues:
        raise SpecError(issues)


def _points(spec: TradeSpec, doc: YamlDocument, targets, case: LoadedCase,
            model: LoadedModel, max_points: int | None) -> list[Point]:
    points, issues = [], []
    for index, values in enumerate(design_points(spec, doc, max_points)):
        setting = merge([setting_of(ts, v) for ts, v in zip(targets, values, strict=True)])
        points.append(Point(index, tuple(values), setting))
        if len(issues) >= 5:
            continue   # a handful of bad combinations says enough
        where = ", ".join(f"{f.key} = {v!r}" for f, v in zip(spec.factors, values, strict=True))
        try:
            scenario_with(case, setting.scenario)
            problem = _model_problem(model.document, setting)
        except ValueError as exc:
            problem = str(exc)
        if problem:
            issues.append(doc.issue(("factors",), f"point {index} ({where}) gives an invalid "
                                                  f"model: {problem}", at_key=True))
    if issues:
        raise SpecError(issues)
    return points


def _criterion_setting(project: Project, case: LoadedCase, name: str) -> float | None:
    """``probability`` / ``confidence`` stated by a linked criterion (issue 10), if any."""
    for link in case.links:
        req = project.requirements.get(link.requirement_id)
        for crit in req.spec.criteria if req else ():
            if crit.id == link.criterion_id and getattr(crit, name, None) is not None:
                return float(getattr(crit, name))
    return None


def input_digests(project: Project, case: LoadedCase, model: LoadedModel) -> dict[str, Any]:
    """Canonical content digests of a case, its model and its linked requirements (what a
    stored study result depends on besides its own spec; also robust cases')."""
    from ..campaign.fingerprint import digest

    def of(m) -> str:
        return digest(m.model_dump(mode="json"))

    reqs = {link.requirement_id: project.requirements[link.requirement_id]
            for link in case.links}
    return {"case": of(case.spec), "model": of(model.spec),
            "requirements": {rid: of(r.spec) for rid, r in sorted(reqs.items())}}


def _digests(spec: TradeSpec, project: Project, case: LoadedCase, model: LoadedModel
             ) -> tuple[dict[str, Any], dict[str, str]]:
    """Canonical content digests of what the result depends on (a comment or a key order
    never changes them) and the digests (``sha256:<hex>``) of the files behind them."""
    from ..campaign.fingerprint import digest

    reqs = {link.requirement_id: project.requirements[link.requirement_id]
            for link in case.links}
    digests = {"trade": digest(spec.model_dump(mode="json")),
               **input_digests(project, case, model)}
    root = project.root
    paths = [case.document.path if spec.base.case is None else
             project.cases[spec.base.case].path, model.path, *(r.path for r in reqs.values())]
    files = {relative_path(p, root): file_digest(p) for p in dict.fromkeys(paths)}
    return digests, files


def load_trade(name_or_path: str | Path, project_dir: str | Path = ".", *, registry=None,
               max_points: int | None = None, runs: int | None = None,
               project: Project | None = None) -> TradePlan:
    """Validate a trade and resolve it against the project (see the module docstring).

    ``max_points`` (``--points``) thins the grid / sets the sample size; ``runs``
    (``--runs``) replaces the runs per point (the verdict may then be inconclusive).
    """
    from ..pointing.statistics import zero_failure_runs

    if registry is None:
        from ..verify.builtin import default_registry
        registry = default_registry()
    path = resolve_trade_path(str(name_or_path), project_dir)
    doc = load_yaml(path)
    spec = validate_document(doc, TradeSpec)
    if path.stem != spec.name:
        raise SpecError(doc.issue(("name",), f"name {spec.name!r} does not match the file name "
                                             f"{path.name!r}; rename the file to "
                                             f"{spec.name}.yaml"))
    if project is None:
        project = load_project(project_dir, registry)
    project.raise_for_errors()
    case, model = _base_case(spec, doc, project, registry)
    if not case.links:
        raise SpecError(doc.issue(("criteria",) if spec.criteria else ("base",),
                                  "the base links to no requirement criterion: nothing to "
                                  "judge (give 'criteria', e.g. [GB-FGS-010])"))
    targets = factor_targets(spec, doc)
    _check_values(spec, doc, targets, case, model)
    points = _points(spec, doc, targets, case, model, max_points)
    metric = registry[case.spec.metric]
    needs_sim = metric.needs_simulation(case.conditions)
    probability = (spec.probability or _criterion_setting(project, case, "probability")
                   or DEFAULT_PROBABILITY)
    confidence = (spec.confidence or _criterion_setting(project, case, "confidence")
                  or DEFAULT_CONFIDENCE)
    needed = int(zero_failure_runs(probability, confidence))
    mc = spec.monte_carlo
    n_runs = runs if runs is not None else (needed if mc.runs == "auto" else mc.runs)
    first = mc.seed if mc.seed is not None else case.spec.scenario.monte_carlo.seed
    seeds = tuple(range(first, first + n_runs)) if needs_sim else ()
    digests, files = _digests(spec, project, case, model)
    files[relative_path(path, project.root)] = file_digest(path)
    return TradePlan(spec=spec, document=doc, project=project, registry=registry, case=case,
                     model=model, points=tuple(points), targets=tuple(map(tuple, targets)),
                     seeds=seeds, runs_needed=needed, probability=probability,
                     confidence=confidence, needs_simulation=needs_sim, unit=metric.unit,
                     digests=digests, files=files)
