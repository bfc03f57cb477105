"""Run many seeds of many scenarios: cache first, then batched tasks on an executor.

::

    sc = Scenario(controller="lqr", sensors="fsc+gyro", duration_s=320.0, settle_s=10.0)
    req = ScenarioRequest(model, sc, seeds=range(1000, 1020), evidence=EVIDENCE,
                          evidence_seed=1000)
    result = run_scenarios([req], executor=ExecutorSpec("processes", 2),
                           cache=ResultCache(".fgs-verify/cache"), progress=Progress("bar"))
    result.outcomes[0].records[1003].metrics["residual_std_mas_x"]
    result.simulated, result.reused        # what ran, what came from the cache

Order of work:

1. every (request, seed) gets a **run key** (:func:`run_key`): the digest of the model's
   validated content (free text excluded; it carries the scenario's model changes), the
   :class:`~fgs_verify.sim.scenario.Scenario`'s simulation fields (a replayed telemetry file
   by its content digest, not its path), the seed and the code identity (package version,
   simulation source digest, numpy / scipy / numba / llvmlite / python versions, CPU).
   Equal keys are one run, whichever request asked;
2. the cache answers what it can; a record lacking a product asked for now (evidence of a
   scenario's first seed, later per-run pointing statistics) is re-simulated and merged;
3. each scenario still missing seeds is prepared once here (``Executor.prepare``, by default
   ``sim.api.prepare_scenario``: FSM discretisation, controller and estimator design) and
   its seeds are cut into tasks of about :data:`TARGET_TASK_S` seconds; the executor is
   opened only when something must be simulated (a warm rerun starts no worker); each worker
   warms up once;
4. results are checked to come from the same code identity, stored, and handed back.

A scenario that cannot be prepared, or whose task fails, gets ``error`` with the reason
(the seeds that ran keep their records); the campaign goes on. Nothing here depends on the
executor or the batching: a run is a function of its key.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from ..sim.scenario import Scenario
from .cache import ResultCache
from .executors import Executor, ExecutorSpec, ExecutorUnavailable
from .fingerprint import digest, file_digest, identity_mismatch, model_simulation_content
from .memo import active_memo
from .progress import Progress
from .record import RunRecord
from .tasks import Product, SimTask, TaskResult, run_task, warm_plans, warm_up

KEY_SCHEMA = "fgs-verify/run-key/1"
#: Wall time one task should take, s (long enough to amortise scheduling, short enough to
#: balance load and move the progress bar).
TARGET_TASK_S = 0.5
#: Rough kernel cost per simulated tick, s (fsc+gyro, one core); only sizes the batches.
TICK_COST_S = 3e-7


@dataclass(frozen=True)
class ScenarioRequest:
    """Seeds of one scenario. ``products`` are made for every seed, ``evidence`` only for
    ``evidence_seed`` (the run whose signals become the report's plots)."""

    model: Any
    scenario: Scenario
    seeds: Sequence[int]
    products: tuple[Product, ...] = ()
    evidence: Product | None = None
    evidence_seed: int | None = None
    label: str = ""
    #: products made for some seeds only (e.g. the PSD cross-check of the first runs)
    seed_products: Mapping[int, tuple[Product, ...]] = field(default_factory=dict)

    def products_for(self, seed: int) -> tuple[Product, ...]:
        extra = (self.evidence,) if self.evidence is not None and seed == self.evidence_seed else ()
        return (*self.products, *extra, *self.seed_products.get(seed, ()))


@dataclass
class ScenarioOutcome:
    """``records`` by seed; ``status`` ok | error | not_run with ``reason`` for the seeds
    that have no record."""

    records: dict[int, RunRecord] = field(default_factory=dict)
    status: str = "ok"
    reason: str = ""


@dataclass
class CampaignResult:
    """Outcomes in request order, and what it took."""

    outcomes: list[ScenarioOutcome]
    runs: int = 0          # distinct runs asked for
    simulated: int = 0     # runs simulated now
    reused: int = 0        # runs read from the cache
    corrupt: list[str] = field(default_factory=list)   # cache entries found corrupt
    executor: str = ""     # what simulated (empty when nothing had to)
    elapsed_s: float = 0.0


def run_key(model_digest: str, settings_content: dict, seed: int, identity_digest: str) -> str:
    """``sha256:`` key of one run (see the module docstring)."""
    return digest({"schema": KEY_SCHEMA, "model": model_digest, "scenario": settings_content,
                   "seed": int(seed), "code": identity_digest})


@dataclass
class _Run:
    key: str
    seed: int
    owner: int                                  # first request that asked
    wanted_by: list[int] = field(default_factory=list)
    products: dict[str, Product] = field(default_factory=dict)


def _batch_size(plan: Any, n: int, workers: int, fixed: int | None) -> int:
    if fixed:
        return max(1, fixed)
    est_s = max(1e-4, getattr(plan, "n_ticks", 1) * TICK_COST_S)
    cap = max(1, math.ceil(n / (2 * max(1, workers))))
    return max(1, min(cap, round(TARGET_TASK_S / est_s)))


def _plan_runs(requests: Sequence[ScenarioRequest], outcomes: list[ScenarioOutcome],
               identity: dict) -> dict[str, _Run]:
    ident = digest(identity)
    runs: dict[str, _Run] = {}
    for i, req in enumerate(requests):
        try:
            mdig = digest(model_simulation_content(req.model))
            content = req.scenario.key_content(file_digest)
        except Exception as exc:   # e.g. a telemetry file that vanished since validation
            outcomes[i].status, outcomes[i].reason = (
                "error", f"simulation failed: {type(exc).__name__}: {exc}")
            continue
        for seed in sorted({int(s) for s in req.seeds}):
            key = run_key(mdig, content, seed, ident)
            run = runs.setdefault(key, _Run(key, seed, i))
            run.wanted_by.append(i)
            for p in req.products_for(seed):
                run.products.setdefault(p.name, p)
    return runs


def _prepare(req: ScenarioRequest, prepare: Callable) -> tuple[Any, str, str]:
    """(plan, "", "") or (None, status, reason)."""
    try:
        return prepare(req.model, req.scenario), "", ""
    except ImportError as exc:
        return None, "not_run", (f"simulation API fgs_verify.sim.api is not available "
                                 f"({type(exc).__name__}: {exc})")
    except Exception as exc:
        return None, "error", f"simulation failed: {type(exc).__name__}: {exc}"


def _n(k: int, word: str) -> str:
    return f"{k} {word}" + ("" if k == 1 else "s")


def _stderr(line: str) -> None:
    print(f"fgs-verify: {line}", file=sys.stderr, flush=True)


def run_scenarios(requests: Sequence[ScenarioRequest], *,
                  executor: Executor | ExecutorSpec | None = None,
                  cache: ResultCache | None = None, progress: Progress | None = None,
                  seeds_per_task: int | None = None,
                  warn: Callable[[str], None] = _stderr) -> CampaignResult:
    """Records for every seed of every request (see the module docstring).

    ``executor``: an open :class:`Executor` (used, not closed) or an :class:`ExecutorSpec`
    (opened only if something must be simulated; default serial). ``cache`` None: nothing
    is read or stored. ``warn`` gets one line per corrupt cache entry.
    """
    requests = list(requests)
    progress = progress or Progress(None)
    outcomes = [ScenarioOutcome() for _ in requests]
    opened = executor if isinstance(executor, Executor) else None
    identity = (opened or Executor()).code_identity()
    runs = _plan_runs(requests, outcomes, identity)
    found: dict[str, RunRecord] = {}
    partial: dict[str, RunRecord] = {}
    memo = active_memo()
    if memo is not None and len(memo):   # runs an earlier campaign of this command made
        for key in runs:
            rec = memo.get(key)
            if rec is not None and set(runs[key].products) <= set(rec.products):
                found[key] = rec
    if cache is not None:
        rebuilt = cache.identity_change(identity)
        if rebuilt:
            warn(rebuilt)
        before = len(cache.corrupt)
        for key, run in runs.items():
            if key in found:
                continue
            rec = cache.get(key)
            if rec is not None and set(run.products) <= set(rec.products):
                found[key] = rec
            elif rec is not None:
                partial[key] = rec
        corrupt = cache.corrupt[before:]
        for line in corrupt:
            warn(f"cache entry {line}; it is recomputed")
    else:
        corrupt = []
    result = CampaignResult(outcomes, runs=len(runs), reused=len(found), corrupt=corrupt)
    missing = [r for r in runs.values() if r.key not in found]
    where = "cache off" if cache is None else f"{len(found)} from the cache"
    head = (f"{_n(len(runs), 'run')} in {_n(len(requests), 'scenario')}: {where}, "
            f"{len(missing)} to simulate")
    if missing:
        _simulate(requests, missing, found, partial, result, executor, cache, progress,
                  seeds_per_task, head, identity)
    else:
        progress.stage(head)
    for run in runs.values():
        rec = found.get(run.key)
        if rec is not None and memo is not None:
            memo.put(run.key, rec)
        for i in run.wanted_by:
            if rec is not None:
                outcomes[i].records[run.seed] = rec
    for i, out in enumerate(outcomes):
        if out.status == "ok" and len(out.records) < len({int(s) for s in requests[i].seeds}):
            out.status, out.reason = "error", "simulation result missing"
    return result


def _simulate(requests, missing: list[_Run], found: dict, partial: dict,
              result: CampaignResult, executor, cache, progress: Progress,
              seeds_per_task: int | None, head: str, identity: dict) -> None:
    by_owner: dict[int, list[_Run]] = {}
    for run in missing:
        by_owner.setdefault(run.owner, []).append(run)
    plans: dict[int, Any] = {}
    if executor is None or isinstance(executor, ExecutorSpec):
        # the pool's fork server imports the simulation while the scenarios are prepared
        (executor or ExecutorSpec()).for_runs(len(missing)).prestart()
    prepare = executor.prepare if isinstance(executor, Executor) else Executor.prepare_plan
    for i in sorted(by_owner):
        plan, status, reason = _prepare(requests[i], prepare)
        if plan is None:
            for run in by_owner[i]:
                for j in run.wanted_by:
                    if result.outcomes[j].status == "ok":
                        result.outcomes[j].status, result.outcomes[j].reason = status, reason
        else:
            plans[i] = plan
    if not plans:
        progress.stage(head)
        return
    spec = executor if executor is not None else ExecutorSpec()
    if isinstance(spec, ExecutorSpec):
        spec = spec.for_runs(len(missing))
    ex = spec.open() if isinstance(spec, ExecutorSpec) else spec
    try:
        if isinstance(spec, ExecutorSpec):
            ex.__enter__()
        tasks, task_runs = [], []
        for i, plan in plans.items():
            todo = sorted(by_owner[i], key=lambda r: r.seed)
            b = _batch_size(plan, len(todo), ex.workers, seeds_per_task)
            for k in range(0, len(todo), b):
                part = todo[k:k + b]
                tasks.append(SimTask(plan, tuple(r.seed for r in part),
                                     tuple(tuple(r.products.values()) for r in part)))
                task_runs.append(part)
        keys = ["fgs-verify-sim-" + digest([r.key for r in part])[7:27] for part in task_runs]
        progress.stage(f"{head} on {ex.describe()} ({len(tasks)} tasks)")
        ex.warm_up(warm_up, warm_plans(list(plans.values())))
        progress.start(sum(len(t.seeds) for t in tasks))
        try:
            done = ex.map(run_task, tasks, keys=keys,
                          on_done=lambda i, _r: progress.advance(len(tasks[i].seeds)))
        finally:
            result.elapsed_s = progress.finish()
        result.executor = ex.describe()
    finally:
        if isinstance(spec, ExecutorSpec):
            ex.__exit__(None, None, None)
    n = sum(len(t.records) for t in done)
    rate = n / result.elapsed_s if result.elapsed_s > 0 else 0.0
    progress.stage(f"simulated {n} runs in {result.elapsed_s:.3g} s ({rate:.3g} runs/s)")
    _collect(done, task_runs, found, partial, result, cache, identity)


def _collect(done: Iterable[TaskResult], task_runs, found, partial,
             result: CampaignResult, cache, local: dict) -> None:
    for tr, part in zip(done, task_runs, strict=True):
        why = identity_mismatch(local, tr.identity)
        if why:
            raise ExecutorUnavailable(
                f"a worker simulated with other code or another numeric environment ({why}): "
                "its results are not used. Either the source files changed while the campaign "
                "ran (run it again), or the workers run another installation (install the "
                "same fgs-verify, numpy and numba on every worker)")
        by_seed = {r.seed: r for r in part}
        for rec in tr.records:
            run = by_seed[rec.seed]
            old = partial.get(run.key)   # an older record of the run: keep its other products
            if old is not None:
                rec = RunRecord(rec.seed, rec.metrics, {**old.products, **rec.products})
            found[run.key] = rec
            result.simulated += 1
            if cache is not None:
                cache.put(run.key, rec)
        if tr.error:
            for run in part:
                if run.key in found:
                    continue
                for j in run.wanted_by:
                    if result.outcomes[j].status == "ok":
                        result.outcomes[j].status, result.outcomes[j].reason = "error", tr.error
