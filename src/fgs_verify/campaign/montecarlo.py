"""Monte Carlo of one scenario: many seeds, per-run metrics and their summary statistics.

::

    records = simulate_batch(model, scenario, seeds=range(1, 101), executor=spec)
    summary = summarize(records)     # {metric: {"mean", "std", "min", "p95", "max"}}
    print(format_runs(records)); print(format_summary(summary, len(records)))

Used by ``fgs-verify simulate --runs N`` and ``fgs_verify.api.simulate_batch``. Every
statistic over runs — these summaries and the verification's case statistics — is
:func:`run_statistic`: ``std`` the sample standard deviation (``ddof=1``; 0 for one run),
``p95`` the linear-interpolation percentile. Values are in the unit their name says (mas,
mrad, 0..1).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from ..sim.scenario import Scenario
from .engine import ScenarioRequest, run_scenarios
from .progress import Progress
from .record import RunRecord

#: Metrics shown per run and summarised, in table order.
SUMMARY_METRICS = ("residual_std_mas_x", "residual_std_mas_y", "residual_rms_mas_x",
                   "residual_rms_mas_y", "residual_p2v_mas_x", "residual_p2v_mas_y",
                   "input_std_mas_x", "input_std_mas_y", "max_command_mrad_x",
                   "max_command_mrad_y", "saturated_fraction")
STATISTICS = ("mean", "std", "min", "p95", "max")
#: Every statistic :func:`run_statistic` knows.
RUN_STATISTICS = ("value", "mean", "median", "std", "min", "p95", "max")


class MonteCarloFailed(RuntimeError):
    """The scenario could not be simulated (reason in the message)."""


def simulate_batch(model, scenario: Scenario, seeds: Iterable[int], *, executor=None,
                   cache=None, progress: Progress | None = None,
                   products: tuple = ()) -> list[RunRecord]:
    """The records of ``seeds`` (in seed order) of ``scenario`` simulating ``model``,
    through :func:`.engine.run_scenarios` (the executor and the cache: bit-identical on
    every executor); ``products`` (:class:`~.tasks.Product`) are made for every seed, in
    the worker, and cached with the run. Raises :class:`MonteCarloFailed` with the reason
    when the scenario cannot be simulated."""
    seeds = sorted({int(s) for s in seeds})
    res = run_scenarios([ScenarioRequest(model, scenario, seeds, products=tuple(products))],
                        executor=executor, cache=cache, progress=progress)
    out = res.outcomes[0]
    if out.status != "ok":
        raise MonteCarloFailed(out.reason)
    return [out.records[s] for s in seeds]


def run_statistic(values: Sequence[float], name: str) -> float:
    """``name`` (one of :data:`RUN_STATISTICS`) of the runs' ``values``: ``value`` needs
    exactly one run; ``std`` is the sample standard deviation (0 for one run); ``p95`` the
    linear-interpolation percentile."""
    arr = np.asarray(values, dtype=float)
    if arr.size == 0:
        raise ValueError("no runs to take a statistic over")
    if name == "value":
        if arr.size != 1:
            raise ValueError(f"statistic 'value' needs one run, got {arr.size}")
        return float(arr[0])
    if name == "std":
        return float(np.std(arr, ddof=1)) if arr.size > 1 else 0.0
    if name == "p95":
        return float(np.percentile(arr, 95.0))
    fn = {"mean": np.mean, "median": np.median, "min": np.min, "max": np.max}.get(name)
    if fn is None:
        raise ValueError(f"unknown statistic {name!r}")
    return float(fn(arr))


def summarize(records: Sequence[RunRecord], names: Sequence[str] = SUMMARY_METRICS
              ) -> dict[str, dict[str, float]]:
    """``{metric: {statistic: value}}`` over the runs (metrics every run reports)."""
    out = {}
    for name in names:
        if not records or any(name not in r.metrics for r in records):
            continue
        v = [r.metrics[name] for r in records]
        out[name] = {s: run_statistic(v, s) for s in STATISTICS}
    return out


def _label(name: str) -> str:
    if name == "saturated_fraction":
        return "saturated"
    return name.replace("residual_", "").replace("_mas", "").replace("_mrad", "")


def format_runs(records: Sequence[RunRecord], names: Sequence[str] = SUMMARY_METRICS) -> str:
    """One line per run: seed, then each metric (header names the units)."""
    shown = [n for n in names if records and all(n in r.metrics for r in records)]
    head = f"{'seed':>8s}" + "".join(f"{_label(n):>15s}" for n in shown)
    units = f"{'':>8s}" + "".join(f"{_unit(n):>15s}" for n in shown)
    rows = [f"{r.seed:8d}" + "".join(f"{r.metrics[n]:15.4g}" for n in shown) for r in records]
    return "\n".join([head, units, *rows])


def _unit(name: str) -> str:
    return "[mas]" if "_mas" in name else "[mrad]" if "_mrad" in name else "[0..1]"


def format_summary(summary: dict[str, dict[str, float]], n_runs: int) -> str:
    """The statistics of each metric over ``n_runs`` runs, one line per metric."""
    lines = [f"{f'over {n_runs} runs':26s}" + "".join(f"{s:>12s}" for s in STATISTICS)]
    for name, stats in summary.items():
        lines.append(f"{_label(name) + ' ' + _unit(name):26s}"
                     + "".join(f"{stats[s]:12.4g}" for s in STATISTICS))
    return "\n".join(lines)
