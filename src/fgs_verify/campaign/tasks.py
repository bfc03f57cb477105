"""The unit of work an executor runs: a batch of seeds of one prepared scenario.

::

    run_task(SimTask(plan, seeds=(1, 2, 3), products=((), (EVIDENCE,), ())))
        -> TaskResult(records=(RunRecord, ...), error=None, identity={...})

A task carries the :class:`~fgs_verify.sim.api.ScenarioPlan` built once in the parent
(plant, controller and estimator design are not repeated per seed or per worker) and runs
``sim.api.run_plan(plan, seed)`` for each seed (or ``plan.run(seed, store_signals)`` and
``plan.identity`` for a plan of another simulator, e.g. :class:`~.mock.MockExecutor`'s);
signals are stored only for seeds with a product that needs them, products are computed in
the worker and the signals dropped, so only compact records travel back. A failing seed ends
the task with ``error`` (the seeds before it keep their records). ``identity`` is the
worker's :func:`~fgs_verify.campaign.fingerprint.code_identity`, so the parent can refuse
results made by other code or another numeric environment.

Functions here are module-level (picklable by reference) for process pools and Dask.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from .record import RunRecord

@dataclass(frozen=True)
class Product:
    """Something computed from a run's full ``SimResult`` in the worker and kept in its
    record under ``name``. ``fn`` must be a module-level function (picklable) returning a
    JSON value or ``dict[str, numpy.ndarray]``; its module's source must be part of
    :func:`~fgs_verify.campaign.fingerprint.source_digest` (or ``name`` must carry a version)
    so a changed computation is not read back from the cache. ``needs_signals``: the run
    stores its per-tick signals for it."""

    name: str
    fn: Callable[[Any], Any]
    needs_signals: bool = True


@dataclass(frozen=True)
class SimTask:
    """Seeds of one scenario; ``products[i]`` are the products wanted for ``seeds[i]``."""

    plan: Any
    seeds: tuple[int, ...]
    products: tuple[tuple[Product, ...], ...]


@dataclass(frozen=True)
class TaskResult:
    """Records of the seeds that ran (in order); ``error`` text and ``failed_seed`` when one
    failed; ``identity`` of the code that made them."""

    records: tuple[RunRecord, ...]
    identity: dict
    error: str | None = None
    failed_seed: int | None = None


def run_task(task: SimTask) -> TaskResult:
    """Run every seed of ``task`` (see the module docstring)."""
    run = getattr(task.plan, "run", None)
    if run is None:
        from ..sim import api
        from .fingerprint import code_identity

        identity = code_identity()

        def run(seed: int, store_signals: bool):
            return api.run_plan(task.plan, seed, store_signals=store_signals)
    else:
        identity = task.plan.identity
    records = []
    for seed, products in zip(task.seeds, task.products, strict=True):
        try:
            store = any(p.needs_signals for p in products)
            res = run(seed, store)
            made = {p.name: p.fn(res) for p in products}
        except Exception as exc:  # reported as the scenario's error; the campaign goes on
            return TaskResult(tuple(records), identity,
                              f"simulation failed: {type(exc).__name__}: {exc}", seed)
        records.append(RunRecord(int(seed), {k: float(v) for k, v in res.metrics.items()},
                                 made))
    return TaskResult(tuple(records), identity)


def warm_plans(plans: Sequence[Any]) -> list[Any]:
    """One short synthetic-disturbance copy of each distinct (sensors, controller) plan:
    running them compiles (or loads from numba's cache) every kernel variant the campaign
    uses, before the first real task."""
    from ..sim.api import ScenarioPlan, warm_copy

    seen, out = set(), []
    for plan in plans:
        kind = (plan.sensors, getattr(plan.controller, "name", None))
        if kind in seen or not isinstance(plan, ScenarioPlan):
            continue
        seen.add(kind)
        out.append(warm_copy(plan))
    return out


def warm_up(plans: Sequence[Any]) -> None:
    """Limit threads, then run each warm-up plan once (signals on and off). Failures are
    ignored: warming is an optimisation, the real task reports any real problem."""
    from .executors import limit_threads

    limit_threads()
    from ..sim import api

    for plan in plans:
        for store in (False, True):
            try:
                api.run_plan(plan, 0, store_signals=store)
            except Exception:
                break
