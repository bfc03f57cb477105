"""Get one :class:`~fgs_verify.campaign.record.RunRecord` per (scenario, seed) a run needs.

Two ways, same records:

* the default: :func:`fgs_verify.campaign.engine.run_scenarios` — the result cache first,
  then batched tasks on the chosen executor (serial, processes, Dask), each scenario
  prepared once; the first seed of each scenario keeps its evidence series (:data:`EVIDENCE`);
* an injected ``simulator`` callable (tests, other simulators) with
  ``simulate_batch``'s signature — called in-process, never cached (its code identity is
  unknown): the first seed alone with signals, then the rest (in batches of ``jobs`` seeds
  when a progress bar is shown, so it moves per simulation).

Metrics are evaluated on the records (``record.metrics`` is ``SimResult.metrics``), so a
value read back from the cache is exactly the one a fresh simulation gives.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field

from ..campaign.engine import ScenarioRequest, ScenarioSettings, run_scenarios
from ..campaign.progress import Progress
from ..campaign.record import RunRecord
from ..campaign.tasks import Product
from .evidence import extract_series
from .metrics import MetricUnavailable
from .planning import ScenarioKey

#: The report's evidence series of a scenario's first seed.
EVIDENCE = Product("evidence", extract_series, needs_signals=True)


@dataclass
class CampaignLog:
    """What a verification run did to get its records (the counter tests read):
    ``runs`` distinct (scenario, seed) runs, ``simulated`` now, ``reused`` from the cache,
    ``corrupt`` cache entries met (recomputed), ``executor`` that simulated."""

    runs: int = 0
    simulated: int = 0
    reused: int = 0
    corrupt: list[str] = field(default_factory=list)
    executor: str = ""
    elapsed_s: float = 0.0


@dataclass
class SimApiSimulator:
    """``fgs_verify.sim.api.simulate_batch`` as an injectable simulator (imported on first
    use). The default path does not use it: it goes through the campaign engine."""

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
        return list(self._batch(model, seeds=seeds, jobs=jobs, store_signals=store_signals,
                                **kwargs))


Records = dict[tuple[ScenarioKey, int], RunRecord]
Failures = dict[ScenarioKey, tuple[str, str]]


def _settings(key: ScenarioKey) -> ScenarioSettings:
    return ScenarioSettings(key.controller, key.sensors, key.duration_s, key.settle_s,
                            key.elevation_deg, key.disturbance)


def engine_records(project, needs: dict[ScenarioKey, list[int]], *, executor, cache,
                   progress, log: CampaignLog, products=None) -> tuple[Records, Failures]:
    """Records through the campaign engine (cache + executor); ``products``: the
    :class:`~.planning.ScenarioProducts` of each scenario (pointing indices, PSD)."""
    keys = list(needs)
    products = products or {}

    def request(k: ScenarioKey) -> ScenarioRequest:
        sp = products.get(k)
        return ScenarioRequest(project.models[k.model_path], _settings(k), needs[k],
                               products=tuple(sp.products.values()) if sp else (),
                               seed_products=dict(sp.seed_products) if sp else {},
                               evidence=EVIDENCE, evidence_seed=needs[k][0], label=k.label())

    requests = [request(k) for k in keys]
    res = run_scenarios(requests, executor=executor, cache=cache,
                        progress=progress if isinstance(progress, Progress)
                        else Progress(progress))
    records: Records = {}
    failures: Failures = {}
    for key, out in zip(keys, res.outcomes, strict=True):
        for seed, rec in out.records.items():
            records[(key, seed)] = rec
        if out.status != "ok":
            failures[key] = (out.status, out.reason)
    log.runs, log.simulated, log.reused = res.runs, res.simulated, res.reused
    log.corrupt.extend(res.corrupt)
    log.executor, log.elapsed_s = res.executor, res.elapsed_s
    return records, failures


def callable_records(project, needs: dict[ScenarioKey, list[int]], simulator: Callable, *,
                     jobs: int, progress, log: CampaignLog, products=None
                     ) -> tuple[Records, Failures]:
    """Records from an injected ``simulator`` (see the module docstring); the products
    (pointing indices) are computed here from each result, with signals stored for every
    seed when one of them needs the run's series."""
    products = products or {}
    records: Records = {}
    failures: Failures = {}
    reason = getattr(simulator, "unavailable_reason", lambda: None)() if needs else None
    bar = Progress(progress.mode if isinstance(progress, Progress) else progress, unit="sim")
    bar.start(sum(len(s) for s in needs.values()) if bar.mode == "bar" else 0)
    for key, seeds in needs.items():
        if reason:
            failures[key] = ("not_run", reason)
            bar.advance(len(seeds))
            continue
        sp = products.get(key)
        every = tuple(sp.products.values()) if sp else ()
        series = any(p.needs_signals for p in every) or bool(sp and sp.seed_products)
        rest = seeds[1:]
        step = max(1, jobs) if bar.mode == "bar" else max(1, len(rest))
        parts = [(seeds[:1], True)] + [(rest[i:i + step], series)
                                       for i in range(0, len(rest), step)]
        for part, store in parts:
            if not part:
                continue
            try:
                results = simulator(project.models[key.model_path], seeds=part, jobs=jobs,
                                    store_signals=store, **_settings(key).kwargs())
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
                bar.advance(len(part))
            try:
                for seed, res in zip(part, results, strict=True):
                    made = {EVIDENCE.name: extract_series(res)} if seed == seeds[0] else {}
                    for p in (*every, *(sp.seed_products.get(seed, ()) if sp else ())):
                        made[p.name] = p.fn(res)
                    records[(key, seed)] = RunRecord(seed, dict(getattr(res, "metrics", None)
                                                                or {}), made)
            except Exception as exc:  # a product that cannot be made: the cases' error
                failures[key] = ("error", f"{type(exc).__name__}: {exc}")
                break
    bar.finish()
    log.runs = sum(len(s) for s in needs.values())
    log.simulated = len(records)
    log.executor = "in-process simulator"
    return records, failures
