"""A design point's confidence-bounded verdict from its per-run values.

The run is the independent unit (:mod:`fgs_verify.pointing.statistics`): ``k`` of ``n``
runs meet ``value operator threshold``; pass / fail / inconclusive from the one-sided
Clopper-Pearson bounds at the stated confidence against P_C.

Two order statistics turn the verdict into a number that can be interpolated between
points (the feasibility boundary):

* ``bound_value``: the value that decides a pass. With ``f`` the most failing runs of ``n``
  that still pass, the verdict is pass exactly when the ``(f+1)``-th worst run meets the
  bound (``f = 0`` for n = 45 at 95 %/90 %: the worst run, Wilks' tolerance bound);
* ``optimistic_value``: the same for "not fail": the ``(g+1)``-th worst run, ``g`` the most
  failing runs that are not yet a fail. Between the two edges the Monte Carlo cannot
  decide at this confidence (the boundary's uncertainty band).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

_UPPER = ("<", "<=")


@dataclass(frozen=True)
class PointVerdict:
    """``units_meeting`` of ``runs`` meet the bound; fractions and bounds at confidence."""

    verdict: str
    runs: int
    units_meeting: int
    fraction: float
    fraction_lower: float
    fraction_upper: float
    runs_needed: int | None
    bound_value: float
    optimistic_value: float
    explanation: str


def meets(values: np.ndarray, operator: str, threshold: float) -> np.ndarray:
    """Per-run pass indicator of ``value operator threshold``."""
    return {"<": np.less, "<=": np.less_equal, ">": np.greater,
            ">=": np.greater_equal}[operator](values, threshold)


def _edge(n: int, probability: float, confidence: float, verdicts: tuple[str, ...]) -> int:
    """Most failing runs of ``n`` for which the verdict is still in ``verdicts`` (-1: none)."""
    from ..pointing.statistics import decide

    def ok(f: int) -> bool:   # monotone: more failing runs never improve the verdict
        return decide(n - f, n, probability, confidence, "temporal").verdict in verdicts

    if n == 0 or not ok(0):
        return -1
    lo, hi = 0, n + 1        # ok(lo) holds; hi is past the end or fails
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if mid <= n and ok(mid) else (lo, mid)
    return lo


def worst_first(values: np.ndarray, operator: str) -> np.ndarray:
    """``values`` ordered from the worst run (farthest on the failing side) to the best."""
    v = np.sort(np.asarray(values, dtype=float))
    return v[::-1] if operator in _UPPER else v


def judge(values, operator: str, threshold: float, probability: float,
          confidence: float) -> PointVerdict:
    """The verdict of one point from its per-run values (see the module docstring)."""
    from ..pointing.statistics import decide

    v = np.asarray(values, dtype=float)
    n = int(v.size)
    k = int(np.count_nonzero(meets(v, operator, threshold)))
    out = decide(k, n, probability, confidence, "temporal")
    ordered = worst_first(v, operator)
    f_pass = _edge(n, probability, confidence, ("pass",))
    g_not_fail = min(_edge(n, probability, confidence, ("pass", "inconclusive")), n - 1)
    return PointVerdict(out.verdict, n, k, out.fraction, out.fraction_lower,
                        out.fraction_upper, out.runs_needed,
                        float(ordered[max(f_pass, 0)]), float(ordered[max(g_not_fail, 0)]),
                        out.explanation)


def clearly_fails(values, operator: str, threshold: float, probability: float,
                  confidence: float, spend: float = 0.1) -> bool:
    """True when the runs so far show a fail even at the stricter confidence
    ``1 - spend (1 - confidence)``: the early look of a point, which spends a tenth of the
    error rate, so that a clear failure stops after a few runs (module :mod:`.evaluate`)."""
    from ..pointing.statistics import decide

    v = np.asarray(values, dtype=float)
    k = int(np.count_nonzero(meets(v, operator, threshold)))
    strict = 1.0 - spend * (1.0 - confidence)
    return decide(k, int(v.size), probability, strict, "temporal").verdict == "fail"
