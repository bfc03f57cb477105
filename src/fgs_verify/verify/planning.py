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


def scenario_products(project: Project, cases: Sequence[LoadedCase],
                      plans: dict[str, list[PlannedRun]]) -> dict[Scenario, ScenarioProducts]:
    """The pointing products each scenario's runs make (see :mod:`.statistical`): one per
    distinct index request of the cases using the scenario, computed in the worker (from the
    kernel's exposure statistics when they answer it, else from the run's stored signals),
    and the PSD cross-check for the first :data:`~.statistical.PSD_RUNS` seeds of a case
    with statistical RPE criteria."""
    from .statistical import (PSD_RUNS, pointing_product, psd_product, request_of,
                              uses_exposure_statistics)

    out: dict[Scenario, ScenarioProducts] = {}
    for case in cases:
        pairs = [(link, request_of(link.criterion)) for link in case.links]
        reqs = [r for _, r in pairs if r is not None]
        if not reqs:
            continue
        rpe_windows = tuple(r.window_s for link, r in pairs
                            if r is not None and link.is_statistical and r.index == "RPE")
        psd = psd_product(rpe_windows) if rpe_windows else None
        seeds_by_key: dict[Scenario, list[int]] = {}
        for seed, _, key in plans[case.spec.id]:
            if key is not None:
                seeds_by_key.setdefault(key, []).append(seed)
        for key, seeds in seeds_by_key.items():
            rate = project.models[key.model].spec.control.base_rate_hz
            sp = out.setdefault(key, ScenarioProducts({}, {}))
            for r in reqs:
                fast = uses_exposure_statistics(r, key.duration_s, key.settle_s, rate)
                sp.products.setdefault(r.name, pointing_product(r, needs_signals=not fast))
            if psd is None:
                continue
            for seed in sorted(set(seeds))[:PSD_RUNS]:
                have = sp.seed_products.get(seed, ())
                if psd.name not in {p.name for p in have}:
                    sp.seed_products[seed] = (*have, psd)
    return out
