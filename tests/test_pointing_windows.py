"""Pointing windows and indices against closed forms and direct numpy per-window sums."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fgs_verify.errors import FgsVerifyError
from fgs_verify.pointing import _kernels
from fgs_verify.pointing.indices import evaluate_index, index_values, summarize
from fgs_verify.pointing.windows import (WindowError, WindowSet, WindowSpec, make_windows,
                                         moments_numpy, moments_of, timed_windows,
                                         window_moments, window_pairs, window_starts)


def _direct(e, lo, hi):
    """Per-window mean and population std, one numpy call per window (the reference)."""
    mean = np.array([e[a:b].mean(axis=0) for a, b in zip(lo, hi, strict=True)])
    std = np.array([e[a:b].std(axis=0) for a, b in zip(lo, hi, strict=True)])
    return mean, std


# --------------------------------------------------------------------------- placement

def test_closed_window_holds_round_dt_rate_plus_one_samples():
    starts, L = window_starts(310_001, 1000.0, WindowSpec(310.0))
    assert L == 310_001 and starts.tolist() == [0]
    starts, L = window_starts(310_001, 1000.0, WindowSpec(10.0))
    assert L == 10_001 and starts.shape == (31,)           # 310 s tiled by 10 s
    assert starts[-1] + L == 310_001                      # the last ends on the last sample
    assert np.all(np.diff(starts) == L - 1)               # adjacent windows share one sample


def test_sliding_steps_and_default_one_sample():
    starts, L = window_starts(1001, 100.0, WindowSpec(2.0, "sliding", 0.5))
    assert L == 201 and np.all(np.diff(starts) == 50) and starts[-1] + L <= 1001
    starts, _ = window_starts(1001, 100.0, WindowSpec(2.0, "sliding"))
    assert starts.tolist() == list(range(1001 - 201 + 1))   # every contained window


@pytest.mark.parametrize("spec, n, match", [
    (WindowSpec(311.0), 310_001, "longer than the data"),
    (WindowSpec(0.0004), 1000, "shorter than one sample"),
])
def test_windows_that_do_not_fit_are_clear_errors(spec, n, match):
    with pytest.raises(WindowError, match=match) as info:
        window_starts(n, 1000.0, spec)
    assert isinstance(info.value, ValueError) and isinstance(info.value, FgsVerifyError)
    assert info.value.exit_code == 2


@pytest.mark.parametrize("kwargs", [dict(window_s=-1.0), dict(window_s=float("nan")),
                                    dict(window_s=1.0, step_s=0.1),
                                    dict(window_s=1.0, placement="sliding", step_s=0.0),
                                    dict(window_s=1.0, placement="random")])
def test_bad_window_specs(kwargs):
    with pytest.raises(WindowError):
        WindowSpec(**kwargs)


def test_sliding_with_step_dt_equals_disjoint_and_contains_it():
    rng = np.random.default_rng(3)
    e = np.cumsum(rng.normal(size=(5001, 2)), axis=0)
    rate = 50.0
    dis = window_moments(e, rate, WindowSpec(4.0))
    L = 201
    slide_dt = window_moments(e, rate, WindowSpec(4.0, "sliding", 4.0))   # step = L - 1
    np.testing.assert_allclose(slide_dt.std, dis.std, rtol=1e-12)
    every = window_moments(e, rate, WindowSpec(4.0, "sliding"))
    np.testing.assert_allclose(every.std[::L - 1][:dis.windows.count], dis.std, rtol=1e-9)
    np.testing.assert_allclose(every.mean[::L - 1][:dis.windows.count], dis.mean,
                               rtol=1e-9, atol=1e-9)
    assert every.std.max() >= dis.std.max()           # the worst of all windows bounds these


# --------------------------------------------------------------------------- closed forms

def test_sinusoid_whole_periods_rpe_mpe_ape():
    A, f0, rate, dt = 0.02, 0.5, 100.0, 10.0          # 5 periods per window
    t = np.arange(int(60 * rate) + 1) / rate
    e = np.column_stack([A * np.sin(2 * np.pi * f0 * t), A * np.cos(2 * np.pi * f0 * t)])
    spec = WindowSpec(dt)
    L = int(dt * rate) + 1
    rpe = index_values("RPE", e, rate, spec)
    # one closing sample beyond whole periods: exact value is within 1/L of A/sqrt(2)
    np.testing.assert_allclose(rpe["x"], A / np.sqrt(2), rtol=1.0 / L)
    np.testing.assert_allclose(rpe["radial"], A, rtol=1.0 / L)
    mpe = index_values("MPE", e, rate, spec)
    assert np.all(mpe["radial"] <= A / L + 1e-15)
    ape = index_values("APE", e, rate, spec)
    assert ape["x"].shape == (t.size,)
    assert ape["x"].max() == pytest.approx(A, rel=1e-12)
    np.testing.assert_allclose(ape["radial"], A, rtol=1e-12)    # |(sin, cos)| = A


def test_white_noise_rpe_tends_to_sigma():
    sigma, rate = 0.005, 1000.0
    e = np.random.default_rng(7).normal(0.0, sigma, size=(400_001, 2))
    rpe = index_values("RPE", e, rate, WindowSpec(1.0), axes=("x", "y"))
    L = 1001
    for ax in ("x", "y"):    # E[population variance] = sigma^2 (L-1)/L; 400 windows
        assert np.mean(rpe[ax] ** 2) == pytest.approx(sigma ** 2 * (L - 1) / L, rel=0.02)


def test_ramp_mpe_pde_rpe_closed_forms():
    a, rate, dt = 0.003, 20.0, 5.0                    # slope arcsec/s
    t = np.arange(int(100 * rate) + 1) / rate
    e = np.column_stack([a * t, -2 * a * t])
    spec = WindowSpec(dt, "sliding", 1.0)
    iv = evaluate_index("MPE", e, rate, spec)
    np.testing.assert_allclose(iv.values["x"], a * (iv.start_s + dt / 2), rtol=1e-12)
    np.testing.assert_allclose(iv.values["y"], 2 * a * (iv.start_s + dt / 2), rtol=1e-12)
    L = int(dt * rate) + 1
    rpe = index_values("RPE", e, rate, spec)
    np.testing.assert_allclose(rpe["x"], a / rate * np.sqrt((L ** 2 - 1) / 12), rtol=1e-9)
    for sep in (dt, 12.5):
        pde = index_values("PDE", e, rate, spec, separation_s=sep)
        np.testing.assert_allclose(pde["x"], a * sep, rtol=1e-9)
        np.testing.assert_allclose(pde["radial"], np.sqrt(5) * a * sep, rtol=1e-9)
        np.testing.assert_allclose(pde["both-max"], 2 * a * sep, rtol=1e-9)


def test_pde_pairs_lie_inside_the_data():
    first, second = window_pairs(1001, 10.0, WindowSpec(20.0), 30.0)
    assert np.all(second.lo - first.lo == 300) and second.hi[-1] <= 1001
    with pytest.raises(WindowError, match="separation"):
        window_pairs(1001, 10.0, WindowSpec(60.0), 50.0)


def test_axes_radial_and_both_max_from_x_y():
    rng = np.random.default_rng(1)
    e = rng.normal(size=(3001, 2)) * [1.0, 3.0]
    v = index_values("RPE", e, 10.0, WindowSpec(20.0, "sliding", 3.0))
    np.testing.assert_allclose(v["radial"], np.hypot(v["x"], v["y"]))
    np.testing.assert_allclose(v["both-max"], np.maximum(v["x"], v["y"]))


def test_summarize_matches_numpy_order_statistics():
    v = np.random.default_rng(2).exponential(size=1000)
    s = summarize(v)
    assert s["n_windows"] == 1000 and s["max"] == v.max() and s["mean"] == pytest.approx(v.mean())
    assert s["p95"] == pytest.approx(np.quantile(v, 0.95))
    assert s["p50"] <= s["p95"] <= s["p99"] <= s["max"]


# --------------------------------------------------------------------------- exactness

@settings(max_examples=60, deadline=None)
@given(n=st.integers(20, 3000), frac=st.floats(0.001, 1.0), step=st.integers(1, 400),
       sliding=st.booleans(), seed=st.integers(0, 2 ** 32 - 1),
       offset=st.floats(-1e3, 1e3), drift=st.floats(0.0, 10.0),
       noise=st.floats(1e-3, 1.0))
def test_moments_equal_direct_numpy(n, frac, step, sliding, seed, offset, drift, noise):
    rng = np.random.default_rng(seed)
    t = np.arange(n)
    e = (offset + drift * np.column_stack([np.sin(t / 97.0), t / n])
         + noise * rng.normal(size=(n, 2)))
    rate = 10.0
    window_s = max(1, int(frac * (n - 1))) / rate
    spec = WindowSpec(window_s, "sliding", step / rate) if sliding else WindowSpec(window_s)
    w = make_windows(n, rate, spec)
    ref_mean, ref_std = _direct(e, w.lo, w.hi)
    scale = noise + drift
    d2 = float(np.max((e - e.mean(axis=0)) ** 2))
    L = int(np.min(w.hi - w.lo))
    out = {}
    for kernel in (_kernels.window_stats_direct, _kernels.window_stats_sweep):
        mean = np.empty((w.count, 2))
        std = np.empty((w.count, 2))
        kernel(e, w.lo, w.hi, mean, std)
        np.testing.assert_allclose(mean, ref_mean, rtol=1e-12, atol=1e-12 * scale)
        out[kernel] = std
    # two-pass sums: exact to rounding
    np.testing.assert_allclose(out[_kernels.window_stats_direct], ref_std, rtol=1e-9,
                               atol=1e-12 * scale)
    # prefix sums: variance to within a few roundings of a block's running sum of d**2
    np.testing.assert_allclose(out[_kernels.window_stats_sweep] ** 2, ref_std ** 2,
                               rtol=1e-9, atol=50 * _kernels.BLOCK * 2.2e-16 * d2 / L)
    got = moments_of(e, w)                 # the production choice: as exact as direct
    np.testing.assert_allclose(got.std, ref_std, rtol=1e-7, atol=1e-10 * scale)
    alt = moments_numpy(e, w)       # the plain-cumsum reference path of the benchmark
    np.testing.assert_allclose(alt.mean, ref_mean, rtol=1e-9, atol=1e-9 * (scale + abs(offset)))


# --------------------------------------------------------------------------- irregular times

def test_timed_windows_on_irregular_samples_match_brute_force():
    rng = np.random.default_rng(11)
    t = 3.0 + np.cumsum(rng.uniform(0.05, 0.1, size=1200))      # 10-20 Hz frames
    e = np.column_stack([np.sin(t), np.cos(3 * t)]) + 0.1 * rng.normal(size=(t.size, 2))
    for spec in (WindowSpec(5.0), WindowSpec(5.0, "sliding", 0.7), WindowSpec(5.0, "sliding")):
        w = timed_windows(t, spec)
        mom = window_moments(e, None, spec, t_s=t)
        assert w.count > 0 and w.start_s[-1] + 5.0 <= t[-1] + 1e-9
        for j in range(0, w.count, max(1, w.count // 40)):
            s = w.start_s[j]
            m = (t >= s) & (t <= s + 5.0)
            np.testing.assert_allclose(mom.std[j], e[m].std(axis=0), rtol=1e-9)
            np.testing.assert_allclose(mom.mean[j], e[m].mean(axis=0), rtol=1e-9, atol=1e-12)
    assert np.allclose(np.diff(timed_windows(t, WindowSpec(5.0)).start_s), 5.0)


def test_uniform_times_give_the_uniform_result():
    rate = 25.0
    t = np.arange(2501) / rate
    e = np.random.default_rng(5).normal(size=(t.size, 2))
    spec = WindowSpec(8.0, "sliding", 2.0)
    a = window_moments(e, rate, spec)
    b = window_moments(e, None, spec, t_s=t)
    np.testing.assert_array_equal(a.windows.lo, b.windows.lo)
    np.testing.assert_array_equal(a.windows.hi, b.windows.hi)
    np.testing.assert_allclose(a.std, b.std, rtol=1e-12)


def test_gaps_drop_windows_with_fewer_than_two_samples():
    t = np.concatenate([np.arange(0, 10, 0.1), np.arange(30, 40, 0.1)])
    w = timed_windows(t, WindowSpec(2.0))
    assert w.dropped > 0 and np.all(w.hi - w.lo >= 2)
    assert isinstance(w, WindowSet)


@pytest.mark.parametrize("index", ["APE", "MPE", "RPE", "PDE"])
@pytest.mark.parametrize("spec", [WindowSpec(20.0), WindowSpec(20.0, "sliding", 0.1),
                                  WindowSpec(60.0)])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_one_non_finite_sample_is_an_error(index, spec, bad):
    e = np.random.default_rng(0).normal(size=(1001, 2))
    e[437, 1] = bad
    with pytest.raises(ValueError, match="NaN or infinite"):
        index_values(index, e, 10.0, spec, separation_s=30.0)


def test_bad_series_are_clear_errors():
    with pytest.raises(ValueError, match=r"\(n, 2\)"):
        window_moments(np.zeros((10, 3)), 1.0, WindowSpec(2.0))
    with pytest.raises(ValueError, match="NaN"):
        window_moments(np.full((10, 2), np.nan), 1.0, WindowSpec(2.0))
    with pytest.raises(WindowError, match="strictly increasing"):
        timed_windows(np.array([0.0, 1.0, 1.0, 2.0]), WindowSpec(1.0))
    with pytest.raises(ValueError, match="unknown pointing index"):
        index_values("XYZ", np.zeros((10, 2)), 1.0, WindowSpec(2.0))
