"""Statistics over runs, margins, verdicts and the requirement roll-up.

Verdicts of a case: ``pass | fail | inconclusive | error | not_run``.
Status of a requirement: ``verified | failed | partial | not_verified``.

Margin is signed so that positive means "meets the criterion with room to spare":
``threshold - value`` for upper limits (``<``, ``<=``), ``value - threshold`` for lower
limits (``>``, ``>=``); the percentage is relative to ``|threshold|``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence


VERDICTS = ("pass", "fail", "inconclusive", "error", "not_run")
STATUSES = ("verified", "failed", "partial", "not_verified")

#: Fewest runs for which a statistic is meaningful; fewer -> ``inconclusive``.
#: A 95th percentile from fewer than 20 runs is an interpolation among the top values.
MIN_RUNS = {"value": 1, "mean": 1, "median": 1, "max": 1, "min": 1, "p95": 20}

_UPPER = ("<", "<=")


def meets(value: float, operator: str, threshold: float) -> bool:
    """True when ``value operator threshold`` holds."""
    return {"<": value < threshold, "<=": value <= threshold,
            ">": value > threshold, ">=": value >= threshold}[operator]


def margin(value: float, operator: str, threshold: float) -> tuple[float, float | None]:
    """Signed margin (same unit as ``threshold``) and in % of ``|threshold|`` (None if 0)."""
    m = (threshold - value) if operator in _UPPER else (value - threshold)
    pct = 100.0 * m / abs(threshold) if threshold != 0 else None
    return m, pct


def check_verdict(value: float, operator: str, threshold: float,
                  uncertainty: float = 0.0) -> str:
    """``pass``/``fail``, or ``inconclusive`` when |margin| <= ``uncertainty`` (> 0)."""
    m, _ = margin(value, operator, threshold)
    if uncertainty > 0.0 and abs(m) <= uncertainty:
        return "inconclusive"
    return "pass" if meets(value, operator, threshold) else "fail"


_SEVERITY = {"fail": 4, "error": 3, "inconclusive": 2, "not_run": 1, "pass": 0}


def worst_verdict(verdicts: Iterable[str]) -> str:
    """The most severe verdict: fail > error > inconclusive > not_run > pass."""
    vs = list(verdicts)
    return max(vs, key=_SEVERITY.__getitem__) if vs else "not_run"


def criterion_status(verdicts: Sequence[str]) -> str:
    """Roll the verdicts of a criterion's cases into a status.

    no case -> not_verified; any fail -> failed; all pass -> verified; some pass -> partial;
    otherwise (only not_run / error / inconclusive) -> not_verified.
    """
    if not verdicts:
        return "not_verified"
    if "fail" in verdicts:
        return "failed"
    if all(v == "pass" for v in verdicts):
        return "verified"
    if "pass" in verdicts:
        return "partial"
    return "not_verified"


def requirement_status(criterion_statuses: Sequence[str]) -> str:
    """Roll a requirement's criterion statuses up.

    any failed -> failed; all verified -> verified; any verified or partial -> partial;
    else not_verified.
    """
    if not criterion_statuses:
        return "not_verified"
    if "failed" in criterion_statuses:
        return "failed"
    if all(s == "verified" for s in criterion_statuses):
        return "verified"
    if any(s in ("verified", "partial") for s in criterion_statuses):
        return "partial"
    return "not_verified"


def is_finite_number(value: object) -> bool:
    """True for a real, finite number."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(
        float(value))
