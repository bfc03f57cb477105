"""Plan a verification run: cases -> runs (seed x elevation) -> scenarios to simulate.

Every selected case expands into runs; runs that need a simulation are grouped by their
:class:`~fgs_verify.sim.scenario.Scenario` (everything that determines a simulation apart
from the seed, the model's changes included), so one simulation per (scenario, seed) serves
every case sharing it. Scenarios are visited in ``Scenario.sort_key`` order; results never
depend on that order, only the report's scenario ids do.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ..sim.scenario import Scenario
from .metrics import MetricRegistry
from .project import LoadedCase, Project

#: Model sections a closed-loop simulation needs.
SIM_SECTIONS = ("disturbance", "sensors", "control")


#: One planned run of a case: (seed, elevation, scenario) — seed and scenario None for a
#: case that needs no simulation (one run per elevation).
PlannedRun = tuple[int | None, float | None, Scenario | None]


def select_cases(project: Project, only: Sequence[str] | None) -> list[LoadedCase]:
    """Cases named in ``only`` or linked to a requirement named there (all when None)."""
    if not only:
        return [c for _, c in sorted(project.cases.items())]
    wanted = set(only)
    return [c for cid, c in sorted(project.cases.items())
            if cid in wanted or wanted & set(c.requirement_ids)]


def _runs_of(case: LoadedCase, max_runs: int | None) -> list[tuple[int, float | None]]:
    seeds = case.seeds
    if max_runs is not None:
        seeds = seeds[:max_runs]
    return [(s, e) for e in case.spec.scenario.elevations_deg for s in seeds]


def case_scenario(project: Project, case: LoadedCase, elevation: float | None) -> Scenario:
    """The scenario a case's run at ``elevation`` simulates (its model with the project's
    ``--set`` changes and the case's own)."""
    sc = case.spec.scenario
    return Scenario(model=str(case.model_path), controller=sc.controller, sensors=sc.sensors,
                    disturbance=case.disturbance_path or sc.disturbance,  # telemetry: resolved
                    duration_s=sc.duration_s, settle_s=case.spec.window.settle_s,
                    elevation_deg=elevation,
                    overrides=(*project.overrides, *case.model_changes))


def plan_cases(project: Project, registry: MetricRegistry, cases: Sequence[LoadedCase],
               max_runs: int | None) -> tuple[dict[str, list[PlannedRun]],
                                              dict[Scenario, list[int]]]:
    """(runs of each case by id, sorted seeds of each scenario to simulate in key order)."""
    plans: dict[str, list[PlannedRun]] = {}
    needs: dict[Scenario, set[int]] = {}
    for case in cases:
        metric = registry[case.spec.metric]
        if metric.needs_simulation(case.conditions):
            plan = [(s, e, case_scenario(project, case, e))
                    for s, e in _runs_of(case, max_runs)]
            for s, _, k in plan:
                needs.setdefault(k, set()).add(s)
        else:
            plan = [(None, e, None) for e in case.spec.scenario.elevations_deg]
        plans[case.spec.id] = plan
    return plans, {k: sorted(needs[k]) for k in sorted(needs, key=Scenario.sort_key)}


@dataclass
class ScenarioProducts:
    """What every run of a scenario computes beyond its metrics (pointing indices of the
    criteria that use it), and what only some seeds compute (the PSD cross-check)."""

    products: dict[str, object]
    seed_products: dict[int, tuple]


#: The PSD runs of each case by id: (fresh seed, scenario) pairs.
PsdPlans = dict[str, list[tuple[int, Scenario]]]


def _rpe_windows(case: LoadedCase) -> tuple[float, ...]:
    from .statistical import request_of

    return tuple(r.window_s for link in case.links
                 if (r := request_of(link.criterion)) is not None and link.is_statistical
                 and r.index == "RPE")


def psd_plans(cases: Sequence[LoadedCase], plans: dict[str, list[PlannedRun]],
              max_runs: int | None) -> PsdPlans:
    """The PSD cross-check's runs of each case with statistical RPE criteria: per scenario
    of the case, :data:`~.statistical.PSD_RUNS` (at most ``max_runs``) fresh seeds that no
    Monte Carlo run of that scenario uses (:func:`~.statistical.psd_seeds`)."""
    from .statistical import PSD_RUNS, psd_seeds

    taken: dict[Scenario, set[int]] = {}
    for case in cases:
        for seed, _, key in plans[case.spec.id]:
            if key is not None:
                taken.setdefault(key, set()).add(seed)
    count = PSD_RUNS if max_runs is None else min(PSD_RUNS, max_runs)
    out: PsdPlans = {}
    for case in cases:
        if not _rpe_windows(case):
            continue
        keys = dict.fromkeys(k for _, _, k in plans[case.spec.id] if k is not None)
        first = case.spec.scenario.monte_carlo.seed
        out[case.spec.id] = [(s, k) for k in keys for s in psd_seeds(first, taken[k], count)]
    return out


def with_psd_runs(needs: dict[Scenario, list[int]], psd: PsdPlans) -> dict[Scenario, list[int]]:
    """``needs`` with the PSD runs' seeds added (sorted; the Monte Carlo's first seed stays
    the first: the fresh seeds lie above it)."""
    out = {k: set(v) for k, v in needs.items()}
    for pairs in psd.values():
        for seed, key in pairs:
            out.setdefault(key, set()).add(seed)
    return {k: sorted(out[k]) for k in needs}


def scenario_products(project: Project, cases: Sequence[LoadedCase],
                      plans: dict[str, list[PlannedRun]],
                      psd: PsdPlans | None = None) -> dict[Scenario, ScenarioProducts]:
    """The pointing products each scenario's runs make (see :mod:`.statistical`): one per
    distinct index request of the cases using the scenario, computed in the worker (from the
    kernel's exposure statistics when they answer it, else from the run's stored signals),
    and the PSD cross-check for the PSD runs (``psd``: :func:`psd_plans`) of a case with
    statistical RPE criteria."""
    from .statistical import pointing_product, psd_product, request_of, uses_exposure_statistics

    out: dict[Scenario, ScenarioProducts] = {}
    for case in cases:
        reqs = [r for link in case.links if (r := request_of(link.criterion)) is not None]
        if not reqs:
            continue
        rpe_windows = _rpe_windows(case)
        product = psd_product(rpe_windows) if rpe_windows else None
        seeds_by_key: dict[Scenario, list[int]] = {}
        for seed, _, key in plans[case.spec.id]:
            if key is not None:
                seeds_by_key.setdefault(key, []).append(seed)
        for key in seeds_by_key:
            rate = project.models[key.model].spec.control.base_rate_hz
            sp = out.setdefault(key, ScenarioProducts({}, {}))
            for r in reqs:
                fast = uses_exposure_statistics(r, key.duration_s, key.settle_s, rate)
                sp.products.setdefault(r.name, pointing_product(r, needs_signals=not fast))
        if product is None:
            continue
        for seed, key in (psd or {}).get(case.spec.id, ()):
            sp = out[key]
            have = sp.seed_products.get(seed, ())
            if product.name not in {p.name for p in have}:
                sp.seed_products[seed] = (*have, product)
    return out
