"""Confidence-bounded verdicts from Monte Carlo runs: "the bound holds for at least P_C of
the population, shown with confidence c".

Two numbers are kept apart (ECSS tools often conflate them): the **probability level** P_C
of ECSS-E-ST-60-10C (the fraction of the population that must meet the bound) and the
**confidence** c of the Monte Carlo estimate of that fraction (Hanson & Beard,
NASA/TP-2010-216447: "met for at least y % of cases with 90 % confidence").

**The independent unit is the Monte Carlo run.** Windows inside one run share the same
disturbance realisation and are correlated, so they are not independent trials. With ``k``
of ``n`` units meeting the bound, the one-sided Clopper-Pearson bounds at confidence c give

* **pass** when the lower bound ``Beta⁻¹(1 - c; k, n - k + 1) >= P_C``,
* **fail** when the upper bound ``Beta⁻¹(c; k + 1, n - k) < P_C``,
* **inconclusive** otherwise, with the number of further runs that would make it pass if
  all of them met the bound (:func:`runs_needed`).

With zero failures the lower bound is ``(1 - c)^(1/n)``, so the pass needs
``n >= ln(1 - c) / ln(P_C)`` runs (45 for 95 %/90 %, 59 for 95 %/95 %, 299 for 99 %/95 %):
Wilks' first-order tolerance bound, the same test. A clear failure (few runs meeting) is
decided by the upper bound with few runs.

How the ECSS statistical interpretations (E-ST-60-10C; ESSB-HB-E-003 §5) are counted, with
``I[r, j]`` the pass indicator of window ``j`` of run ``r``:

* **temporal** (each realisation meets the bound for >= P_C of the time; worst-case
  system): run ``r`` meets when ``mean_j I[r, j] >= P_C``; ``k`` = runs meeting, ``n`` = runs.
* **ensemble** (at every time, >= P_C of the realisations meet it; worst-case time): at
  each window position ``j`` (the same times in every run, so every run must have the same
  windows) ``k_j = sum_r I[r, j]``; the worst position decides, ``k = min_j k_j``,
  ``n`` = runs. (Taking the minimum over positions after the bound is mildly optimistic
  when there are many positions; with one window per run it is exact.)
* **mixed** (>= P_C of random (time, realisation) pairs meet it): the pooled fraction over
  all ``N`` pairs, with an **effective sample size** for the correlation of windows inside a
  run: the Kish design effect ``n_eff = N / (1 + (m - 1) ρ)``, ``m`` the mean windows per
  run and ``ρ`` the intra-run correlation of ``I`` (one-way ANOVA estimator, clamped to
  [0, 1]; ρ = 1, i.e. ``n_eff`` = runs, when it cannot be estimated: one run, or no
  variation at all). ``k_eff = fraction * n_eff`` and Clopper-Pearson with real-valued
  arguments (Beta quantiles). With one window per run ``n_eff`` = runs exactly, so mixed
  equals temporal.

Runs added adaptively until a verdict appears would inflate the confidence (repeated
looks); :func:`runs_needed` is a planning figure: fix the run count before running.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Literal

import numpy as np

from .sizing import all_pass_is_enough, zero_failure_runs  # noqa: F401 (re-exported)
from .windows import PointingError

Interpretation = Literal["temporal", "ensemble", "mixed"]
INTERPRETATIONS = ("temporal", "ensemble", "mixed")
OPERATORS = ("<", "<=", ">", ">=")


def _check_pc(probability: float, confidence: float) -> None:
    if not 0.0 < probability < 1.0:
        raise PointingError(f"probability P_C must lie strictly between 0 and 1, got "
                            f"{probability!r}")
    if not 0.0 < confidence < 1.0:
        raise PointingError(f"confidence must lie strictly between 0 and 1, got "
                            f"{confidence!r}")


def _check_kn(k: float, n: float) -> None:
    if not (n >= 0 and 0 <= k <= n):
        raise PointingError(f"need 0 <= k <= n, got k = {k!r}, n = {n!r}")


def clopper_pearson(k: float, n: float, confidence: float) -> tuple[float, float]:
    """One-sided Clopper-Pearson bounds (lower, upper) on a proportion, each at
    ``confidence``: ``lower = Beta⁻¹(1 - c; k, n - k + 1)`` (0 when k = 0), ``upper =
    Beta⁻¹(c; k + 1, n - k)`` (1 when k = n). ``k`` and ``n`` may be real (effective
    counts). These are the ends of the two-sided exact interval at level ``2c - 1``."""
    from scipy.special import betaincinv   # Beta quantile; scipy.stats costs ~0.6 s to import

    _check_kn(k, n)
    if not 0.0 < confidence < 1.0:
        raise PointingError(f"confidence must lie strictly between 0 and 1, got "
                            f"{confidence!r}")
    if n == 0:
        return 0.0, 1.0
    alpha = 1.0 - confidence
    if k == 0:
        lower = 0.0
    elif k == n:
        lower = alpha ** (1.0 / n)          # Beta(n, 1) quantile in closed form
    else:
        lower = float(betaincinv(k, n - k + 1, alpha))
    if k == n:
        upper = 1.0
    elif k == 0:
        upper = 1.0 - alpha ** (1.0 / n)    # Beta(1, n) quantile in closed form
    else:
        upper = float(betaincinv(k + 1, n - k, confidence))
    return lower, upper


def _passes(k: float, n: float, probability: float, confidence: float) -> bool:
    """``lower bound >= P_C``, decided on the Beta CDF (no quantile inversion):
    ``Beta⁻¹(1 - c) >= P`` ⇔ ``F(P) <= 1 - c``; for k = n exactly ``P**n <= 1 - c``."""
    if n <= 0 or k <= 0:
        return False
    if k == n:
        return all_pass_is_enough(n, probability, confidence)
    from scipy.special import betainc   # the Beta CDF

    return float(betainc(k, n - k + 1, probability)) <= 1.0 - confidence


def _fails(k: float, n: float, probability: float, confidence: float) -> bool:
    """``upper bound < P_C``: ``Beta⁻¹(c; k+1, n-k) < P`` ⇔ ``F(P) > c``."""
    from scipy.special import betainc   # the Beta CDF

    if n <= 0 or k >= n:
        return False
    if k == 0:
        return (1.0 - probability) ** n < 1.0 - confidence
    return float(betainc(k + 1, n - k, probability)) > confidence


def runs_needed(k: float, n: float, probability: float, confidence: float,
                max_extra: int = 100000, *, units_per_run: float = 1.0) -> int | None:
    """Further runs that would make the verdict pass if every one of them met the bound
    (each adds ``units_per_run`` meeting units; > 1 for mixed with an effective sample
    size). 0 when it already passes; None when not within ``max_extra`` runs."""
    _check_pc(probability, confidence)
    _check_kn(k, n)

    def ok(m: int) -> bool:
        return _passes(k + m * units_per_run, n + m * units_per_run, probability, confidence)

    if ok(0):
        return 0
    if not ok(max_extra):
        return None
    lo, hi = 0, 1
    while not ok(hi):                       # the lower bound grows with every passing run
        lo, hi = hi, min(2 * hi, max_extra)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return hi


@dataclass(frozen=True)
class StatisticalVerdict:
    """A confidence-bounded verdict. ``units_meeting`` of ``n_units`` (real for mixed with
    an effective sample size) meet the bound; ``fraction`` = their ratio with one-sided
    Clopper-Pearson bounds ``fraction_lower``/``fraction_upper`` at ``confidence``;
    ``runs_needed``: further all-meeting runs that would make it pass (0 for pass, None for
    fail or when out of reach); ``effective_sample_size``: n_eff (mixed) or ``n_units``."""

    verdict: str
    runs: int
    units_meeting: float
    n_units: float
    fraction: float
    fraction_lower: float
    fraction_upper: float
    probability: float
    confidence: float
    runs_needed: int | None
    interpretation: str
    effective_sample_size: float
    explanation: str

    def to_dict(self) -> dict:
        """Plain JSON-ready dict (results.json ``cases[].statistics``)."""
        return asdict(self)


def _pct(x: float) -> str:
    return f"{100.0 * x:.4g} %"


def decide(k: float, n: float, probability: float, confidence: float,
           interpretation: str, *, runs: int | None = None,
           units_per_run: float = 1.0) -> StatisticalVerdict:
    """Verdict for ``k`` of ``n`` units meeting the bound (see the module docstring).
    ``runs``: Monte Carlo runs behind the units (default ``n``); ``units_per_run``: units
    each further run adds (for :func:`runs_needed`)."""
    _check_pc(probability, confidence)
    _check_kn(k, n)
    if interpretation not in INTERPRETATIONS:
        raise PointingError(f"interpretation must be one of {', '.join(INTERPRETATIONS)}, "
                            f"got {interpretation!r}")
    runs = round(n) if runs is None else int(runs)
    lower, upper = clopper_pearson(k, n, confidence)
    frac = k / n if n > 0 else float("nan")
    kn = f"{k:g} of {n:g}" if interpretation == "mixed" else f"{int(k)} of {int(n)}"
    bounds = (f"{_pct(frac) if n > 0 else 'no'} meeting, one-sided {_pct(confidence)} "
              f"bounds [{_pct(lower)}, {_pct(upper)}]")
    if _passes(k, n, probability, confidence):
        verdict, need = "pass", 0
        why = (f"pass: {kn} units meet the bound ({bounds}); the lower bound is at least "
               f"P_C = {_pct(probability)}")
    elif _fails(k, n, probability, confidence):
        verdict, need = "fail", None
        why = (f"fail: {kn} units meet the bound ({bounds}); the upper bound is below "
               f"P_C = {_pct(probability)}")
    else:
        verdict = "inconclusive"
        need = runs_needed(k, n, probability, confidence, units_per_run=units_per_run)
        more = (f"{need} more runs all meeting the bound would make it pass"
                if need is not None else "no feasible number of further runs decides it")
        why = (f"inconclusive: {kn} units meet the bound ({bounds}), which neither shows "
               f"P_C = {_pct(probability)} nor excludes it; {more}")
    return StatisticalVerdict(verdict, runs, float(k), float(n), frac, lower, upper,
                              float(probability), float(confidence), need, interpretation,
                              float(n), why)


def _meets(values: np.ndarray, operator: str, threshold: float) -> np.ndarray:
    if operator not in OPERATORS:
        raise PointingError(f"operator must be one of {', '.join(OPERATORS)}, got "
                            f"{operator!r}")
    return {"<": np.less, "<=": np.less_equal, ">": np.greater,
            ">=": np.greater_equal}[operator](values, threshold)


def intra_run_correlation(indicators: list[np.ndarray]) -> float:
    """ρ of the pass indicators within runs, one-way ANOVA estimator (unequal run sizes
    via ``m0``), clamped to [0, 1]; 1 when it cannot be estimated (one run, or no
    variation within or between runs)."""
    r = len(indicators)
    sizes = np.array([x.size for x in indicators], dtype=float)
    N = float(sizes.sum())
    if r < 2 or N <= r:
        return 1.0
    means = np.array([float(np.mean(x)) for x in indicators])
    grand = float(sum(float(np.sum(x)) for x in indicators)) / N
    ssb = float(np.sum(sizes * (means - grand) ** 2))
    ssw = float(sum(float(np.sum((x - mu) ** 2)) for x, mu in zip(indicators, means,
                                                                    strict=True)))
    msb = ssb / (r - 1)
    msw = ssw / (N - r)
    m0 = (N - float(np.sum(sizes ** 2)) / N) / (r - 1)
    denom = msb + (m0 - 1.0) * msw
    if denom <= 0.0:
        return 1.0
    return float(min(1.0, max(0.0, (msb - msw) / denom)))


def verdict_from_windows(per_run_values: list[np.ndarray], threshold: float, operator: str,
                         interpretation: str, probability: float,
                         confidence: float) -> StatisticalVerdict:
    """Verdict from each run's per-window magnitudes (a list of (J_r,) arrays) against
    ``value operator threshold``, counted per ``interpretation`` (module docstring)."""
    _check_pc(probability, confidence)
    runs = [np.asarray(v, dtype=float).ravel() for v in per_run_values]
    if not runs:
        raise PointingError("no Monte Carlo runs to judge")
    if any(v.size == 0 for v in runs):
        raise PointingError("a run has no windows")
    if any(not np.all(np.isfinite(v)) for v in runs):
        raise PointingError("per-window values contain NaN or infinite values")
    ind = [_meets(v, operator, threshold).astype(float) for v in runs]
    R = len(ind)
    if interpretation == "temporal":
        k = sum(int(np.sum(x) >= probability * x.size - 1e-9 * x.size) for x in ind)
        out = decide(k, R, probability, confidence, interpretation, runs=R)
        return _explained(out, f"temporal: a run meets when >= {_pct(probability)} of its "
                               "windows meet the bound")
    if interpretation == "ensemble":
        J = {x.size for x in ind}
        if len(J) != 1:
            raise PointingError(f"ensemble interpretation needs the same windows in every "
                                f"run; runs have {sorted(J)} windows")
        k = int(np.min(np.sum(np.stack(ind), axis=0)))
        out = decide(k, R, probability, confidence, interpretation, runs=R)
        return _explained(out, f"ensemble: the worst of {J.pop()} window positions decides")
    if interpretation != "mixed":
        raise PointingError(f"interpretation must be one of {', '.join(INTERPRETATIONS)}, "
                            f"got {interpretation!r}")
    N = float(sum(x.size for x in ind))
    met = float(sum(float(np.sum(x)) for x in ind))
    rho = intra_run_correlation(ind)
    n_eff = N / (1.0 + (N / R - 1.0) * rho)
    k_eff = min(n_eff, met * (n_eff / N))       # exactly ``met`` when n_eff == N
    out = decide(k_eff, n_eff, probability, confidence, interpretation, runs=R,
                 units_per_run=n_eff / R)
    how = (f"mixed: one window per run, so the {R} runs are the units (n_eff = runs)"
           if N == R else f"mixed: {int(N)} (run, window) pairs, intra-run correlation "
                          f"{rho:.3g}, effective sample size {n_eff:.4g}")
    out = _explained(out, how)
    return StatisticalVerdict(**{**asdict(out), "effective_sample_size": float(n_eff)})


def _explained(v: StatisticalVerdict, how: str) -> StatisticalVerdict:
    return StatisticalVerdict(**{**asdict(v), "explanation": f"{v.explanation} ({how})"})
