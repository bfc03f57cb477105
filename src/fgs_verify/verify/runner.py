"""Run verification cases: plan simulations, run each scenario once, evaluate metrics.

Order of work (one-way):

1. every selected case expands into runs (seed x elevation);
2. runs that need a simulation are grouped by :class:`ScenarioKey`; each key is simulated
   once per seed (``simulate_batch``, ``jobs`` workers) and every case sharing it reads the
   same ``SimResult`` (one simulation serves all cases of a scenario);
3. each run's metric value is computed, then the case's statistic, checks and verdict.

A case that crashes or yields NaN is ``error`` with the reason and the run goes on; a
missing API or model section makes it ``not_run`` with the reason.
"""

from __future__ import annotations

import dataclasses
import importlib
import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from .evidence import extract_series
from .metrics import MetricInconclusive, MetricInput, MetricRegistry, MetricUnavailable
from .project import LoadedCase, Project
from .verdicts import MIN_RUNS, check_verdict, margin, statistic, worst_verdict

#: Model sections a closed-loop simulation needs.
SIM_SECTIONS = ("disturbance", "sensors", "control")


@dataclass(frozen=True, order=True)
class ScenarioKey:
    """Everything that determines one simulation apart from the seed."""

    model_path: str
    controller: str
    sensors: str
    disturbance: str
    duration_s: float
    settle_s: float
    elevation_deg: float | None

    def label(self) -> str:
        elev = "model default" if self.elevation_deg is None else f"{self.elevation_deg:g} deg"
        return (f"{Path(self.model_path).stem}, {self.controller}, {self.sensors}, "
                f"{self.disturbance}, {self.duration_s:g} s (settle {self.settle_s:g} s), "
                f"elevation {elev}")


@dataclass(frozen=True)
class RunOutcome:
    """One run of a case: ``status`` ok | not_run | inconclusive | error."""

    seed: int | None
    elevation_deg: float | None
    value: float | None
    status: str
    reason: str = ""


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
    scenario_keys: tuple[ScenarioKey, ...] = ()
    evidence: dict | None = None


@dataclass
class SimApiSimulator:
    """Default simulator: ``fgs_verify.sim.api.simulate_batch``, imported on first use."""

    _batch: Callable | None = field(default=None, repr=False)

    def unavailable_reason(self) -> str | None:
        """None when the API exists, else why not."""
        try:
            self._batch = importlib.import_module("fgs_verify.sim.api").simulate_batch
        except (ImportError, AttributeError) as exc:
            return (f"simulation API fgs_verify.sim.api.simulate_batch is not available "
                    f"({type(exc).__name__}: {exc})")
        return None

    def __call__(self, model, *, seeds: list[int], jobs: int, store_signals: bool = False,
                 **kwargs) -> list:
        if self._batch is None:
            reason = self.unavailable_reason()
            if reason is not None:
                raise MetricUnavailable(reason)
        import inspect

        params = inspect.signature(self._batch).parameters
        if "store_signals" in params:
            kwargs["store_signals"] = store_signals
        return list(self._batch(model, seeds=seeds, jobs=jobs, **kwargs))


def _runs_of(case: LoadedCase, max_runs: int | None) -> list[tuple[int, float | None]]:
    seeds = case.spec.scenario.monte_carlo.seeds
    if max_runs is not None:
        seeds = seeds[:max_runs]
    return [(s, e) for e in case.spec.scenario.elevations_deg for s in seeds]


def _key(case: LoadedCase, root: Path, elevation: float | None) -> ScenarioKey:
    sc = case.spec.scenario
    dist = sc.disturbance
    if dist != "synthetic" and (root / dist).is_file():
        dist = str(root / dist)
    return ScenarioKey(str(case.model_path), sc.controller, sc.sensors, dist,
                       float(sc.duration_s), float(case.spec.window.settle_s), elevation)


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
               keys: tuple[ScenarioKey, ...]) -> CaseOutcome:
    spec = case.spec
    for status in ("error", "not_run", "inconclusive"):
        bad = [r for r in runs if r.status == status]
        if bad:
            more = f" ({len(bad)} of {len(runs)} runs)" if len(runs) > 1 else ""
            return CaseOutcome(case, unit, None, status, bad[0].reason + more, (), tuple(runs),
                               keys)
    value = statistic([r.value for r in runs], spec.statistic)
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


def select_cases(project: Project, only: Sequence[str] | None) -> list[LoadedCase]:
    """Cases named in ``only`` or linked to a requirement named there (all when None)."""
    if not only:
        return [c for _, c in sorted(project.cases.items())]
    wanted = set(only)
    return [c for cid, c in sorted(project.cases.items())
            if cid in wanted or wanted & set(c.requirement_ids)]


def _progress(total: int, enabled: bool):
    if not enabled or total == 0:
        return None
    import shutil

    from tqdm import tqdm
    size = shutil.get_terminal_size((80, 20))   # a 0x0 pty (e.g. `script`) would hide the bar
    return tqdm(total=total, unit="sim", desc="simulating", file=sys.stderr, leave=False,
                ncols=size.columns or 80, nrows=size.lines or 20)


def run_cases(project: Project, registry: MetricRegistry, cases: Sequence[LoadedCase], *,
              jobs: int = 1, max_runs: int | None = None, progress: bool = False,
              simulator: Callable | None = None) -> tuple[list[CaseOutcome], dict]:
    """Evaluate ``cases``; returns their outcomes and ``{ScenarioKey: scenario record}``."""
    simulator = simulator or SimApiSimulator()
    plans: dict[str, list[tuple[int | None, float | None, ScenarioKey | None]]] = {}
    needs: dict[ScenarioKey, set[int]] = {}
    for case in cases:
        metric = registry[case.spec.metric]
        if metric.needs_simulation(case.conditions):
            plan = [(s, e, _key(case, project.root, e)) for s, e in _runs_of(case, max_runs)]
            for s, _, k in plan:
                needs.setdefault(k, set()).add(s)
        else:
            plan = [(None, e, None) for e in case.spec.scenario.elevations_deg]
        plans[case.spec.id] = plan

    failures: dict[ScenarioKey, tuple[str, str]] = {}
    scenarios: dict[ScenarioKey, dict] = {}
    reason = getattr(simulator, "unavailable_reason", lambda: None)() if needs else None
    bar = _progress(sum(len(v) for v in needs.values()), progress)
    outcomes_by_run: dict[tuple[str, int | None, float | None], RunOutcome] = {}
    evidence: dict[str, dict] = {}
    for key in sorted(needs, key=lambda k: (k.model_path, k.controller, k.sensors,
                                            k.disturbance, k.duration_s, k.settle_s,
                                            -1.0 if k.elevation_deg is None else k.elevation_deg)):
        seeds = sorted(needs[key])
        scenarios[key] = {"seeds": seeds, "simulations": 0, "evidence": None, "status": "ok"}
        model = project.models[key.model_path]
        missing = [s for s in SIM_SECTIONS if getattr(model.spec, s, None) is None]
        if reason:
            failures[key] = ("not_run", reason)
        elif missing:
            failures[key] = ("not_run", f"model {model.spec.name!r} has no "
                                        f"{', '.join(repr(m) for m in missing)} section(s) yet")
        if key in failures:
            scenarios[key]["status"] = failures[key][0]
            if bar:
                bar.update(len(seeds))
            continue
        # The first seed keeps its signals (evidence plots); the others only their metrics.
        # With a progress bar the rest goes in batches of ``jobs`` seeds so the bar moves
        # per simulation, not once per scenario (results do not depend on the batching).
        rest = seeds[1:]
        step = max(1, jobs) if bar else max(1, len(rest))
        parts = [(seeds[:1], True)] + [(rest[i:i + step], False)
                                       for i in range(0, len(rest), step)]
        for part, store in parts:
            if not part:
                continue
            try:
                results = simulator(model, seeds=part, jobs=jobs, store_signals=store,
                                    controller=key.controller,
                                    sensors=key.sensors, duration_s=key.duration_s,
                                    elevation_deg=key.elevation_deg,
                                    disturbance=key.disturbance, settle_s=key.settle_s)
                if len(results) != len(part):
                    raise RuntimeError(f"simulator returned {len(results)} results for "
                                       f"{len(part)} seeds")
            except MetricUnavailable as exc:
                failures[key] = ("not_run", str(exc))
                break
            except Exception as exc:  # reported as the cases' error
                failures[key] = ("error", f"simulation failed: {type(exc).__name__}: {exc}")
                break
            finally:
                if bar:
                    bar.update(len(part))
            scenarios[key]["simulations"] += len(part)
            for seed, res in zip(part, results, strict=True):
                if scenarios[key]["evidence"] is None:
                    scenarios[key]["evidence"] = extract_series(res)
                _evaluate_sim_runs(project, registry, cases, plans, key, seed, res,
                                   outcomes_by_run, evidence)
        if key in failures:
            scenarios[key]["status"] = failures[key][0]
    if bar:
        bar.close()

    outcomes = []
    for case in cases:
        metric = registry[case.spec.metric]
        runs, keys = [], []
        for seed, elev, key in plans[case.spec.id]:
            if key is None:
                model = project.models[case.model_path]
                inp = MetricInput(model, case.conditions, elevation_deg=elev)
                value, status, why = _evaluate(metric, inp)
                runs.append(RunOutcome(None, elev, value, status, why))
                if status == "ok":
                    _case_evidence(metric, inp, evidence, case.spec.id)
                continue
            keys.append(key)
            got = outcomes_by_run.get((case.spec.id, seed, elev))
            if got is None:
                status, why = failures.get(key, ("error", "simulation result missing"))
                got = RunOutcome(seed, elev, None, status, why)
            runs.append(got)
        outcome = _aggregate(case, metric.unit, runs, tuple(dict.fromkeys(keys)))
        outcomes.append(dataclasses.replace(outcome, evidence=evidence.get(case.spec.id)))
    return outcomes, scenarios


def _evaluate_sim_runs(project, registry, cases, plans, key, seed, res, out,
                       evidence: dict) -> None:
    model = project.models[key.model_path]
    for case in cases:
        for s, e, k in plans[case.spec.id]:
            if k == key and s == seed:
                metric = registry[case.spec.metric]
                inp = MetricInput(model, case.conditions, sim=res, seed=seed, elevation_deg=e)
                value, status, why = _evaluate(metric, inp)
                out[(case.spec.id, seed, e)] = RunOutcome(seed, e, value, status, why)
                if status == "ok":
                    _case_evidence(metric, inp, evidence, case.spec.id)
