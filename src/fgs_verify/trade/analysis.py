"""The answers a designer needs from the evaluated points.

* **feasible region**: the points whose verdict is ``pass``;
* **boundary** (grid designs): for each combination of the other factors, the limit of one
  numeric factor that meets the requirement, interpolated between the last passing and the
  first non-passing grid value where the deciding statistic (``bound_value``) crosses the
  threshold, on a log axis for log factors. Its uncertainty band: the same crossing for
  "not fail" (``optimistic_value``), i.e. where the Clopper-Pearson band admits P_C; the
  Monte Carlo cannot decide between the two at this confidence. The interpolated limit
  never passes a grid point that does not pass;
* **global sensitivity** of the metric (the points' ``value``) to each factor over its
  range: for a grid, the exact variance-based first-order and total indices of the grid
  itself (factors uniform over their grid values, i.e. log-uniform for log ranges); for
  Latin-hypercube / Sobol designs, SALib's RBD-FAST first-order indices;
* **cheapest feasible point** when factors give a ``cost``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .expressions import evaluate_number
from .plan import TradePlan

SALIB_HINT = 'pip install "fgs-verify[trade]"'


def _margin(value: float | None, operator: str, threshold: float) -> float | None:
    if value is None:
        return None
    return threshold - value if operator in ("<", "<=") else value - threshold


def _is_numeric(values) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)


def _interp(a: float, b: float, t: float, log: bool) -> float:
    if log and a > 0 and b > 0:
        return math.exp(math.log(a) + t * (math.log(b) - math.log(a)))
    return a + t * (b - a)


def _crossing(b_in: float, b_out: float, m_in: float, m_out: float | None, log: bool) -> float:
    """Where the margin falls to 0 between a meeting value (``m_in`` >= 0) and the next;
    at ``b_in`` itself when the neighbour's margin is not negative (not decided there)."""
    if m_out is None or m_out >= 0.0 or m_in - m_out <= 0.0:
        return float(b_in)
    x = float(_interp(b_in, b_out, max(0.0, min(1.0, m_in / (m_in - m_out))), log))
    # never on (or past) the value that does not meet, whatever the rounding
    return x if (x - b_out) * (b_in - b_out) > 0 else math.nextafter(b_out, b_in)


def _segments(ok: list[bool]) -> list[tuple[int, int]]:
    out, start = [], None
    for j, good in enumerate([*ok, False]):
        if good and start is None:
            start = j
        elif not good and start is not None:
            out.append((start, j - 1))
            start = None
    return out


def limit_along(b: list[float], ok: list[bool], margins: list[float | None], log: bool
                ) -> dict[str, Any]:
    """The feasible part of one line of points (``b`` increasing; ``ok``: meets).

    ``kind``: ``upper`` (feasible for b <= limit), ``lower`` (b >= limit), ``interval``,
    ``several``, ``all`` or ``none``; ``intervals``: ``[lo, hi]`` per feasible stretch, the
    ends interpolated (a range end where the stretch reaches it).
    """
    segs = _segments(ok)
    n = len(b)
    if not segs:
        return {"kind": "none", "limit": None, "intervals": []}
    intervals = []
    for s, e in segs:
        lo = b[0] if s == 0 else _crossing(b[s], b[s - 1], margins[s], margins[s - 1], log)
        hi = b[-1] if e == n - 1 else _crossing(b[e], b[e + 1], margins[e], margins[e + 1],
                                                log)
        intervals.append([lo, hi])
    if len(segs) > 1:
        return {"kind": "several", "limit": None, "intervals": intervals}
    s, e = segs[0]
    if s == 0 and e == n - 1:
        return {"kind": "all", "limit": None, "intervals": intervals}
    if s == 0:
        return {"kind": "upper", "limit": intervals[0][1], "intervals": intervals,
                "bracket": [b[e], b[e + 1]]}
    if e == n - 1:
        return {"kind": "lower", "limit": intervals[0][0], "intervals": intervals,
                "bracket": [b[s - 1], b[s]]}
    return {"kind": "interval", "limit": None, "intervals": intervals}


def boundaries(plan: TradePlan, results: list, link) -> list[dict]:
    """For each numeric grid factor: its limit at every combination of the other factors
    (``rows[].at``), with the optimistic edge (``limit_optimistic``) as its uncertainty."""
    if plan.spec.design != "grid" or not results:
        return []
    names = plan.factor_names
    out = []
    for i, f in enumerate(plan.spec.factors):
        col = [r.factors[names[i]] for r in results]
        if len(set(col)) < 2 or not _is_numeric(col):
            continue
        log = f.spacing == "log"
        groups: dict[tuple, list] = {}
        for r in results:
            key = tuple(r.factors[n] for j, n in enumerate(names) if j != i)
            groups.setdefault(key, []).append(r)
        rows = []
        for key, members in groups.items():
            members.sort(key=lambda r: r.factors[names[i]])
            b = [float(r.factors[names[i]]) for r in members]
            cons = limit_along(b, [r.verdict == "pass" for r in members],
                               [_margin(r.bound_value, link.operator, link.threshold)
                                for r in members], log)
            opt = limit_along(b, [r.verdict in ("pass", "inconclusive") for r in members],
                              [_margin(r.optimistic_value, link.operator, link.threshold)
                               for r in members], log)
            at = {n: v for n, v in zip([n for j, n in enumerate(names) if j != i], key,
                                       strict=True)}
            rows.append({"at": at, **cons, "limit_optimistic": opt["limit"],
                         "kind_optimistic": opt["kind"],
                         "intervals_optimistic": opt["intervals"]})
        out.append({"factor": f.key, "unit": f.unit, "spacing": f.spacing, "rows": rows})
    return out


def grid_sensitivity(plan: TradePlan, results: list) -> dict:
    """Variance-based first-order (``S1``) and total (``ST``) indices of ``value`` on a full
    grid (factors uniform over their grid values)."""
    shape = [len({r.factors[n] for r in results}) for n in plan.factor_names]
    y = np.array([np.nan if r.value is None else r.value for r in results], dtype=float)
    note = ("variance-based indices of the grid itself: factors uniform over their grid "
            "values (log-uniform for log ranges)")
    if math.prod(shape) != y.size or not np.all(np.isfinite(y)):
        return {"method": "grid-variance", "note": "not computed: some points have no value "
                "or the grid was thinned unevenly", "indices": {}}
    y = y.reshape(shape)
    var = float(np.var(y))
    indices = {}
    for i, name in enumerate(plan.factor_names):
        others = tuple(j for j in range(len(shape)) if j != i)
        main = np.mean(y, axis=others) if others else y
        s1 = float(np.var(main)) / var if var > 0 else 0.0
        st = float(np.mean(np.var(y, axis=i))) / var if var > 0 else 0.0
        indices[name] = {"S1": s1, "ST": st}
    return {"method": "grid-variance", "note": note, "variance": var, "indices": indices}


def sampled_sensitivity(plan: TradePlan, results: list) -> dict:
    """SALib RBD-FAST first-order indices of ``value`` on an lhs / sobol sample (log of the
    factor for log-uniform factors, the value's index for listed values)."""
    try:
        from SALib.analyze import rbd_fast
    except ImportError:
        return {"method": "rbd-fast", "note": f"SALib is not installed ({SALIB_HINT})",
                "indices": {}}
    ok = [r for r in results if r.value is not None]
    cols, bounds = [], []
    for f in plan.spec.factors:
        if f.values is not None:
            col = [f.values.index(r.factors[f.key]) for r in ok]
            bounds.append([0.0, float(len(f.values))])
        else:
            d = f.distribution
            log = d.kind == "log-uniform"
            col = [math.log10(r.factors[f.key]) if log else r.factors[f.key] for r in ok]
            bounds.append([math.log10(d.min), math.log10(d.max)] if log else [d.min, d.max])
        cols.append(col)
    x = np.array(cols, dtype=float).T
    y = np.array([r.value for r in ok], dtype=float)
    problem = {"num_vars": len(cols), "names": plan.factor_names, "bounds": bounds}
    m = max(1, min(10, len(ok) // 10))
    res = rbd_fast.analyze(problem, x, y, M=m, print_to_console=False, seed=0)
    return {"method": "rbd-fast", "note": "SALib RBD-FAST first-order indices", "indices": {
        n: {"S1": float(s)} for n, s in zip(plan.factor_names, res["S1"], strict=True)}}


def sensitivity(plan: TradePlan, results: list) -> dict:
    """The global sensitivity of the metric to each factor (see the module docstring)."""
    if plan.spec.design == "grid":
        return grid_sensitivity(plan, results)
    return sampled_sensitivity(plan, results)


def point_cost(plan: TradePlan, factors: dict[str, Any]) -> float | None:
    """Sum of the factors' ``cost`` expressions at a point (None when no factor has one)."""
    costs = [evaluate_number(f.cost, factors[f.key]) for f in plan.spec.factors
             if f.cost is not None]
    return sum(costs) if costs else None


def cheapest(plan: TradePlan, results: list) -> dict | None:
    """The passing point of lowest cost, or None."""
    if all(f.cost is None for f in plan.spec.factors):
        return None
    best = None
    for r in results:
        if r.verdict != "pass":
            continue
        c = point_cost(plan, r.factors)
        if best is None or c < best["cost"]:
            best = {"index": r.index, "factors": r.factors, "cost": c, "value": r.value}
    return best
