"""The probability of compliance over uncertain parameters and seeds.

Each (parameter sample, seed) run is one unit: it meets the bound or not. With samples drawn
from the parameters' distributions and fresh seeds, the units are independent draws of the
population "this design under its stated uncertainty", so the fraction meeting the bound
estimates the probability of compliance and the one-sided Clopper–Pearson bounds
(:func:`fgs_verify.pointing.statistics.decide`) say what it shows at the stated confidence
(ECSS-E-ST-60-10C's statistical interpretation over the ensemble).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..pointing.statistics import StatisticalVerdict, decide


@dataclass(frozen=True)
class Compliance:
    """``verdict`` over ``n`` units of which ``k`` met the bound (see :func:`compliance`)."""

    verdict: StatisticalVerdict
    k: int
    n: int


def compliance(meets: np.ndarray, probability: float, confidence: float) -> Compliance:
    """Verdict on the probability of compliance from the units' indicators ``meets`` (n,)
    (bool); ``probability`` P_C and ``confidence`` as in the pointing criteria."""
    meets = np.asarray(meets, dtype=bool).ravel()
    n, k = int(meets.size), int(meets.sum())
    v = decide(k, n, probability, confidence, "ensemble", runs=n)
    return Compliance(v, k, n)


__all__ = ["Compliance", "compliance"]
