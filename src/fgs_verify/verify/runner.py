"""Evaluate verification cases: plan the runs, get a record per simulation, judge.

Order of work (one-way):

1. every selected case expands into runs (seed x elevation), grouped into scenarios
   (:mod:`.planning`); one simulation per (scenario, seed) serves every case sharing it;
2. each (scenario, seed) gets a run record (:mod:`.sim_runs`): from the result cache, or
   simulated on the chosen executor (serial, processes, Dask; a ``MockExecutor`` in tests);
3. each run's metric value is computed from its record, then the case's statistic, checks
   and verdict.

A case that crashes or yields NaN is ``error`` with the reason and the run goes on; a
missing API or model section makes it ``not_run`` with the reason.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass

from .metrics import MetricInconclusive, MetricInput, MetricRegistry, MetricUnavailable
from ..sim.scenario import Scenario
from .planning import (SIM_SECTIONS, PlannedRun, plan_cases, psd_plans, scenario_products,
                       select_cases, with_psd_runs)
from .project import LoadedCase, Project
from .sim_runs import CampaignLog, engine_records
from ..campaign.montecarlo import run_statistic
from .verdicts import MIN_RUNS, check_verdict, margin, worst_verdict

__all__ = ["SIM_SECTIONS", "CampaignLog", "CaseOutcome", "Check", "RunOutcome", "run_cases",
           "select_cases"]


@dataclass(frozen=True)
class RunOutcome:
    """One run of a case: ``status`` ok | not_run | inconclusive | error."""

    seed: int | None
    elevation_deg: float | None
    value: float | None
    status: str
    reason: str = ""
    #: per linked criterion ``(requirement, criterion)``: the run's per-window values in the
    #: metric's unit (pointing criteria), for the statistical verdicts
    windows: dict | None = None


@dataclass(frozen=True)
class Check:
    """The case value against one linked criterion (threshold in the metric's unit)."""

    requirement_id: str
    criterion_id: str
    operator: str
    threshold: float
    threshold_text: str
    verdict: str
    margin: float | None
    margin_pct: float | None
    #: statistical criteria: the check's own value (the P_C-quantile it counts), the
    #: Clopper-Pearson record and the pooled per-window values (empirical CDF)
    value: float | None = None
    statistics: dict | None = None
    window_values: tuple[float, ...] = ()


@dataclass(frozen=True)
class CaseOutcome:
    """Result of one case before rendering (see :mod:`fgs_verify.verify.results`)."""

    case: LoadedCase
    unit: str
    value: float | None
    verdict: str
    reason: str
    checks: tuple[Check, ...]
    runs: tuple[RunOutcome, ...]
    scenario_keys: tuple[Scenario, ...] = ()
    evidence: dict | None = None
    #: frequency-domain cross-check of statistical RPE criteria (see :mod:`.statistical`)
    cross_check: list[dict] | None = None


def _evaluate(metric, inp: MetricInput) -> tuple[float | None, str, str]:
    try:
        value = metric.compute(inp)
    except MetricUnavailable as exc:
        return None, "not_run", str(exc)
    except MetricInconclusive as exc:
        return None, "inconclusive", str(exc)
    except Exception as exc:  # a broken case is reported, the run goes on
        return None, "error", f"{type(exc).__name__}: {exc}"
    try:
        value = float(value)
    except (TypeError, ValueError):
        return None, "error", f"metric returned {value!r}, not a number"
    if not math.isfinite(value):
        return None, "error", f"metric {metric.name} returned a non-finite value ({value})"
    return value, "ok", ""


def _case_evidence(metric, inp: MetricInput, store: dict, case_id: str) -> None:
    """The metric's evidence curve from the case's first successful run (once per case)."""
    if metric.evidence is None or case_id in store:
        return
    try:
        store[case_id] = metric.evidence(inp)
    except Exception as exc:  # evidence is a figure: its failure never changes a verdict
        store[case_id] = {"error": f"{type(exc).__name__}: {exc}"}


def _aggregate(case: LoadedCase, unit: str, runs: list[RunOutcome],
               keys: tuple[Scenario, ...], max_runs: int | None = None,
               psd_products=()) -> CaseOutcome:
    spec = case.spec
    for status in ("error", "not_run", "inconclusive"):
        bad = [r for r in runs if r.status == status]
        if bad:
            more = f" ({len(bad)} of {len(runs)} runs)" if len(runs) > 1 else ""
            return CaseOutcome(case, unit, None, status, bad[0].reason + more, (), tuple(runs),
                               keys)
    if case.is_statistical:
        return _aggregate_statistical(case, unit, runs, keys, max_runs, psd_products)
    value = run_statistic([r.value for r in runs], spec.statistic)
    checks = []
    for link in case.links:
        m, pct = margin(value, link.operator, link.threshold)
        checks.append(Check(link.requirement_id, link.criterion_id, link.operator,
                            link.threshold, link.threshold_text,
                            check_verdict(value, link.operator, link.threshold,
                                          case.uncertainty), m, pct))
    if not checks:
        return CaseOutcome(case, unit, value, "inconclusive", "linked to no requirement "
                           "criterion: value reported, nothing to judge", (), tuple(runs), keys)
    verdict = worst_verdict(c.verdict for c in checks)
    reason = ""
    if verdict == "inconclusive":
        reason = (f"|margin| within the stated model uncertainty {case.uncertainty:g} {unit}")
    need = MIN_RUNS.get(spec.statistic, 1)
    if len(runs) < need and verdict in ("pass", "fail"):
        reason = (f"{spec.statistic} over {len(runs)} runs is not meaningful (needs >= {need}); "
                  f"the value would be a {verdict}")
        verdict = "inconclusive"
    return CaseOutcome(case, unit, value, verdict, reason, tuple(checks), tuple(runs), keys)


def _aggregate_statistical(case: LoadedCase, unit: str, runs: list[RunOutcome],
                           keys: tuple[Scenario, ...], max_runs: int | None,
                           psd_products=()) -> CaseOutcome:
    """Confidence-bounded verdicts, one per linked criterion (see :mod:`.statistical`);
    ``psd_products``: the PSD products of the case's PSD runs, for the cross-check."""
    import numpy as np

    from .statistical import cross_checks, judge_statistical

    capped = max_runs if max_runs is not None and max_runs < case.runs else None
    checks = []
    for link in case.links:
        ref = (link.requirement_id, link.criterion_id)
        per_run = [np.asarray(r.windows[ref]) if r.windows and ref in r.windows
                   else np.array([r.value]) for r in runs]
        sc = judge_statistical(per_run, link, capped_at=capped)
        m, pct = margin(sc.value, link.operator, link.threshold)
        checks.append(Check(link.requirement_id, link.criterion_id, link.operator,
                            link.threshold, link.threshold_text, sc.verdict, m, pct,
                            sc.value, sc.statistics, tuple(sc.window_values)))
    verdict = worst_verdict(c.verdict for c in checks)
    binding = min(checks, key=lambda c: (c.margin_pct if c.margin_pct is not None
                                         else c.margin))
    decisive = next((c for c in checks if c.verdict == verdict), binding)
    reason = decisive.statistics["explanation"]
    if capped is not None:
        reason += (f"; capped at {capped} of {case.runs} runs (--max-runs / --quick): a capped "
                   "case can be inconclusive, never pass by running less")
    return CaseOutcome(case, unit, binding.value, verdict, reason, tuple(checks), tuple(runs),
                       keys, cross_check=cross_checks(case, runs, psd_products) or None)


def _section_failures(project: Project, needs) -> dict:
    out = {}
    for key in needs:
        model = project.models[key.model]
        missing = [s for s in SIM_SECTIONS if getattr(model.spec, s, None) is None]
        if missing:
            out[key] = ("not_run", f"model {model.spec.name!r} has no "
                                   f"{', '.join(repr(m) for m in missing)} section(s) yet")
    return out


def run_cases(project: Project, registry: MetricRegistry, cases: Sequence[LoadedCase], *,
              jobs: int = 1, max_runs: int | None = None, progress: bool | str | None = False,
              executor=None, cache=None, log: CampaignLog | None = None,
              keep_evidence: bool = True, extra_requests: Sequence = ()
              ) -> tuple[list[CaseOutcome], dict]:
    """Evaluate ``cases``; returns their outcomes and ``{Scenario: scenario record}``.
    ``keep_evidence``: keep each scenario's first-seed series and the PSD cross-check runs
    for the report (robust design points do without: their runs store no signals).

    ``executor``: an ``ExecutorSpec`` / open ``Executor`` (default: serial, or ``jobs``
    processes when ``jobs`` > 1); ``cache``: a ``ResultCache`` or None (no caching);
    ``progress``: True / "bar", "lines" or False; ``log`` receives what ran;
    ``extra_requests``: campaign requests simulated with the cases' runs (the validation
    cases', :func:`fgs_verify.validation.prefetch.validation_requests`).
    """
    log = log if log is not None else CampaignLog()
    static_runs = static_evidence = None
    plans, needs = plan_cases(project, registry, cases, max_runs)
    # Design points of a robust study keep no evidence: no series, no PSD cross-check runs.
    psd = psd_plans(cases, plans, max_runs) if keep_evidence else {}
    needs = with_psd_runs(needs, psd)
    products = scenario_products(project, cases, plans, psd)
    if not keep_evidence:
        for sp in products.values():
            sp.seed_products.clear()
    failures = _section_failures(project, needs)
    todo = {k: v for k, v in needs.items() if k not in failures}
    extra = list(extra_requests)
    if executor is None:
        from ..campaign.executors import ExecutorSpec
        executor = ExecutorSpec("processes", jobs) if jobs > 1 else ExecutorSpec()
    if getattr(executor, "kind", "serial") != "serial" and (todo or extra):
        # the cases without simulations are evaluated while the workers simulate
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(1, thread_name_prefix="fgs-verify-cases") as pool:
            static = pool.submit(_static_outcomes, project, registry, cases, plans, cache)
            records, more = engine_records(project, todo, executor=executor, cache=cache,
                                           progress=progress, log=log, products=products,
                                           evidence=keep_evidence, extra=extra)
            static_runs, static_evidence = static.result()
    else:
        records, more = engine_records(project, todo, executor=executor, cache=cache,
                                       progress=progress, log=log, products=products,
                                       evidence=keep_evidence, extra=extra)
    failures.update(more)
    if static_runs is None:
        static_runs, static_evidence = _static_outcomes(project, registry, cases, plans,
                                                        cache)

    scenarios: dict[Scenario, dict] = {}
    outcomes_by_run: dict[tuple[str, int | None, float | None], RunOutcome] = {}
    evidence: dict[str, dict] = {}
    users = _run_users(cases, plans)
    for key, seeds in needs.items():
        first = records.get((key, seeds[0]))
        scenarios[key] = {"seeds": seeds,
                          "simulations": sum((key, s) in records for s in seeds),
                          "evidence": first.products.get("evidence") if first else None,
                          "status": failures[key][0] if key in failures else "ok"}
        for seed in seeds:
            rec = records.get((key, seed))
            if rec is not None:
                _evaluate_sim_runs(project, registry, users.get((key, seed), ()), key, seed,
                                   rec, outcomes_by_run, evidence)

    for case_id, ev in static_evidence.items():
        evidence.setdefault(case_id, ev)
    outcomes = []
    for case in cases:
        psd_products = [_psd_products(records[(k, s)]) for s, k in psd.get(case.spec.id, ())
                        if (k, s) in records]
        outcome = _case_outcome(case, registry, plans[case.spec.id], outcomes_by_run,
                                static_runs, failures, max_runs, psd_products)
        outcomes.append(dataclasses.replace(outcome, evidence=evidence.get(case.spec.id)))
    return outcomes, scenarios


def _static_outcomes(project, registry, cases: Sequence[LoadedCase], plans, cache=None
                     ) -> tuple[dict[tuple[str, int], RunOutcome], dict[str, dict]]:
    """The outcomes of every planned run without a simulation (key None), by (case id,
    index in its plan), and their cases' evidence. Reads the project only, so it may run on
    a thread while the simulations run. ``cache``: the run cache, beside which the outcomes
    are kept (:mod:`.static_cache`; None: evaluated every time)."""
    from .static_cache import StaticOutcomeCache

    store = StaticOutcomeCache(cache)
    runs: dict[tuple[str, int], RunOutcome] = {}
    evidence: dict[str, dict] = {}
    # A metric without a simulation reads only the model, the conditions and the elevation:
    # equal ones are evaluated once (issue 25: 310 optics cases of 10 distinct configurations).
    done: dict[tuple, tuple[tuple[float | None, str, str], dict | None]] = {}
    for case in cases:
        metric = registry[case.spec.metric]
        conditions = (type(case.conditions).__name__, case.conditions.model_dump(mode="json")
                      if case.conditions is not None else None)
        model = project.models[case.model_path]
        for i, (_seed, elev, key) in enumerate(plans[case.spec.id]):
            if key is not None:
                continue
            same = (metric.name, str(case.model_path), json.dumps(conditions, sort_keys=True),
                    elev)
            if same not in done:
                ckey = store.key(metric.name, model, case.model_path, conditions, elev)
                done[same] = store.get(ckey) or _evaluated(metric, model, case, elev)
                store.put(ckey, *done[same])
            (value, status, why), curve = done[same]
            runs[(case.spec.id, i)] = RunOutcome(None, elev, value, status, why)
            if curve is not None:
                evidence.setdefault(case.spec.id, curve)
    return runs, evidence


def _evaluated(metric, model, case: LoadedCase, elev: float | None
               ) -> tuple[tuple[float | None, str, str], dict | None]:
    """One simulation-free run: (value, status, reason) and, when it is "ok", the metric's
    evidence curve (None without one)."""
    inp = MetricInput(model, case.conditions, elevation_deg=elev)
    outcome = _evaluate(metric, inp)
    curves: dict = {}
    if outcome[1] == "ok":
        _case_evidence(metric, inp, curves, "curve")
    return outcome, curves.get("curve")


def _psd_products(rec) -> list[dict]:
    from .statistical import PSD_PREFIX

    products = getattr(rec, "products", None) or {}
    return [v for n, v in products.items() if n.startswith(PSD_PREFIX)]


def _case_outcome(case: LoadedCase, registry, plan: list[PlannedRun], outcomes_by_run,
                  static_runs, failures, max_runs=None, psd_products=()) -> CaseOutcome:
    metric = registry[case.spec.metric]
    runs, keys = [], []
    for i, (seed, elev, key) in enumerate(plan):
        if key is None:
            runs.append(static_runs[(case.spec.id, i)])
            continue
        keys.append(key)
        got = outcomes_by_run.get((case.spec.id, seed, elev))
        if got is None:
            status, why = failures.get(key, ("error", "simulation result missing"))
            got = RunOutcome(seed, elev, None, status, why)
        runs.append(got)
    return _aggregate(case, metric.unit, runs, tuple(dict.fromkeys(keys)), max_runs,
                      psd_products)


def _run_users(cases: Sequence[LoadedCase], plans
               ) -> dict[tuple[Scenario, int | None], list[tuple[LoadedCase, float | None]]]:
    """``{(scenario, seed): [(case, elevation), ...]}``: the planned runs each simulation
    serves, in case order then plan order (the order the evidence is taken in). Built once:
    looking the runs up per simulation compared every scenario of every plan (~0.5 s for
    the shipped project's 270 runs)."""
    users: dict[tuple[Scenario, int | None], list[tuple[LoadedCase, float | None]]] = {}
    for case in cases:
        for s, e, k in plans[case.spec.id]:
            if k is not None:
                users.setdefault((k, s), []).append((case, e))
    return users


def _evaluate_sim_runs(project, registry, users: Sequence[tuple[LoadedCase, float | None]],
                       key, seed, rec, out, evidence: dict) -> None:
    model = project.models[key.model]
    for case, e in users:
        metric = registry[case.spec.metric]
        windows, first = _run_windows(case, rec, metric.unit)
        inp = MetricInput(model, case.conditions, sim=rec, seed=seed, elevation_deg=e,
                          windows=first)
        value, status, why = _evaluate(metric, inp)
        out[(case.spec.id, seed, e)] = RunOutcome(seed, e, value, status, why, windows)
        if status == "ok":
            _case_evidence(metric, inp, evidence, case.spec.id)


def _run_windows(case: LoadedCase, rec, unit: str):
    """(per-link per-window values in the metric unit, the first link's values in arcsec
    for the metric) of a pointing case's run; Nones otherwise."""
    from .statistical import in_metric_unit, request_of

    products = getattr(rec, "products", None) or {}
    windows, first = {}, None
    for link in case.links:
        req = request_of(link.criterion)
        if req is None or req.name not in products:
            continue
        axis = link.criterion.axis or "both-max"
        values = products[req.name][axis]
        first = values if first is None else first
        windows[(link.requirement_id, link.criterion_id)] = in_metric_unit(values, unit)
        windows[("rpe-xy", req.name)] = (products[req.name]["x"], products[req.name]["y"])
    return (windows or None), first
