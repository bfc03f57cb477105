"""Plan a verification run: cases -> runs (seed x elevation) -> scenarios to simulate.

Every selected case expands into runs; runs that need a simulation are grouped by
:class:`ScenarioKey` (everything that determines a simulation apart from the seed), so one
simulation per (scenario, seed) serves every case sharing it. Scenarios are visited in
:func:`key_order`; results never depend on that order, only the report's scenario ids do.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from .metrics import MetricRegistry
from .project import LoadedCase, Project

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


#: One planned run of a case: (seed, elevation, scenario) — seed and scenario None for a
#: case that needs no simulation (one run per elevation).
PlannedRun = tuple[int | None, float | None, ScenarioKey | None]


def key_order(key: ScenarioKey) -> tuple:
    """Sort key of scenarios (the model's default elevation first)."""
    return (key.model_path, key.controller, key.sensors, key.disturbance, key.duration_s,
            key.settle_s, -1.0 if key.elevation_deg is None else key.elevation_deg)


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


def scenario_key(case: LoadedCase, root: Path, elevation: float | None) -> ScenarioKey:
    """The scenario a case's run at ``elevation`` simulates."""
    sc = case.spec.scenario
    dist = case.disturbance_path or sc.disturbance   # telemetry resolved by the loader
    return ScenarioKey(str(case.model_path), sc.controller, sc.sensors, dist,
                       float(sc.duration_s), float(case.spec.window.settle_s), elevation)


def plan_cases(project: Project, registry: MetricRegistry, cases: Sequence[LoadedCase],
               max_runs: int | None) -> tuple[dict[str, list[PlannedRun]],
                                              dict[ScenarioKey, list[int]]]:
    """(runs of each case by id, sorted seeds of each scenario to simulate in key order)."""
    plans: dict[str, list[PlannedRun]] = {}
    needs: dict[ScenarioKey, set[int]] = {}
    for case in cases:
        metric = registry[case.spec.metric]
        if metric.needs_simulation(case.conditions):
            plan = [(s, e, scenario_key(case, project.root, e))
                    for s, e in _runs_of(case, max_runs)]
            for s, _, k in plan:
                needs.setdefault(k, set()).add(s)
        else:
            plan = [(None, e, None) for e in case.spec.scenario.elevations_deg]
        plans[case.spec.id] = plan
    return plans, {k: sorted(needs[k]) for k in sorted(needs, key=key_order)}


@dataclass
class ScenarioProducts:
    """What every run of a scenario computes beyond its metrics (pointing indices of the
    criteria that use it), and what only some seeds compute (the PSD cross-check)."""

    products: dict[str, object]
    seed_products: dict[int, tuple]


def scenario_products(project: Project, cases: Sequence[LoadedCase],
                      plans: dict[str, list[PlannedRun]]) -> dict[ScenarioKey, ScenarioProducts]:
    """The pointing products each scenario's runs make (see :mod:`.statistical`): one per
    distinct index request of the cases using the scenario, computed in the worker (from the
    kernel's exposure statistics when they answer it, else from the run's stored signals),
    and the PSD cross-check for the first :data:`~.statistical.PSD_RUNS` seeds of a case
    with statistical RPE criteria."""
    from .statistical import (PSD_RUNS, pointing_product, psd_product, request_of,
                              uses_exposure_statistics)

    out: dict[ScenarioKey, ScenarioProducts] = {}
    for case in cases:
        pairs = [(link, request_of(link.criterion)) for link in case.links]
        reqs = [r for _, r in pairs if r is not None]
        if not reqs:
            continue
        rpe_windows = tuple(r.window_s for link, r in pairs
                            if r is not None and link.is_statistical and r.index == "RPE")
        psd = psd_product(rpe_windows) if rpe_windows else None
        seeds_by_key: dict[ScenarioKey, list[int]] = {}
        for seed, _, key in plans[case.spec.id]:
            if key is not None:
                seeds_by_key.setdefault(key, []).append(seed)
        for key, seeds in seeds_by_key.items():
            rate = project.models[key.model_path].spec.control.base_rate_hz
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
