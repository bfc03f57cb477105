"""Evaluate design points with the verification runner (not a copy of it).

A point is the base case with the point's overrides applied to its model and its scenario
settings to its scenario. All points of a look go to
:func:`fgs_verify.verify.runner.run_cases` together, as the cases of one project (one case
and one model per point), so the runner's executor (serial, processes, Dask) spreads every
point's seeds over the workers and its result cache reuses runs it has seen. Every point
runs the same seeds (common random numbers), so a point reproduces
``fgs-verify simulate --set ... --seed S`` bit for bit.

Runs go in two looks: the first :data:`EARLY_LOOK_RUNS` seeds of every point, then the
rest for the points still open. A point stops after the first look only when it clearly
fails (the fail test at the stricter confidence ``1 - (1 - c)/10``,
:func:`~fgs_verify.trade.verdict.clearly_fails`): a clear failure is decided with few
runs, a pass always needs every planned run (it is never decided early), and the early
look adds at most a tenth of ``1 - c`` to the false-fail rate. ``early=False`` turns it off.
Results depend neither on the executor nor on the number of workers.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..campaign.montecarlo import run_statistic
from ..verify.verdicts import worst_verdict
from .plan import Point, TradePlan, scenario_with
from .verdict import clearly_fails, judge, meets

#: Runs of a point's first look (a clear failure stops there).
EARLY_LOOK_RUNS = 10


@dataclass(frozen=True)
class PointResult:
    """What a design point showed. ``value``: the base's statistic (e.g. p95) over the runs,
    in ``unit``; ``verdict`` with the fraction of runs meeting the binding criterion and its
    one-sided Clopper-Pearson bounds; ``bound_value`` / ``optimistic_value``: the values that
    decide pass / not-fail (:mod:`fgs_verify.trade.verdict`); ``run_values``: one per run,
    in run order (seed-major, then elevation)."""

    index: int
    factors: dict[str, Any]
    value: float | None
    unit: str
    verdict: str
    reason: str = ""
    fraction: float | None = None
    fraction_lower: float | None = None
    fraction_upper: float | None = None
    units_meeting: int | None = None
    runs_needed: int | None = None
    bound_value: float | None = None
    optimistic_value: float | None = None
    run_values: tuple[float, ...] = ()
    seeds: tuple[int, ...] = ()
    checks: tuple[tuple[str, str], ...] = ()
    decided_early: bool = False

    @property
    def runs(self) -> int:
        return len(self.run_values)


def point_model(plan: TradePlan, point: Point):
    """The base model with the point's overrides, validated (a LoadedModel)."""
    from ..spec.loader import LoadedModel
    from ..spec.model import ModelSpec
    from ..spec.overrides import apply_overrides
    from ..spec.validation import validate_document

    if not point.setting.overrides:
        return plan.model
    doc = apply_overrides(plan.model.document, point.setting.overrides)
    return LoadedModel(spec=validate_document(doc, ModelSpec), document=doc)


def _model_key(plan: TradePlan, point: Point) -> str:
    """The project's model key of a point: the base path, tagged by the overrides (points
    with the same model changes share one model)."""
    if not point.setting.overrides:
        return str(plan.case.model_path)
    tag = ";".join(f"{o.path_text}={o.value!r}" for o in point.setting.overrides)
    return f"{plan.case.model_path}#{tag}"


def points_project(plan: TradePlan, points: Sequence[Point], seeds: Sequence[int] | None):
    """(project, cases): one case per point (id ``<base>-P<index>``) with the point's
    scenario settings and ``seeds`` (consecutive; None: the base's), over its model."""
    from ..verify.schema import MonteCarlo

    models: dict[str, Any] = {}
    cases = []
    for point in points:
        key = _model_key(plan, point)
        if key not in models:
            models[key] = point_model(plan, point)
        scenario = scenario_with(plan.case, point.setting.scenario)
        if seeds:
            scenario = scenario.model_copy(update={"monte_carlo": MonteCarlo(
                runs=len(seeds), seed=int(seeds[0]))})
        spec = plan.case.spec.model_copy(update={
            "scenario": scenario, "id": f"{plan.case.spec.id}-P{point.index:05d}"})
        runs = len(seeds) if seeds else plan.case.runs
        cases.append(dataclasses.replace(plan.case, spec=spec, model_path=key, runs=runs,
                                         model_changes=tuple(point.setting.overrides)))
    project = dataclasses.replace(plan.project, cases={c.spec.id: c for c in cases},
                                  models=models)
    return project, cases


def binding_link(plan: TradePlan):
    """The criterion the boundary is drawn for: the most demanding threshold when the
    linked criteria bound the same side, else the first."""
    links = plan.case.links
    if all(link.operator in ("<", "<=") for link in links):
        return min(links, key=lambda link: link.threshold)
    if all(link.operator in (">", ">=") for link in links):
        return max(links, key=lambda link: link.threshold)
    return links[0]


def _windowed_statistics(link, runs: Sequence) -> dict | None:
    """The verification's statistical verdict of ``link`` on the runs' per-window values
    (:func:`fgs_verify.verify.statistical.judge_statistical`), when the criterion is
    statistical and a run has more than one window; None otherwise (then a run's value, its
    worst window, is the unit, which is the same count)."""
    ref = (link.requirement_id, link.criterion_id)
    if not link.is_statistical or not runs or not all(
            r.windows and ref in r.windows for r in runs):
        return None
    per_run = [r.windows[ref] for r in runs]
    if all(len(w) == 1 for w in per_run):
        return None
    from ..verify.statistical import judge_statistical

    return judge_statistical(per_run, link).statistics


def _windowed_verdict(link, runs: Sequence) -> str | None:
    stats = _windowed_statistics(link, runs)
    return None if stats is None else stats["verdict"]


def point_result(plan: TradePlan, point: Point, runs: Sequence, unit: str,
                 decided_early: bool = False) -> PointResult:
    """point -> (value, unit, verdict, fraction_lower, per-run values), from the runner's
    run outcomes (``RunOutcome``: ``status``, ``value``, ``seed``). The one place that reads
    the runner's output: when its outcomes carry confidence-bounded statistics, read them
    here."""
    base = dict(index=point.index, factors=plan.factors_of(point), unit=unit,
                seeds=tuple(sorted({r.seed for r in runs if r.seed is not None})))
    bad = [r for r in runs if r.status != "ok"]
    if bad or not runs:
        why = bad[0].reason if bad else "no runs"
        more = f" ({len(bad)} of {len(runs)} runs)" if len(runs) > 1 else ""
        return PointResult(value=None, verdict=bad[0].status if bad else "error",
                           reason=why + more, **base)
    values = [float(r.value) for r in runs]
    name = plan.case.spec.statistic
    value = run_statistic(values, "max" if name == "value" and len(values) > 1 else name)
    checks = []
    for link in plan.case.links:
        label = f"{link.requirement_id}#{link.criterion_id}"
        if plan.needs_simulation:
            checks.append((label, _windowed_verdict(link, runs) or judge(
                values, link.operator, link.threshold, plan.probability,
                plan.confidence).verdict))
        else:
            ok = bool(meets(values, link.operator, link.threshold).all())
            checks.append((label, "pass" if ok else "fail"))
    link = binding_link(plan)
    if not plan.needs_simulation:   # deterministic (optics): every evaluation must meet it
        k = int(meets(values, link.operator, link.threshold).sum())
        return PointResult(value=value, verdict=worst_verdict(v for _, v in checks),
                           fraction=k / len(values), units_meeting=k,
                           bound_value=value, optimistic_value=value,
                           run_values=tuple(values), checks=tuple(checks), **base)
    pv = judge(values, link.operator, link.threshold, plan.probability, plan.confidence)
    windowed = _windowed_statistics(link, runs)
    if windowed is not None:   # several windows per run: count them as the verification does
        pv = dataclasses.replace(pv, **{k: windowed[k] for k in (
            "verdict", "fraction", "fraction_lower", "fraction_upper", "runs_needed")},
            units_meeting=windowed["units_meeting"], explanation=windowed["explanation"])
    reason = pv.explanation + (f" (stopped after the early look of {len(values)} runs: a "
                               "clear failure)" if decided_early else "")
    return PointResult(value=value, verdict=worst_verdict(v for _, v in checks),
                       reason=reason, fraction=pv.fraction, fraction_lower=pv.fraction_lower,
                       fraction_upper=pv.fraction_upper, units_meeting=pv.units_meeting,
                       runs_needed=pv.runs_needed, bound_value=pv.bound_value,
                       optimistic_value=pv.optimistic_value, run_values=tuple(values),
                       checks=tuple(checks), decided_early=decided_early, **base)


#: Points per runner call (bounds the models held at once for large sampled designs).
POINTS_PER_CALL = 256


def _run_look(plan: TradePlan, points: list[Point], seeds, **runner) -> list:
    from ..verify.runner import run_cases

    outcomes = []
    for i in range(0, len(points), POINTS_PER_CALL):
        project, cases = points_project(plan, points[i:i + POINTS_PER_CALL], seeds)
        got, _ = run_cases(project, plan.registry, cases, **runner)
        outcomes.extend(got)
    return outcomes


def evaluate_points(plan: TradePlan, *, jobs: int = 1, executor=None, cache=None,
                    progress: bool | str | None = False, early: bool = True
                    ) -> list[PointResult]:
    """Every point of ``plan``, in point order (see the module docstring).

    ``executor`` (an open ``Executor`` or an ``ExecutorSpec``; default: ``jobs`` processes
    when ``jobs`` > 1; a ``MockExecutor`` in tests), ``cache`` and ``progress`` go to the
    runner.
    """
    points = list(plan.points)
    seeds = list(plan.seeds)
    looks = ([seeds[:EARLY_LOOK_RUNS], seeds[EARLY_LOOK_RUNS:]]
             if plan.needs_simulation and early and len(seeds) > EARLY_LOOK_RUNS
             else [seeds or None])
    if not hasattr(executor, "map"):   # open it once for both looks
        from ..campaign.executors import ExecutorSpec

        spec = executor or (ExecutorSpec("processes", jobs) if jobs > 1 else ExecutorSpec())
        with spec.open() as opened:
            return evaluate_points(plan, jobs=jobs, executor=opened, cache=cache,
                                   progress=progress, early=early)
    runner = dict(jobs=jobs, executor=executor, cache=cache, progress=progress)
    runs: dict[int, list] = {p.index: [] for p in points}
    units: dict[int, str] = {}
    early_fail: set[int] = set()
    link = binding_link(plan)
    active = points
    for n, look in enumerate(looks):
        if not active:
            break
        for point, outcome in zip(active, _run_look(plan, active, look, **runner),
                                  strict=True):
            runs[point.index].extend(outcome.runs)
            units[point.index] = outcome.unit
        if n + 1 < len(looks):
            still = []
            for point in active:
                got = runs[point.index]
                if any(r.status != "ok" for r in got):
                    continue
                if clearly_fails([r.value for r in got], link.operator, link.threshold,
                                 plan.probability, plan.confidence):
                    early_fail.add(point.index)
                else:
                    still.append(point)
            active = still
    return [point_result(plan, p, runs[p.index], units.get(p.index, plan.unit),
                         p.index in early_fail) for p in points]
