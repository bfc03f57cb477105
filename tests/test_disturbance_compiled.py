"""The compiled input generators against the library code they replace, bit for bit.

The jitter spline is scipy's not-a-knot ``CubicSpline``, the filters are ``lfilter``, the
gyro interpolation is ``np.interp``, the standard deviations of the exact normalisation and
of the field rotation are ``np.std`` of the evaluated series (numpy's pairwise summation):
each compiled loop must give the same numbers (bits, on this platform) from the same
generator state, and leave the generator where the library call would. The gyro reference
is the numpy formulation the compiled loop replaced.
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
from fgs_verify.disturbance.jitter import generate_jitter
from fgs_verify.disturbance.projection import projection_matrix
from fgs_verify.disturbance.spline import (
    Spline,
    fit_not_a_knot,
    interpolate_points,
    mapped_moments,
)
from fgs_verify.seeds import random_streams
from fgs_verify.sensors import gyro_times_s, simulate_gyro
from fgs_verify.sensors.gyro import GyroNoise
from fgs_verify.sim.inputs import frame_ticks, gyro_true_rate, interpolation_grid, to_ticks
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


# --- numpy's pairwise summation, np.std of the spline's series ----------------------------

def _sizes(rng, count):
    return np.unique(np.round(10 ** rng.uniform(0, 5, count)).astype(int))


def test_moments_are_numpys_pairwise_sums_of_arbitrary_arrays():
    """The compiled pairwise traversal and blocks against np.sum, np.mean, the sum of the
    squared deviations and np.std of the same numbers: ~2000 arrays of 1 .. 100 000
    elements (widely spread magnitudes, so the order of the additions shows), whole and
    from an offset. The spline holding them: one sample per interval, at offset 0, where
    Horner's rule returns the constant term (the third channel, picked by the row)."""
    rng = np.random.default_rng(20240611)
    row = np.array([[0.0, 0.0, 1.0]])
    out = np.empty((3, 1))
    for n in _sizes(rng, 4000):
        x = rng.standard_normal(n) * 10.0 ** rng.uniform(-8, 8, n) + rng.uniform(-5, 5)
        coef = np.zeros((n, 4, 3))
        coef[:, 3, 2] = x
        for start in {0, int(rng.integers(0, n))}:
            mapped_moments(coef, np.zeros((0, 3)), row, np.zeros(1), np.zeros(1), n, start,
                           out)
            v = x[start:]
            assert out[0, 0] == np.sum(v), (n, start)
            mean = out[0, 0] / v.shape[0]
            assert mean == np.mean(v), (n, start)
            assert out[1, 0] == np.sum((v - mean) ** 2), (n, start)
            assert out[2, 0] == np.std(v), (n, start)


@settings(max_examples=60, deadline=None)
@given(n_base=st.integers(4, 400), m=st.integers(1, 25), seed=st.integers(0, 2**32 - 1),
       elevation_deg=st.floats(0.0, 90.0), with_pre=st.booleans(), data=st.data())
def test_window_std_is_np_std_of_the_evaluated_series(n_base, m, seed, elevation_deg,
                                                      with_pre, data):
    """Spline.window_std (no series in memory) = np.std of evaluate_mapped's rows, per row
    and over a (2, n) array along axis 1, from any start; with the final knot's sample
    (n = (n_base - 1) m + 1) or short of it."""
    rng = np.random.default_rng(seed)
    y = np.cumsum(rng.standard_normal((n_base, 3)), axis=0) * 10.0 ** rng.uniform(-2, 2)
    sp = Spline.fit(y, 50.0, m)
    n = data.draw(st.integers(1, (n_base - 1) * m + 1))
    start = data.draw(st.integers(0, n - 1))
    mat = projection_matrix(elevation_deg)
    pre = np.diag(rng.uniform(0.5, 2.0, 3)) if with_pre else None
    values = sp.evaluate_mapped(n, mat, pre, by_channel=True)
    assert sp.window_std(n, mat, pre, start=start) == tuple(np.std(values[:, start:], axis=1))
    for r in range(3):   # a one-row matrix against its own evaluation: the mapped values of
        # one row may differ from that row of the three-row evaluation in the last bit (the
        # matrix product's summation order depends on its shape), which window_std need not hide
        one = sp.evaluate_mapped(n, mat[r:r + 1], pre, by_channel=True)
        assert sp.window_std(n, mat[r:r + 1], pre, start=start) == (np.std(one[0, start:]),)
        np.testing.assert_allclose(one[0], values[r], rtol=1e-14, atol=1e-15 * np.abs(
            values[r]).max())


@pytest.mark.parametrize("model", ["superbit", "gigabit"])
def test_rotation_std_and_exact_gains_are_np_std_of_the_series(model):
    """A shipped run's length (310 s at 1 kHz, spline every 20 samples): the field rotation's
    std from the spline = np.std of the evaluated rotation; the exact normalisation's gains
    = the targets over np.std of the calibration series."""
    spec = load_model(ROOT / "models" / f"{model}.yaml").spec.disturbance
    j = generate_jitter(spec, duration_s=310.0, rate_hz=1000.0, elevation_deg=None,
                        rng=random_streams(3)["jitter"])
    for start in (0, 10_000, 12_345):
        assert j.field_rotation_std_arcsec(start) == np.std(j.field_rotation_arcsec[start:])
    if spec.rms_normalisation == "exact":
        cal = projection_matrix(spec.calibration_elevation, "x_el_y_xel")[:2]
        s_el, s_xel = np.std(j._fit.evaluate_mapped(j.focal_plane_arcsec.shape[0], cal,
                                                    by_channel=True), axis=1)
        # x is the elevation axis (focal_plane_axes: x_el_y_xel)
        assert j.gains == (spec.target_rms_arcsec.x / s_el, spec.target_rms_arcsec.y / s_xel)


@pytest.mark.parametrize("base_hz, gyro_hz, n", [(1000, 300.0, 20001), (1200, 300.0, 3601),
                                                 (200, 300.0, 801), (1000, 333.0, 5000)])
@pytest.mark.parametrize("with_pre", [False, True])
def test_plane_evaluation_with_points_is_mapped_evaluation_and_np_interp(base_hz, gyro_hz, n,
                                                                         with_pre):
    """Spline.evaluate_plane = evaluate_mapped (2 rows), and its points = np.interp of those
    samples at the gyro times (on ticks, between them, at and after the last)."""
    rng = np.random.default_rng(5)
    m = 20
    y = np.cumsum(rng.standard_normal((-(-(n - 1) // m) + 1, 3)), axis=0)
    sp = Spline.fit(y, base_hz / m, m)
    mat = projection_matrix(33.0)[:2]
    pre = np.diag([0.7, 1.3, 0.7]) if with_pre else None
    t_g = np.arange(round((n - 1) / base_hz * gyro_hz) + 2, dtype=float) / gyro_hz
    values, at = sp.evaluate_plane(n, mat, pre, interpolation_grid(n, float(base_hz), t_g))
    ref = sp.evaluate_mapped(n, mat, pre)
    np.testing.assert_array_equal(values, ref)
    ticks = np.arange(n) / base_hz
    np.testing.assert_array_equal(
        at, np.column_stack([np.interp(t_g, ticks, ref[:, a]) for a in range(2)]))
    alone, none = sp.evaluate_plane(n, mat, pre)
    np.testing.assert_array_equal(alone, ref)
    assert none is None


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 3000),
       rate_hz=st.sampled_from([200.0, 333.0, 1000.0, 1200.0, 1e4]),
       on_ticks=st.booleans())
def test_interpolation_grid_weighs_as_np_interp(seed, n, rate_hz, on_ticks):
    """interpolation_grid + interpolate_points = np.interp of the tick series, for times
    before the first tick, between and on ticks, at and after the last."""
    rng = np.random.default_rng(seed)
    ticks = np.arange(n) / rate_hz
    t = np.sort(rng.uniform(-2.0 / rate_hz, (n + 2) / rate_hz, 300))
    if on_ticks:
        t[::3] = ticks[rng.integers(0, n, t[::3].shape[0])]
        t.sort()
    d = np.cumsum(rng.standard_normal((n, 2)), axis=0)
    at = np.empty((t.shape[0], 2))
    interpolate_points(d, *interpolation_grid(n, rate_hz, t), at, 0, n)
    np.testing.assert_array_equal(
        at, np.column_stack([np.interp(t, ticks, d[:, a]) for a in range(2)]))


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a).view(np.int64)


def test_diagonal_pre_map_keeps_the_general_maps_bits_and_zero_signs():
    """The diagonal shortcut of evaluate_plane / window_std = the general 3 x 3 map, bit
    for bit including the sign of zeros: a channel of zeros, negative values, values whose
    products underflow to 0, a gain of -1, and off-diagonal -0."""
    rng = np.random.default_rng(9)
    y = np.cumsum(rng.standard_normal((41, 3)), axis=0)
    y[:, 1] = 0.0
    y[::3, 2] = -1e-320
    sp = Spline.fit(y, 5.0, 4)
    n = 161
    mat = projection_matrix(35.0)
    for gains in ([0.7, 1.3, 0.7], [1e-10, -1.0, 2.0]):
        pre = np.diag(gains)
        pre[0, 1] = -0.0
        full = np.array(pre)
        full[2, 0] = 1e-300                 # not diagonal: the general map
        full_ref = sp.mapped(full).mapped(mat[:2]).evaluate(n)[0]
        np.testing.assert_array_equal(sp.evaluate_plane(n, mat[:2], full)[0], full_ref)
        ref = sp.mapped(pre).mapped(mat[:2]).evaluate(n)[0]
        np.testing.assert_array_equal(_bits(sp.evaluate_plane(n, mat[:2], pre)[0]), _bits(ref))
        rows = np.ascontiguousarray(sp.mapped(pre).mapped(mat).evaluate(n)[0].T)
        assert sp.window_std(n, mat, pre, start=3) == tuple(np.std(rows[:, 3:], axis=1))


def _angles_and_true_rates(spec):
    """40 s of gyro times t (K,), intervals dt (K,), smooth angles (K, 2) arcsec, their
    interval rates (np.diff / dt, row 0 = row 1) and the spec's GyroNoise."""
    t = gyro_times_s(spec, 40.0)
    dt = np.diff(t, prepend=t[0])
    angle = np.column_stack([np.sin(2 * t), 0.3 * np.cos(5 * t)]) * 0.4
    true = np.zeros_like(angle)
    true[1:] = np.diff(angle, axis=0) / dt[1:, None]
    true[0] = true[1]
    return t, dt, angle, true, GyroNoise.of(spec, float((t[-1] - t[0]) / (t.shape[0] - 1)))


@pytest.mark.parametrize("model", ["superbit", "gigabit"])
def test_gyro_from_angles_is_the_interval_rate_then_the_numpy_errors(model):
    """apply_to_angles: the true rate is np.diff(angle) / dt (row 0 = row 1), then the
    errors of the numpy formulation, from the same draws."""
    spec = load_model(ROOT / "models" / f"{model}.yaml").spec.sensors.gyro
    t, dt, angle, true, noise = _angles_and_true_rates(spec)
    rate, bias = np.empty_like(angle), np.empty_like(angle)
    g = random_streams(4)["gyro"]
    noise.apply_to_angles(g, angle, dt, rate, bias)
    ref_g = random_streams(4)["gyro"]
    ref_rate, ref_bias = _gyro_reference(spec, t, true, ref_g)
    np.testing.assert_array_equal(rate, ref_rate)
    np.testing.assert_array_equal(bias, ref_bias)
    assert g.random() == ref_g.random()


@pytest.mark.parametrize("walk", [0.0, 0.02])
@pytest.mark.parametrize("bit_generator", [np.random.PCG64, np.random.MT19937])
def test_gyro_for_a_discarded_generator_skips_only_draws_that_cannot_matter(walk,
                                                                             bit_generator):
    """last_use=True: the numpy formulation's rates and bias, bit for bit; with no rate
    random walk its 2 K normals are not drawn (the generator is left after the white and
    Gauss-Markov draws), with one every draw is made."""
    spec = load_model(ROOT / "models" / "superbit.yaml").spec.sensors.gyro
    spec = spec.model_copy(update={"rate_random_walk_deg_per_h_per_sqrt_h": walk})
    t, dt, angle, true, noise = _angles_and_true_rates(spec)
    k = t.shape[0]
    rate, bias = np.empty_like(angle), np.empty_like(angle)
    g = np.random.Generator(bit_generator(5))
    noise.apply_to_angles(g, angle, dt, rate, bias, last_use=True)
    ref_rate, ref_bias = _gyro_reference(spec, t, true, np.random.Generator(bit_generator(5)))
    np.testing.assert_array_equal(rate, ref_rate)
    np.testing.assert_array_equal(bias, ref_bias)
    left = np.random.Generator(bit_generator(5))
    left.standard_normal((6 if walk else 4) * k)
    assert g.random() == left.random()


def test_compiled_draws_from_another_bit_generator_are_the_librarys():
    """A Generator that is not PCG64 is drawn by numpy up front: the same numbers."""
    filt = FILTERS[0]
    a, b = (np.random.Generator(np.random.MT19937(3)) for _ in range(2))
    y = draw_stationary(filt, 3000, 3, a)
    z0 = b.standard_normal((3, filt.order)) @ filt.sqrt_P.T
    y_ref, _ = scipy.signal.lfilter(filt.b, filt.a, b.standard_normal((3, 3000)), axis=-1,
                                    zi=z0)
    np.testing.assert_array_equal(y, y_ref)
    assert a.random() == b.random()
    spec = load_model(ROOT / "models" / "gigabit.yaml").spec.sensors.gyro
    t = gyro_times_s(spec, 20.0)
    w = np.column_stack([np.sin(t), np.cos(t)])
    g = simulate_gyro(spec, t_s=t, true_rate_arcsec_per_s=w,
                      rng=np.random.Generator(np.random.SFC64(8)))
    rate, bias = _gyro_reference(spec, t, w, np.random.Generator(np.random.SFC64(8)))
    np.testing.assert_array_equal(g.rate_arcsec_per_s, rate)
    np.testing.assert_array_equal(g.bias_arcsec_per_s, bias)


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), rate_hz=st.sampled_from([200, 1000, 1200, 4000]),
       exposure_s=st.floats(0.0, 0.05), latency_s=st.floats(0.0, 0.1))
def test_frame_ticks_are_the_numpy_rounding(seed, rate_hz, exposure_s, latency_s):
    """frame_ticks = to_ticks of the three times, end >= start + 1, delivery >= end, and
    the frames delivered before tick n (what a boolean mask keeps)."""
    rng = np.random.default_rng(seed)
    start_s = np.cumsum(rng.uniform(0.05, 0.1, 200))
    start_s[::7] = np.round(start_s[::7] * rate_hz) / rate_hz   # some exactly on a tick
    end_s = start_s + exposure_s
    deliv_s = end_s + latency_s
    n = int(rng.integers(1, int(deliv_s[-1] * rate_hz) + 3))
    start = to_ticks(start_s, rate_hz)
    end = np.maximum(to_ticks(end_s, rate_hz), start + 1)
    deliv = np.maximum(to_ticks(deliv_s, rate_hz), end)
    keep = deliv < n
    for got, ref in zip(frame_ticks(start_s, end_s, deliv_s, rate_hz, n),
                        (start[keep], end[keep], deliv[keep]), strict=True):
        np.testing.assert_array_equal(got, ref)
