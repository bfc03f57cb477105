"""Monte Carlo of one scenario: many seeds, per-run metrics and their summary statistics.

::

    records = monte_carlo(model, settings, seeds=range(1, 101), executor=spec)
    summary = summarize(records)     # {metric: {"mean", "std", "min", "p95", "max"}}
    print(format_runs(records)); print(format_summary(summary, len(records)))

Used by ``fgs-verify simulate --runs N``. ``std`` is the sample standard deviation
(``ddof=1``; 0 for one run), ``p95`` the linear-interpolation percentile (as the
verification's ``p95`` statistic). Values are in the unit their name says (mas, mrad, 0..1).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from .engine import ScenarioRequest, ScenarioSettings, run_scenarios
from .progress import Progress
from .record import RunRecord

#: Metrics shown per run and summarised, in table order.
SUMMARY_METRICS = ("residual_std_mas_x", "residual_std_mas_y", "residual_rms_mas_x",
                   "residual_rms_mas_y", "residual_p2v_mas_x", "residual_p2v_mas_y",
                   "input_std_mas_x", "input_std_mas_y", "max_command_mrad_x",
                   "max_command_mrad_y", "saturated_fraction")
STATISTICS = ("mean", "std", "min", "p95", "max")


class MonteCarloFailed(RuntimeError):
    """The scenario could not be simulated (reason in the message)."""


def monte_carlo(model, settings: ScenarioSettings, seeds: Iterable[int], *, executor=None,
                cache=None, progress: Progress | None = None) -> list[RunRecord]:
    """The records of ``seeds`` (in seed order) through :func:`.engine.run_scenarios`."""
    seeds = sorted({int(s) for s in seeds})
    res = run_scenarios([ScenarioRequest(model, settings, seeds)], executor=executor,
                        cache=cache, progress=progress)
    out = res.outcomes[0]
    if out.status != "ok":
        raise MonteCarloFailed(out.reason)
    return [out.records[s] for s in seeds]


def summarize(records: Sequence[RunRecord], names: Sequence[str] = SUMMARY_METRICS
              ) -> dict[str, dict[str, float]]:
    """``{metric: {statistic: value}}`` over the runs (metrics every run reports)."""
    out = {}
    for name in names:
        if not records or any(name not in r.metrics for r in records):
            continue
        v = np.array([r.metrics[name] for r in records], dtype=float)
        out[name] = {"mean": float(np.mean(v)),
                     "std": float(np.std(v, ddof=1)) if v.size > 1 else 0.0,
                     "min": float(np.min(v)), "p95": float(np.percentile(v, 95.0)),
                     "max": float(np.max(v))}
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
