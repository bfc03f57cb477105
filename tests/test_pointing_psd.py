"""Frequency-domain windowed variances against an AR(1) process with an analytic PSD."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.signal import lfilter

from fgs_verify.pointing.psd import (cross_check, default_nperseg,
                                     expected_window_mean_variance,
                                     expected_windowed_variance, welch_psd)
from fgs_verify.pointing.windows import PointingError, WindowSpec, window_moments

RATE = 100.0
TAU_S = 0.5                             # correlation time of the first-order low-pass
A = np.exp(-1.0 / (TAU_S * RATE))       # x_k = a x_{k-1} + w_k
Q = 1e-6                                # var(w), arcsec^2


def _analytic_psd(n_freq: int = 200_001):
    """One-sided PSD of the AR(1), arcsec^2/Hz, on [0, Nyquist]."""
    f = np.linspace(0.0, RATE / 2, n_freq)
    s = 2.0 * Q / RATE / np.abs(1.0 - A * np.exp(-2j * np.pi * f / RATE)) ** 2
    return f, s


def _acov(h):
    return Q / (1 - A ** 2) * A ** np.abs(h)


def _exact_window_stats(L: int) -> tuple[float, float]:
    """E[population variance] over L samples and Var[window mean], from the autocovariance."""
    h = np.arange(-(L - 1), L)
    var_mean = float(np.sum((L - np.abs(h)) * _acov(h))) / L ** 2
    return float(_acov(0)) - var_mean, var_mean


def _ar1(n: int, seed: int) -> np.ndarray:
    w = np.random.default_rng(seed).normal(0.0, np.sqrt(Q), size=(n, 2))
    x = lfilter([1.0], [1.0, -A], w, axis=0)
    return x[2000:]                      # drop the start-up transient


def test_analytic_psd_integrates_to_the_variance():
    f, s = _analytic_psd()
    assert np.trapezoid(s, f) == pytest.approx(_acov(0), rel=1e-6)


@pytest.mark.parametrize("window_s", [0.5, 2.0, 10.0])
def test_windowed_variance_formulas_against_the_exact_discrete_values(window_s):
    f, s = _analytic_psd()
    L = round(window_s * RATE) + 1
    var_exact, mean_exact = _exact_window_stats(L)
    # the continuous window of L samples spans L / rate (Dirichlet ~ sinc well below Nyquist)
    assert expected_windowed_variance(f, s, L / RATE) == pytest.approx(var_exact, rel=0.005)
    assert expected_window_mean_variance(f, s, L / RATE) == pytest.approx(mean_exact, rel=0.005)
    both = expected_windowed_variance(f, np.column_stack([s, 4 * s]), L / RATE)
    assert both.shape == (2,) and both[1] == pytest.approx(4 * both[0])


@pytest.mark.parametrize("n_freq", [2_001, 8_001])
def test_an_analytic_psd_on_a_coarse_grid_has_no_dc_rectangle_bias(n_freq):
    """The window-mean weight is 1 at DC: the rectangle rule would add S(0)·df/2 (a quarter
    of the 10 s window-mean variance on the 0.025 Hz grid, 7 % on the 0.00625 Hz one)."""
    f, s = _analytic_psd(n_freq)
    L = round(10.0 * RATE) + 1
    var_exact, mean_exact = _exact_window_stats(L)
    got = expected_window_mean_variance(f, s, L / RATE)
    rectangle = float(np.sum(s * np.sinc(f * L / RATE) ** 2) * (f[1] - f[0]))
    assert abs(rectangle - mean_exact) > 0.05 * mean_exact    # the bias this guards against
    assert got == pytest.approx(mean_exact, rel=0.02)
    assert expected_windowed_variance(f, s, L / RATE) == pytest.approx(var_exact, rel=0.02)


def test_a_periodogram_sums_to_the_variance_by_parseval():
    x = _ar1(2_000_000, seed=5)
    f, s = welch_psd([x], RATE, nperseg=x.shape[0])
    total = expected_windowed_variance(f, s, 1e9, periodogram=True)  # sinc² ~ 0 except DC
    np.testing.assert_allclose(total, np.var(x, axis=0), rtol=0.02)
    with pytest.raises(PointingError, match="uniform grid from 0"):
        expected_windowed_variance(f[1:], s[1:], 1.0, periodogram=True)


def test_time_domain_windowed_variance_matches_the_psd_prediction():
    x = _ar1(2_000_000, seed=21)
    window_s = 2.0
    mom = window_moments(x, RATE, WindowSpec(window_s))
    f, s = _analytic_psd()
    predicted = expected_windowed_variance(f, s, window_s)
    got = np.mean(mom.std ** 2, axis=0)
    np.testing.assert_allclose(got, predicted, rtol=0.02)
    # and the Welch estimate from the same data, split into "runs"
    runs = np.array_split(x, 20)
    fw, sw = welch_psd(list(runs), RATE, window_s=window_s)
    np.testing.assert_allclose(expected_windowed_variance(fw, sw, window_s, periodogram=True),
                               predicted, rtol=0.02)
    check = cross_check([window_moments(r, RATE, WindowSpec(window_s)).std for r in runs],
                        fw, sw, window_s, rate_hz=RATE)
    assert not check["warning"] and check["effective_window_s"] == pytest.approx(2.01)
    for ax in ("x", "y", "radial"):
        assert check["axes"][ax]["ratio"] == pytest.approx(1.0, abs=0.05)


def test_cross_check_warns_on_a_disagreement_over_the_tolerance():
    x = _ar1(200_000, seed=3)
    fw, sw = welch_psd([x], RATE, window_s=1.0)
    std = window_moments(x, RATE, WindowSpec(1.0)).std
    assert not cross_check(std, fw, sw, 1.0)["warning"]
    bad = cross_check(std * [1.4, 1.0], fw, sw, 1.0)
    assert bad["warning"] and "x" in bad["message"]
    assert bad["axes"]["x"]["ratio"] == pytest.approx(1.4, rel=0.06)


def test_welch_segments_cover_several_windows_when_the_run_allows():
    assert default_nperseg(310_001, 1000.0, 10.0) == 8 * 10_001
    assert default_nperseg(310_001, 1000.0, 310.0) == 310_001      # the whole run
    assert default_nperseg(5000, 1000.0, None) == 5000
    f, s = welch_psd([np.zeros((1000, 2)), np.ones((1000, 2))], 100.0, window_s=1.0)
    assert f[0] == 0.0 and f[-1] == pytest.approx(50.0) and s.shape == (f.size, 2)


def test_bad_psd_inputs():
    with pytest.raises(ValueError):
        welch_psd([], 100.0)
    with pytest.raises(ValueError):
        welch_psd([np.zeros((100, 3))], 100.0)
    with pytest.raises(ValueError):
        expected_windowed_variance(np.array([0.0, 1.0]), np.ones(3), 1.0)


@settings(max_examples=25, deadline=None)
@given(st.integers(16, 3000), st.integers(0, 2**31 - 1))
def test_one_segment_psd_equals_scipy_welch(n, seed):
    """The numpy single-segment path equals scipy.signal.welch with nperseg = n."""
    from scipy.fft import next_fast_len
    from scipy.signal import welch

    from fgs_verify.pointing.psd import one_segment_psd

    a = np.random.default_rng(seed).normal(size=(n, 2)).cumsum(axis=0)
    nfft = next_fast_len(n, real=True)
    f_ref, s_ref = welch(a, fs=250.0, nperseg=n, nfft=nfft, axis=0, detrend="constant",
                         scaling="density")
    f, s = one_segment_psd(a, 250.0, nfft)
    assert np.array_equal(f, f_ref)
    assert np.allclose(s, s_ref, rtol=1e-10, atol=1e-12 * float(np.max(s_ref)))
