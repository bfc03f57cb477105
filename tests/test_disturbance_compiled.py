"""The compiled input generators against the library code they replace, bit for bit.

The jitter spline is scipy's not-a-knot ``CubicSpline``, the filters are ``lfilter``, the
gyro interpolation is ``np.interp``: each compiled loop must give the same numbers (bits, on
this platform) from the same generator state, and leave the generator where the library
call would. The gyro reference is the numpy formulation the compiled loop replaced.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.signal
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline

from fgs_verify.disturbance.processes import (
    add_filtered_noise,
    butterworth_lowpass,
    draw_stationary,
    first_order_lowpass,
    make_stationary,
    resonator,
)
from fgs_verify.disturbance.projection import projection_matrix
from fgs_verify.disturbance.spline import Spline, fit_not_a_knot
from fgs_verify.seeds import random_streams
from fgs_verify.sensors import gyro_times_s, simulate_gyro
from fgs_verify.sim.inputs import gyro_true_rate
from fgs_verify.spec import load_model

ROOT = Path(__file__).resolve().parents[1]

FILTERS = [resonator(0.3, 3.0, 50.0), resonator(4.0, 20.0, 100.0),
           first_order_lowpass(0.01, 50.0), butterworth_lowpass(2.0, 50.0)]


@settings(max_examples=40, deadline=None)
@given(n=st.integers(4, 2500), channels=st.integers(1, 3),
       base_hz=st.sampled_from([50.0, 33.0, 100.0, 7.5]), scale=st.floats(1e-3, 1e3),
       seed=st.integers(0, 2**32 - 1))
def test_spline_fit_is_scipys_not_a_knot_spline(n, channels, base_hz, scale, seed):
    y = np.cumsum(np.random.default_rng(seed).standard_normal((n, channels)), axis=0) * scale
    x = np.arange(n) / base_hz
    ref = CubicSpline(x, y, axis=0)
    coef, slope_end = fit_not_a_knot(x, y)
    np.testing.assert_array_equal(coef, ref.c.transpose(1, 0, 2))
    np.testing.assert_array_equal(slope_end, ref(x[-1], 1))


@pytest.mark.parametrize("n", [2, 3])
def test_spline_of_two_or_three_knots_is_scipys_special_case(n):
    y = np.array([[0.0, 1.0], [1.0, -1.0], [4.0, 0.5]])[:n]
    sp = Spline.fit(y, 10.0, 4)
    ref = CubicSpline(np.arange(n) / 10.0, y, axis=0)
    np.testing.assert_array_equal(sp.coef, ref.c.transpose(1, 0, 2))
    t = np.arange(4 * (n - 1) + 1) / 40.0
    np.testing.assert_allclose(sp.evaluate(t.size)[0], ref(t), rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("n_out", [1, 57, 4 * 60 + 1, 4 * 60 - 3])
@pytest.mark.parametrize("with_pre", [False, True])
def test_mapped_evaluation_equals_evaluating_the_mapped_spline(n_out, with_pre):
    """evaluate_mapped (one compiled pass) = mapped(pre).mapped(M).evaluate, bit for bit,
    in both output layouts, and equals scipy's spline of the mapped samples."""
    rng = np.random.default_rng(4)
    y = np.cumsum(rng.standard_normal((61, 3)), axis=0)
    sp = Spline.fit(y, 5.0, 4)
    proj = projection_matrix(37.0)
    pre = np.diag([0.7, 1.3, 0.7]) if with_pre else None
    ref_sp = sp.mapped(pre) if with_pre else sp
    for mat in (proj[:2], proj[2:]):
        ref = ref_sp.mapped(mat).evaluate(n_out)[0]
        np.testing.assert_array_equal(sp.evaluate_mapped(n_out, mat, pre), ref)
        np.testing.assert_array_equal(sp.evaluate_mapped(n_out, mat, pre, by_channel=True),
                                      ref.T)
    t = np.arange(n_out) / 20.0
    lin = y @ (pre if with_pre else np.eye(3)).T @ proj[:2].T
    oracle = CubicSpline(np.arange(61) / 5.0, lin, axis=0)(t)
    np.testing.assert_allclose(sp.evaluate_mapped(n_out, proj[:2], pre), oracle,
                               rtol=1e-9, atol=1e-9 * np.abs(lin).max())


@pytest.mark.parametrize("filt", FILTERS, ids=["res_slow", "res_fast", "ar1", "butter"])
def test_filtered_noise_is_lfilter_of_the_same_draws(filt):
    a, b = np.random.default_rng(11), np.random.default_rng(11)
    z0 = a.standard_normal((3, filt.order)) @ filt.sqrt_P.T
    y_ref, _ = scipy.signal.lfilter(filt.b, filt.a, a.standard_normal((3, 5000)), axis=-1,
                                    zi=z0)
    y = draw_stationary(filt, 5000, 3, b)
    np.testing.assert_array_equal(y, y_ref)
    assert a.random() == b.random()  # the generator is left where lfilter's draw left it
    # the accumulating form adds weight x the same realisations
    c = np.random.default_rng(11)
    z0c = c.standard_normal((3, filt.order)) @ filt.sqrt_P.T
    acc = np.full((5000, 3), 0.25)
    w = np.array([0.5, -2.0, 3.0])
    add_filtered_noise(c, filt.b, filt.a, z0c, w, acc)
    np.testing.assert_array_equal(acc, 0.25 + y_ref.T * w)


def _gyro_reference(spec, t, w, rng):
    """The numpy formulation of the gyro model (before it was compiled)."""
    dt = float((t[-1] - t[0]) / (t.shape[0] - 1))
    k = t.shape[0]
    white = rng.standard_normal((k, 2)) * (spec.arw_arcsec_per_sqrt_s / math.sqrt(dt))
    e_gm = rng.standard_normal((k, 2))
    e_rw = rng.standard_normal((k, 2))
    sigma_b = spec.bias_instability_arcsec_per_s
    phi = math.exp(-dt / spec.bias_correlation_time_s)
    drive = e_gm * (sigma_b * math.sqrt(1.0 - phi * phi))
    drive[0] = e_gm[0] * sigma_b
    gm = scipy.signal.lfilter([1.0], [1.0, -phi], drive, axis=0)
    rw = np.cumsum(e_rw * (spec.rate_random_walk_arcsec_per_s_per_sqrt_s * math.sqrt(dt)),
                   axis=0)
    rw -= rw[0]
    bias = np.asarray(spec.initial_bias_arcsec_per_s)[None, :] + gm + rw
    return w + bias + white, bias


@pytest.mark.parametrize("model", ["superbit", "gigabit"])
def test_gyro_equals_the_numpy_formulation(model):
    spec = load_model(ROOT / "models" / f"{model}.yaml").spec.sensors.gyro
    t = gyro_times_s(spec, 40.0)
    w = np.column_stack([np.sin(2 * t), 0.3 * np.cos(5 * t)])
    g = simulate_gyro(spec, t_s=t, true_rate_arcsec_per_s=w, rng=random_streams(9)["gyro"])
    rng = random_streams(9)["gyro"]
    rate, bias = _gyro_reference(spec, t, w, rng)
    np.testing.assert_array_equal(g.rate_arcsec_per_s, rate)
    np.testing.assert_array_equal(g.bias_arcsec_per_s, bias)


@pytest.mark.parametrize("base_hz, gyro_hz, n", [(1000, 300.0, 20001), (1200, 300.0, 3601),
                                                 (200, 300.0, 801), (1000, 333.0, 5000)])
def test_gyro_true_rate_is_the_interpolated_difference(base_hz, gyro_hz, n):
    """np.interp of the tick series at the gyro times, differenced over the intervals."""
    d = np.cumsum(np.random.default_rng(2).standard_normal((n, 2)), axis=0)
    t_g = np.arange(round((n - 1) / base_hz * gyro_hz) + 1, dtype=float) / gyro_hz
    dt_g = np.diff(t_g, prepend=t_g[0])
    ticks = np.arange(n) / base_hz
    d_at = np.column_stack([np.interp(t_g, ticks, d[:, a]) for a in range(2)])
    ref = np.zeros_like(d_at)
    ref[1:] = np.diff(d_at, axis=0) / dt_g[1:, None]
    ref[0] = ref[1]
    out = np.empty_like(ref)
    gyro_true_rate(d, float(base_hz), t_g, dt_g, out)
    np.testing.assert_array_equal(out, ref)



def test_filter_designs_from_the_design_cache_are_scipys(tmp_path, monkeypatch):
    """Designed once (scipy.signal), then read back from the on-disk cache: same filters."""
    monkeypatch.setenv("FGS_VERIFY_CACHE_DIR", str(tmp_path))
    refs = [make_stationary(*scipy.signal.iirpeak(0.41, 3.5, fs=50.0)),
            make_stationary(*scipy.signal.butter(2, 2.5, fs=50.0))]
    for _ in range(2):   # a miss (designs and stores), then a hit (reads)
        for got, ref in zip((resonator(0.41, 3.5, 50.0), butterworth_lowpass(2.5, 50.0)), refs,
                            strict=True):
            for name in ("b", "a", "A", "B", "P", "sqrt_P"):
                np.testing.assert_array_equal(getattr(got, name), getattr(ref, name))
        assert len(list(tmp_path.glob("*.npz"))) == 2
