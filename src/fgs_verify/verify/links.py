"""Cross-checks of one verification case against requirements, metrics, units and models."""

from __future__ import annotations

import difflib
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from .. import units
from ..campaign.fingerprint import file_digest
from ..errors import Issue, SpecError
from ..spec.loader import is_model_path, load_model, resolve_model_path
from ..spec.validation import _describe
from ..spec.yaml_source import YamlDocument
from .metrics import Metric, MetricRegistry
from .schema import CaseSpec, split_link


@dataclass(frozen=True)
class ResolvedLink:
    """A case -> criterion link with the threshold converted to the metric's unit."""

    requirement_id: str
    criterion_id: str
    operator: str
    threshold: float
    threshold_text: str
    #: the criterion itself (its pointing index and statistical fields)
    criterion: Any = None

    @property
    def is_statistical(self) -> bool:
        """True for a confidence-bounded criterion (probability and confidence given)."""
        return self.criterion is not None and self.criterion.is_statistical


#: Significant digits kept after a unit conversion. Scale factors such as arcsec -> mas
#: leave binary round-off (0.03 arcsec -> 29.999999999999996 mas); rounding it away makes
#: ``"0.03 arcsec"`` and ``"30 mas"`` the same threshold, so a verdict never depends on the
#: unit a requirement was written in.
CONVERTED_DIGITS = 15


def threshold_in_unit(text: str, unit: str) -> float:
    """``"0.03 arcsec"`` in ``unit`` (``"mas"`` -> 30.0); ``ValueError`` if it does not fit.

    The result is rounded to :data:`CONVERTED_DIGITS` significant digits; a non-finite
    threshold (``nan``, ``inf``) is a ``ValueError``.
    """
    try:
        q = units.parse_quantity(text)
    except ValueError as exc:
        # astropy's text goes on about defining custom units in Python: keep its first part.
        why = str(exc).split(".  ")[0].split(": ", 1)[-1].rstrip(".")
        raise ValueError(f"cannot parse quantity {text!r}: {why}; write a number and a unit, "
                         "e.g. '0.03 arcsec', '30 mas', '0.18 deg2', '310 s' or a bare "
                         "number (dimensionless)") from None
    try:
        value = units.convert(q, unit)
    except ValueError:
        target = unit or "dimensionless"
        raise ValueError(f"threshold {text!r} ({q.unit.physical_type}) does not convert to "
                         f"the metric's unit {target!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"threshold {text!r} is not a finite number")
    return float(f"{value:.{CONVERTED_DIGITS}g}")


def _resolve_links(spec: CaseSpec, doc: YamlDocument, reqs, metric: Metric | None,
                   issues: list[Issue], broken: set[str]) -> list[tuple[Any, Any, int]]:
    """(requirement, criterion, link index) for every valid link."""
    out = []
    for i, link in enumerate(spec.verifies):
        rid, cid = split_link(link)
        req = reqs.get(rid)
        if req is None and rid in broken:
            continue   # the requirement file itself is invalid and already reported
        if req is None:
            close = difflib.get_close_matches(rid, sorted(reqs), n=3, cutoff=0.6)
            hint = f"; did you mean {', '.join(repr(c) for c in close)}?" if close else ""
            issues.append(doc.issue(("verifies", i), f"link to unknown requirement {rid!r}{hint}"))
            continue
        crits = req.spec.criteria
        names = ", ".join(f"{rid}#{c.id}" for c in crits)
        if cid is not None:
            match = [c for c in crits if c.id == cid]
            if not match:
                issues.append(doc.issue(("verifies", i), f"requirement {rid} has no criterion "
                                                         f"{cid!r}; its criteria: {names}"))
                continue
        else:
            match = ([c for c in crits if c.metric == spec.metric] if len(crits) > 1 else
                     list(crits))
            if len(match) != 1:
                issues.append(doc.issue(("verifies", i),
                                        f"requirement {rid} has {len(crits)} criteria; name one "
                                        f"as REQ#criterion: {names}"))
                continue
        crit = match[0]
        if crit.metric != spec.metric:
            issues.append(doc.issue(("metric",), f"case metric {spec.metric!r} differs from "
                                                  f"the metric {crit.metric!r} of {rid}#{crit.id}"))
            continue
        out.append((req, crit, i))
    return out


def _check_criterion(req, ci: int, crit, metric: Metric, issues: list[Issue]) -> float | None:
    try:
        return threshold_in_unit(crit.threshold, metric.unit)
    except ValueError as exc:
        issues.append(req.document.issue(("criteria", ci, "threshold"), str(exc)))
        return None


def claimed_links(spec: CaseSpec, reqs) -> tuple[tuple[str, str], ...]:
    """(requirement id, criterion id) of every link that names an existing criterion.

    Independent of the metric, units and conditions, so a case whose threshold or metric is
    broken (an error reported on its own) still counts as covering what it links to.
    """
    out: list[tuple[str, str]] = []
    for link in spec.verifies:
        rid, cid = split_link(link)
        req = reqs.get(rid)
        if req is None:
            continue
        crits = req.spec.criteria
        if cid is None:
            match = [c for c in crits if c.metric == spec.metric] if len(crits) > 1 else crits
            if len(match) != 1:
                continue
            cid = match[0].id
        elif not any(c.id == cid for c in crits):
            continue
        out.append((rid, cid))
    return tuple(dict.fromkeys(out))


def _merge_conditions(spec: CaseSpec, doc: YamlDocument, linked, metric: Metric,
                      issues: list[Issue], complete: bool = True):
    """Merge the linked criteria's conditions with the case's and validate them.

    ``complete`` False (a link did not resolve): conditions a criterion would have supplied
    may be missing, so "missing field" errors are not reported (they would only repeat the
    link error on a valid file).
    """
    merged: dict[str, Any] = {}
    origin: dict[str, tuple[YamlDocument, tuple]] = {}
    for req, crit, _ in linked:
        ci = req.spec.criteria.index(crit)
        for key, value in crit.conditions.items():
            if key in merged and merged[key] != value:
                issues.append(doc.issue(("verifies",), f"linked criteria disagree on condition "
                                                       f"{key!r} ({merged[key]!r} vs {value!r}); "
                                                       "split the case"))
                return None
            merged[key] = value
            origin[key] = (req.document, ("criteria", ci, "conditions", key))
    for key, value in spec.conditions.items():
        if key in merged and merged[key] != value:
            issues.append(doc.issue(("conditions", key),
                                    f"condition {key!r} = {value!r} contradicts the linked "
                                    f"criterion's {merged[key]!r}"))
            return None
        merged[key] = value
        origin[key] = (doc, ("conditions", key))
    try:
        return metric.conditions.model_validate(merged)
    except ValidationError as exc:
        for err in exc.errors(include_url=False):
            loc = tuple(err["loc"])
            src_doc, prefix = origin.get(loc[0], (doc, ("conditions",))) if loc else (
                doc, ("conditions",))
            if err.get("type") == "extra_forbidden" and src_doc is not doc:
                continue   # an unknown key in a requirement is reported with the requirement
            if err.get("type") == "missing" and not complete:
                continue   # follows from an unresolved link, reported already
            rest = loc[1:] if loc and loc[0] in origin else loc
            msg = _describe({**err, "loc": ("conditions",) + tuple(loc)})
            allowed = ", ".join(metric.conditions.model_fields) or "none"
            issues.append(src_doc.issue(prefix + tuple(rest),
                                        f"{msg} (conditions of metric {metric.name}: "
                                        f"{allowed})"))
        return None


def _monte_carlo_runs(spec: CaseSpec, doc: YamlDocument, criteria: list,
                      issues: list[Issue], complete: bool = True) -> int:
    """The case's runs per elevation: ``monte_carlo.runs``, or for ``auto`` the zero-failure
    count of its statistical criteria (the most demanding one); checks that statistical and
    plain criteria are not mixed and that a statistic is not stated for statistical ones."""
    stat = [c for c in criteria if c.is_statistical]
    if stat and len(stat) != len(criteria):
        issues.append(doc.issue(("verifies",), "the case links criteria with probability/"
                                               "confidence and criteria without; split the "
                                               "case (their verdicts are made differently)"))
    if stat and spec.statistic != "value":
        issues.append(doc.issue(("statistic",), f"statistic {spec.statistic!r} does not apply: "
                                                "the linked criteria state probability and "
                                                "confidence (the verdict is the Clopper-Pearson "
                                                "bound over the runs); remove 'statistic'"))
    runs = spec.scenario.monte_carlo.runs
    if runs != "auto":
        return int(runs)
    if not stat:
        if not complete:   # a link did not resolve (reported): it may be the statistical one
            return 1
        issues.append(doc.issue(("scenario", "monte_carlo", "runs"),
                                "runs: auto needs a linked criterion with probability and "
                                "confidence (it takes the zero-failure run count they need)"))
        return 1
    from ..pointing.sizing import zero_failure_runs   # standard library only

    return max(zero_failure_runs(c.probability, c.confidence) for c in stat)


def _check_scenario(spec: CaseSpec, doc: YamlDocument, needs_sim: bool,
                    issues: list[Issue], runs: int = 1, statistical: bool = False) -> None:
    sc = spec.scenario
    if needs_sim:
        for name in ("controller", "sensors", "duration_s"):
            if getattr(sc, name) is None:
                issues.append(doc.issue(("scenario",), f"metric {spec.metric} needs a "
                                                       f"simulation: scenario.{name} is missing"))
        if sc.duration_s is not None and spec.window.settle_s >= sc.duration_s:
            issues.append(doc.issue(("window", "settle_s"),
                                    f"window.settle_s = {spec.window.settle_s:g} s leaves no "
                                    f"window in scenario.duration_s = {sc.duration_s:g} s"))
    n_runs = (runs if needs_sim else 1) * len(sc.elevations_deg)
    if spec.statistic == "value" and n_runs > 1 and not statistical:
        issues.append(doc.issue(("statistic",), f"statistic 'value' needs exactly one run, "
                                                f"but the case has {n_runs} (seeds x "
                                                "elevations); use mean, median, p95, max or min"))


def case_disturbance_path(spec: CaseSpec, doc: YamlDocument) -> Path | None:
    """The telemetry file a case replays (relative paths from the case file's folder), or
    None for the synthetic disturbance."""
    dist = spec.scenario.disturbance
    if dist == "synthetic":
        return None
    p = Path(dist)
    return p if p.is_absolute() else Path(os.path.normpath(Path(doc.path).parent / p))


def _check_disturbance(spec: CaseSpec, doc: YamlDocument, issues: list[Issue]) -> str | None:
    """A replayed disturbance must name an existing telemetry file, found now rather than as
    a case error after the other simulations ran; returns its path."""
    path = case_disturbance_path(spec, doc)
    if path is None:
        return None
    try:
        ok = path.is_file()
    except OSError as exc:   # e.g. a name too long for the file system
        ok, why = False, f" ({exc.strerror or exc})"
    else:
        why = ""
    if ok:
        why = _telemetry_sniff(path)
        ok = not why
    if not ok:
        issues.append(doc.issue(("scenario", "disturbance"),
                                f"disturbance {spec.scenario.disturbance[:80]!r} is neither "
                                f"'synthetic' nor a telemetry file{why} (looked for "
                                f"{str(path)[:200]}; a relative path starts from the case "
                                "file's folder)"))
        return None
    return str(path)


def _telemetry_sniff(path: Path) -> str:
    """'' when ``path`` looks like fgs-verify telemetry v1 (a ``.csv`` whose first line is
    the magic comment, or a ``.npz`` zip archive), else why not, in parentheses. Reads at
    most a few hundred bytes: the full, located check is the reader's, at run time."""
    from ..disturbance.telemetry_model import MAGIC

    suffix = path.suffix.lower()
    try:
        with open(path, "rb") as fh:
            head = fh.read(len(MAGIC) + 8)
    except OSError as exc:
        return f" ({exc.strerror or exc})"
    if suffix == ".csv":
        first = head.split(b"\n", 1)[0].strip()
        if first != f"# {MAGIC}".encode():
            return f" (its first line is not '# {MAGIC}')"
        return ""
    if suffix == ".npz":
        return "" if head.startswith(b"PK") else " (not a zip archive, as .npz files are)"
    return f" (suffix {path.suffix or 'none'!r}: telemetry files are .csv or .npz)"


def _inside(path: Path, root: Path) -> bool:
    """True when ``path`` (normalised, links not followed) lies inside ``root``."""
    try:
        Path(os.path.abspath(path)).relative_to(os.path.abspath(root))
    except ValueError:
        return False
    return True


def _load_case_model(root: Path, spec: CaseSpec, doc: YamlDocument, issues: list[Issue],
                     models: dict, model_hashes: dict, overrides=()) -> str | None:
    ref = spec.scenario.model
    case_dir = Path(doc.path).parent
    if is_model_path(ref) and not Path(ref).is_absolute() and not _inside(case_dir / ref, root):
        issues.append(doc.issue(("scenario", "model"),
                                f"model path {ref[:80]!r} leads outside the project; name a "
                                "model (models/NAME.yaml or a built-in) or a file inside the "
                                "project, relative to this case file"))
        return None
    try:
        path = resolve_model_path(ref, root, relative_to=case_dir)
    except SpecError as exc:
        issues.append(doc.issue(("scenario", "model"), exc.issues[0].message))
        return None
    key = str(path)
    if key not in models and key not in model_hashes:
        try:
            models[key] = load_model(path, root, overrides=overrides)
        except SpecError as exc:
            issues.extend(exc.issues)
        model_hashes[key] = file_digest(path)
    return key if key in models else None


def resolve_case(root: Path, spec: CaseSpec, doc: YamlDocument, reqs, registry: MetricRegistry,
                 issues: list[Issue], models: dict, model_hashes: dict,
                 broken: set[str] = frozenset(), overrides=()) -> dict[str, Any]:
    """Check ``spec`` against everything else; return the LoadedCase fields it resolves
    (``overrides``: ``--set`` values applied to the case's model)."""
    model_path = _load_case_model(root, spec, doc, issues, models, model_hashes, overrides)
    disturbance_path = None
    if spec.metric not in registry:
        issues.append(doc.issue(("metric",), registry.unknown_message(spec.metric)))
        return {"model_path": model_path}
    metric = registry[spec.metric]
    linked = _resolve_links(spec, doc, reqs, metric, issues, broken)
    links = []
    for req, crit, _ in linked:
        value = _check_criterion(req, req.spec.criteria.index(crit), crit, metric, issues)
        if value is not None:
            links.append(ResolvedLink(req.spec.id, crit.id, crit.operator, value,
                                      crit.threshold, crit))
    conditions = _merge_conditions(spec, doc, linked, metric, issues,
                                   complete=len(linked) == len(spec.verifies))
    runs = _monte_carlo_runs(spec, doc, [crit for _, crit, _ in linked], issues,
                             complete=len(linked) == len(spec.verifies))
    if conditions is not None:
        needs_sim = metric.needs_simulation(conditions)
        _check_scenario(spec, doc, needs_sim, issues, runs,
                        statistical=any(c.is_statistical for _, c, _ in linked))
        if needs_sim and model_path in models and spec.scenario.duration_s is not None:
            from ..spec.limits import run_length_problem   # the simulator's tick limit
            too_long = run_length_problem(spec.scenario.duration_s,
                                          models[model_path].spec.control.base_rate_hz)
            if too_long:
                issues.append(doc.issue(("scenario", "duration_s"), too_long))
        if needs_sim:
            disturbance_path = _check_disturbance(spec, doc, issues)
    uncertainty = 0.0
    if spec.margin_uncertainty is not None:
        try:
            uncertainty = abs(threshold_in_unit(spec.margin_uncertainty, metric.unit))
        except ValueError as exc:
            issues.append(doc.issue(("uncertainty",), str(exc).replace("threshold",
                                                                        "uncertainty")))
    return {"links": tuple(links), "conditions": conditions, "model_path": model_path,
            "disturbance_path": disturbance_path, "runs": runs,
            "uncertainty": uncertainty}
