"""Confidence-bounded verdicts: Clopper-Pearson against scipy, run counts, interpretations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.stats import binomtest

from fgs_verify.pointing.statistics import (clopper_pearson, decide, intra_run_correlation,
                                            runs_needed, verdict_from_windows,
                                            zero_failure_runs)


@settings(max_examples=200, deadline=None)
@given(n=st.integers(1, 400), data=st.data(), c=st.floats(0.55, 0.999))
def test_clopper_pearson_is_scipy_exact_interval_at_the_one_sided_level(n, data, c):
    k = data.draw(st.integers(0, n))
    lo, hi = clopper_pearson(k, n, c)
    ci = binomtest(k, n).proportion_ci(confidence_level=2 * c - 1, method="exact")
    assert lo == pytest.approx(ci.low, rel=1e-9, abs=1e-12)
    assert hi == pytest.approx(ci.high, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("p, c, n", [(0.95, 0.90, 45), (0.95, 0.95, 59), (0.99, 0.95, 299),
                                     (0.9973, 0.95, 1109), (0.95, 0.99, 90)])
def test_zero_failure_run_counts(p, c, n):
    assert zero_failure_runs(p, c) == n
    # independently: the smallest n whose all-pass exact lower bound reaches P
    lower = binomtest(n, n).proportion_ci(confidence_level=2 * c - 1, method="exact").low
    before = binomtest(n - 1, n - 1).proportion_ci(confidence_level=2 * c - 1,
                                                   method="exact").low
    assert before < p <= lower


@pytest.mark.parametrize("p, c, n", [(0.5, 0.75, 2), (0.5, 0.875, 3), (0.5, 0.9375, 4)])
def test_zero_failure_runs_exact_at_integers(p, c, n):
    # ln(1 - c) / ln(p) is exactly n: n runs give a lower bound of exactly p (pass)
    assert math.log(1 - c) / math.log(p) == pytest.approx(n)
    assert zero_failure_runs(p, c) == n
    assert decide(n, n, p, c, "temporal").verdict == "pass"
    assert decide(n - 1, n - 1, p, c, "temporal").verdict != "pass"


def test_all_of_ten_runs_is_inconclusive_and_35_more_decide():
    v = decide(10, 10, 0.95, 0.90, "temporal")
    assert v.verdict == "inconclusive" and v.runs_needed == 35
    assert v.fraction == 1.0 and v.fraction_upper == 1.0
    assert v.fraction_lower == pytest.approx(0.1 ** (1 / 10))
    assert "35 more runs" in v.explanation
    assert decide(45, 45, 0.95, 0.90, "temporal").verdict == "pass"


@pytest.mark.parametrize("k", [0, 1, 3, 5])
def test_clear_failure_is_decided_with_ten_runs(k):
    v = decide(k, 10, 0.95, 0.90, "temporal")
    assert v.verdict == "fail" and v.runs_needed is None
    assert v.fraction_upper < 0.95


@settings(max_examples=100, deadline=None)
@given(n=st.integers(1, 200), data=st.data(), p=st.sampled_from([0.9, 0.95, 0.99]),
       c=st.sampled_from([0.8, 0.9, 0.95]))
def test_runs_needed_is_the_first_count_that_passes(n, data, p, c):
    k = data.draw(st.integers(0, n))
    m = runs_needed(k, n, p, c)
    assert m is not None
    assert decide(k + m, n + m, p, c, "temporal").verdict == "pass"
    if m > 0:
        assert decide(k + m - 1, n + m - 1, p, c, "temporal").verdict != "pass"
    lower, upper = clopper_pearson(k, n, c)
    v = decide(k, n, p, c, "temporal").verdict
    assert v == ("pass" if lower >= p else "fail" if upper < p else "inconclusive")


def test_runs_needed_out_of_reach_is_none():
    assert runs_needed(0, 100_000, 0.999, 0.95, max_extra=10) is None


def _runs(pattern):
    """Per-run values 0 (meets ``< 1``) or 2 (fails) from a boolean pattern."""
    return [np.where(np.asarray(r, bool), 0.0, 2.0) for r in pattern]


@settings(max_examples=100, deadline=None)
@given(st.lists(st.booleans(), min_size=1, max_size=80), st.sampled_from([0.9, 0.95]))
def test_mixed_with_one_window_per_run_equals_temporal(meets, p):
    vals = _runs([[m] for m in meets])
    t = verdict_from_windows(vals, 1.0, "<", "temporal", p, 0.9)
    m = verdict_from_windows(vals, 1.0, "<", "mixed", p, 0.9)
    e = verdict_from_windows(vals, 1.0, "<", "ensemble", p, 0.9)
    for other in (m, e):
        assert (other.units_meeting, other.n_units, other.verdict, other.runs_needed) == (
            t.units_meeting, t.n_units, t.verdict, t.runs_needed)
    assert m.effective_sample_size == len(meets)


def test_temporal_counts_runs_meeting_for_p_c_of_their_windows():
    # 20 windows per run: 19 meeting is 95 %, 18 is not
    vals = _runs([[True] * 19 + [False]] * 6 + [[True] * 18 + [False] * 2] * 4)
    v = verdict_from_windows(vals, 1.0, "<", "temporal", 0.95, 0.9)
    assert (v.units_meeting, v.n_units, v.runs) == (6, 10, 10)
    assert v.verdict == "fail"


def test_ensemble_worst_window_position_decides():
    pattern = np.ones((30, 5), bool)
    pattern[:4, 2] = False                     # position 2 fails in 4 of 30 runs
    pattern[0, 4] = False
    v = verdict_from_windows(_runs(pattern), 1.0, "<", "ensemble", 0.9, 0.9)
    assert (v.units_meeting, v.n_units) == (26, 30)
    with pytest.raises(ValueError, match="same windows"):
        verdict_from_windows(_runs([[True] * 3, [True] * 4]), 1.0, "<", "ensemble", 0.9, 0.9)


def test_mixed_fully_correlated_windows_count_as_runs():
    # each run meets in all its windows or in none: no more information than one per run
    pattern = [[True] * 50] * 40 + [[False] * 50] * 2
    v = verdict_from_windows(_runs(pattern), 1.0, "<", "mixed", 0.9, 0.9)
    assert v.effective_sample_size == pytest.approx(42)
    assert v.units_meeting == pytest.approx(40)


def test_intra_run_correlation_recovers_a_beta_binomial_icc():
    # pass probability per run ~ Beta(a, b): the indicators' ICC is 1 / (a + b + 1)
    rng = np.random.default_rng(4)
    a, b = 6.0, 2.0
    runs = [(rng.random(40) < q).astype(float) for q in rng.beta(a, b, size=3000)]
    assert intra_run_correlation(runs) == pytest.approx(1 / (a + b + 1), abs=0.015)


def test_mixed_independent_windows_use_nearly_all_pairs():
    rng = np.random.default_rng(9)
    vals = [rng.uniform(0.0, 1.0, size=30) for _ in range(50)]     # iid, 97 % meet 0.97
    v = verdict_from_windows(vals, 0.97, "<=", "mixed", 0.95, 0.9)
    assert v.effective_sample_size > 0.8 * 1500
    assert v.fraction == pytest.approx(np.mean(np.concatenate(vals) <= 0.97))
    assert v.runs == 50


@pytest.mark.parametrize("op, threshold, verdict", [("<", 1.0, "pass"), (">", 1.0, "fail"),
                                                     (">=", 0.0, "pass")])
def test_operators(op, threshold, verdict):
    vals = [np.zeros(3)] * 60
    assert verdict_from_windows(vals, threshold, op, "temporal", 0.95, 0.95).verdict == verdict


def test_to_dict_has_the_results_json_statistics_keys():
    d = decide(10, 10, 0.95, 0.9, "temporal").to_dict()
    for key in ("runs", "units_meeting", "fraction", "fraction_lower", "fraction_upper",
                "probability", "confidence", "runs_needed", "interpretation"):
        assert key in d


@pytest.mark.parametrize("kwargs", [dict(probability=1.0), dict(confidence=0.0),
                                    dict(interpretation="worst")])
def test_bad_arguments(kwargs):
    args = dict(k=3, n=5, probability=0.9, confidence=0.9, interpretation="temporal") | kwargs
    with pytest.raises(ValueError):
        decide(**args)
    with pytest.raises(ValueError):
        decide(6, 5, 0.9, 0.9, "temporal")
