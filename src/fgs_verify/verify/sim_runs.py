"""Get one :class:`~fgs_verify.campaign.record.RunRecord` per (scenario, seed) a run needs,
through :func:`fgs_verify.campaign.engine.run_scenarios` — the one way simulations are run:
the result cache first, then batched tasks on the chosen executor (serial, processes, Dask,
or an in-memory :class:`~fgs_verify.campaign.mock.MockExecutor` in tests), each scenario
prepared once; the first seed of each scenario keeps its evidence series (:data:`EVIDENCE`).

Metrics are evaluated on the records (``record.metrics`` is ``SimResult.metrics``), so a
value read back from the cache is exactly the one a fresh simulation gives.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from ..campaign.engine import ScenarioRequest, run_scenarios
from ..campaign.progress import Progress
from ..campaign.record import RunRecord
from ..campaign.tasks import Product
from ..sim.scenario import Scenario
from .evidence import extract_series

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


Records = dict[tuple[Scenario, int], RunRecord]
Failures = dict[Scenario, tuple[str, str]]


def engine_records(project, needs: dict[Scenario, list[int]], *, executor, cache,
                   progress, log: CampaignLog, products=None,
                   evidence: bool = True, extra: Sequence[ScenarioRequest] = ()
                   ) -> tuple[Records, Failures]:
    """Records through the campaign engine (cache + executor); ``products``: the
    :class:`~.planning.ScenarioProducts` of each scenario (pointing indices, PSD);
    ``evidence``: keep the first seed's evidence series (False: robust design points,
    which plot none). ``extra``: more requests simulated in the same campaign (the
    validation cases' runs: one pool for all), their records left to the engine's memo and
    cache."""
    keys = list(needs)
    products = products or {}

    def request(k: Scenario) -> ScenarioRequest:
        sp = products.get(k)
        return ScenarioRequest(project.models[k.model], k, needs[k],
                               products=tuple(sp.products.values()) if sp else (),
                               seed_products=dict(sp.seed_products) if sp else {},
                               evidence=EVIDENCE if evidence else None,
                               evidence_seed=needs[k][0], label=k.label())

    requests = [request(k) for k in keys] + list(extra)
    res = run_scenarios(requests, executor=executor, cache=cache,
                        progress=progress if isinstance(progress, Progress)
                        else Progress(progress))
    records: Records = {}
    failures: Failures = {}
    for key, out in zip(keys, res.outcomes[:len(keys)], strict=True):
        for seed, rec in out.records.items():
            records[(key, seed)] = rec
        if out.status != "ok":
            failures[key] = (out.status, out.reason)
    log.runs, log.simulated, log.reused = res.runs, res.simulated, res.reused
    log.corrupt.extend(res.corrupt)
    log.executor, log.elapsed_s = res.executor, res.elapsed_s
    return records, failures
