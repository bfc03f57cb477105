"""Monte Carlo sizing with the standard library only (imported by ``validate``, which must
start fast): the zero-failure run count of the Clopper-Pearson / Wilks rule."""

from __future__ import annotations

import math


def check_probability_confidence(probability: float, confidence: float) -> None:
    """``ValueError`` (a :class:`~fgs_verify.pointing.windows.PointingError` in the
    statistics module) unless both lie strictly between 0 and 1."""
    if not 0.0 < probability < 1.0:
        raise ValueError(f"probability P_C must lie strictly between 0 and 1, got "
                         f"{probability!r}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must lie strictly between 0 and 1, got {confidence!r}")


def all_pass_is_enough(n: float, probability: float, confidence: float) -> bool:
    """With all ``n`` units meeting the bound, is the one-sided lower bound ``(1 - c)^(1/n)``
    >= P_C? Decided as ``P**n <= 1 - c`` (no root: exact at integers)."""
    return n > 0 and probability ** n <= 1.0 - confidence


def zero_failure_runs(probability: float, confidence: float) -> int:
    """Fewest runs that pass with none failing: the smallest ``n`` with ``P**n <= 1 - c``,
    i.e. ``ceil(ln(1 - c) / ln(P))`` decided exactly at integers (45 for 0.95/0.90, 59 for
    0.95/0.95, 299 for 0.99/0.95)."""
    check_probability_confidence(probability, confidence)
    n = max(1, math.ceil(math.log(1.0 - confidence) / math.log(probability)) - 1)
    while not all_pass_is_enough(n, probability, confidence):
        n += 1
    return n
