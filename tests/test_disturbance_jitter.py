"""Synthetic balloon jitter: determinism, projection closed form, calibration, spectra."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.signal
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import cumulative_trapezoid
from scipy.spatial.transform import Rotation

from fgs_verify.disturbance import generate_jitter, project_gondola
from fgs_verify.disturbance.jitter import expected_gains, n_samples
from fgs_verify.disturbance.processes import (
    draw_stationary,
    first_order_lowpass,
    make_stationary,
    resonator,
)
from fgs_verify.errors import SpecError
from fgs_verify.seeds import random_streams
from fgs_verify.spec import load_model
from fgs_verify.spec.model import ModelSpec
from fgs_verify.spec.validation import validate_document
from fgs_verify.spec.yaml_source import parse_yaml_text

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def dspec():
    return load_model(ROOT / "models" / "superbit.yaml").spec.disturbance


def _jit(spec, seed=1, duration_s=60.0, rate_hz=200.0, elevation_deg=None):
    return generate_jitter(spec, duration_s=duration_s, rate_hz=rate_hz,
                           elevation_deg=elevation_deg, rng=random_streams(seed)["jitter"])


def test_same_seed_bit_identical_and_seeds_differ(dspec):
    a, b, c = _jit(dspec, 7), _jit(dspec, 7), _jit(dspec, 8)
    for name in ("focal_plane_arcsec", "rate_arcsec_per_s", "field_rotation_arcsec",
                 "gondola_arcsec", "t_s"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert not np.allclose(a.focal_plane_arcsec, c.focal_plane_arcsec)


def test_time_base_and_shapes(dspec):
    j = _jit(dspec, duration_s=10.0, rate_hz=1000.0)
    n = 10001
    assert j.t_s.shape == (n,) and j.focal_plane_arcsec.shape == (n, 2)
    assert j.rate_arcsec_per_s.shape == (n, 2) and j.gondola_arcsec.shape == (n, 3)
    assert j.field_rotation_arcsec.shape == (n,)
    assert np.array_equal(j.t_s, np.arange(n) / 1000.0)
    assert j.elevation_deg == dspec.default_elevation_deg
    assert not j.focal_plane_arcsec.flags.writeable


def test_rate_is_the_time_derivative(dspec):
    j = _jit(dspec, duration_s=120.0, rate_hz=1000.0)
    integ = cumulative_trapezoid(j.rate_arcsec_per_s, j.t_s, axis=0, initial=0.0)
    err = integ + j.focal_plane_arcsec[0] - j.focal_plane_arcsec
    assert np.max(np.abs(err)) < 1e-3 * np.std(j.focal_plane_arcsec)
    grad = np.gradient(j.focal_plane_arcsec, j.t_s, axis=0)
    rms_rate = np.std(j.rate_arcsec_per_s, axis=0)
    assert np.all(np.std(grad - j.rate_arcsec_per_s, axis=0) < 0.02 * rms_rate)


def _reference_projection(yaw, pitch, roll, elevation_deg):
    """delta_b from an (almost exact) finite rotation of the boresight, via scipy Rotation."""
    e = math.radians(elevation_deg)
    b = np.array([math.cos(e), 0.0, math.sin(e)])
    e_xel = np.array([0.0, 1.0, 0.0])                  # horizontal, left
    e_el = np.array([-math.sin(e), 0.0, math.cos(e)])  # up along the elevation arc
    rad = math.pi / 180 / 3600
    rotvec = np.array([roll, pitch, yaw]) * rad          # roll about x, pitch about y, yaw z
    rot = Rotation.from_rotvec(rotvec)
    db = rot.apply(b) - b
    xel, el = db @ e_xel / rad, db @ e_el / rad
    field_rot = float(rotvec @ b) / rad                  # rotation component about b
    return xel, el, field_rot


@pytest.mark.parametrize("elevation_deg", [20.0, 40.0, 60.0, 5.0, 85.0])
def test_projection_matches_rotation_of_the_boresight(elevation_deg):
    rng = np.random.default_rng(3)
    g = rng.normal(0.0, 1.0, (6, 3))  # arcsec: small angles
    fp, rot = project_gondola(g, elevation_deg, "x_el_y_xel")
    for k in range(g.shape[0]):
        xel, el, frot = _reference_projection(*g[k], elevation_deg)
        assert fp[k, 0] == pytest.approx(el, abs=1e-4)  # 2nd-order terms ~1e-5 arcsec
        assert fp[k, 1] == pytest.approx(xel, abs=1e-4)
        assert rot[k] == pytest.approx(frot, abs=1e-4)
    fp_swapped, _ = project_gondola(g, elevation_deg, "x_xel_y_el")
    assert np.allclose(fp_swapped, fp[:, ::-1])


def test_projection_closed_form_numbers():
    # domain-notes §7.3: at 20 deg yaw couples 0.94 into cross-elevation and 0.34 into rotation
    fp, rot = project_gondola(np.array([[1.0, 0.0, 0.0]]), 20.0)
    assert fp[0, 1] == pytest.approx(0.9397, abs=1e-4) and rot[0] == pytest.approx(0.3420, 1e-3)
    fp, rot = project_gondola(np.array([[1.0, 0.0, 0.0]]), 60.0)
    assert fp[0, 1] == pytest.approx(0.5, abs=1e-12) and rot[0] == pytest.approx(0.8660, 1e-4)
    fp, _ = project_gondola(np.array([[0.0, 2.0, 0.0]]), 33.0)
    assert fp[0, 0] == pytest.approx(-2.0)


@settings(max_examples=25, deadline=None)
@given(st.floats(0.0, 90.0))
def test_projection_preserves_norm_of_the_boresight_motion(elevation_deg):
    # |delta_b|^2 + rot^2 = |omega|^2 for any elevation (orthonormal basis b, e_xel, e_el)
    g = np.array([[0.3, -1.2, 0.7]])
    fp, rot = project_gondola(g, elevation_deg)
    assert float(fp[0] @ fp[0] + rot[0] ** 2) == pytest.approx(float(g[0] @ g[0]), rel=1e-12)


def test_elevation_changes_the_focal_plane_as_the_projection_says(dspec):
    j20 = _jit(dspec, 5, elevation_deg=20.0)
    j60 = _jit(dspec, 5, elevation_deg=60.0)
    assert np.array_equal(j20.gondola_arcsec, j60.gondola_arcsec)  # source independent of E
    assert np.array_equal(j20.focal_plane_arcsec[:, 0], j60.focal_plane_arcsec[:, 0])  # el=-pitch
    yaw, roll = j20.gondola_arcsec[:, 0], j20.gondola_arcsec[:, 2]
    for j, e in ((j20, 20.0), (j60, 60.0)):
        c, s = math.cos(math.radians(e)), math.sin(math.radians(e))
        assert np.allclose(j.focal_plane_arcsec[:, 1], yaw * c - roll * s, atol=1e-12)
        assert np.allclose(j.field_rotation_arcsec, yaw * s + roll * c, atol=1e-12)
    # yaw dominates the cross-elevation axis, so y is larger at 20 deg than at 60 deg
    assert np.std(j20.focal_plane_arcsec[:, 1]) > np.std(j60.focal_plane_arcsec[:, 1])


def test_exact_normalisation_hits_target_at_calibration_elevation(dspec):
    spec = dspec.model_copy(update={"rms_normalisation": "exact"})
    for seed in (1, 2):
        j = _jit(spec, seed, duration_s=300.0, rate_hz=1000.0)
        std = np.std(j.focal_plane_arcsec, axis=0)
        assert std[0] == pytest.approx(0.200, rel=1e-9)
        assert std[1] == pytest.approx(0.400, rel=1e-9)
    j = _jit(spec, 1, duration_s=300.0, rate_hz=1000.0, elevation_deg=60.0)
    assert np.std(j.focal_plane_arcsec[:, 0]) == pytest.approx(0.200, rel=1e-9)
    assert abs(np.std(j.focal_plane_arcsec[:, 1]) - 0.4) > 0.01  # physically different


def test_expected_normalisation_is_unbiased_over_seeds(dspec):
    # Monte Carlo over seeds: mean of the 300 s window variance equals target^2
    n_seeds = 100
    var = np.array([np.var(_jit(dspec, s, duration_s=300.0, rate_hz=25.0).focal_plane_arcsec,
                           axis=0) for s in range(n_seeds)])
    mean, sem = var.mean(axis=0), var.std(axis=0, ddof=1) / math.sqrt(n_seeds)
    target = np.array([0.2, 0.4]) ** 2
    assert np.all(np.abs(mean - target) < 3.5 * sem), (mean, target, sem)
    assert np.all(sem / target < 0.05)  # the test has power to see a 15 % error


def test_expected_gains_account_for_the_window(dspec):
    # with a strong drift, the window std is below the process std: gains must be larger
    strong = dspec.model_copy(update={"drift": dspec.drift.model_copy(
        update={"corner_hz": 0.0005})})
    g_short = expected_gains(strong.model_copy(update={"calibration_window_s": 30.0}), 25.0)
    g_long = expected_gains(strong.model_copy(update={"calibration_window_s": 3000.0}), 25.0)
    assert g_short[0] > g_long[0] and g_short[1] > g_long[1]


def test_window_variance_closed_form_against_direct_sum():
    for filt in (resonator(0.41, 20.0, 10.0), first_order_lowpass(0.05, 10.0),
                 make_stationary(*scipy.signal.butter(2, 2.0, fs=10.0))):
        n = 400
        r = np.array([filt.autocovariance(k) for k in range(n)])
        direct = r[0] - (n * r[0] + 2.0 * np.sum((n - np.arange(1, n)) * r[1:])) / n ** 2
        assert filt.expected_window_variance(n) == pytest.approx(direct, rel=1e-9)
        # r(k) against the impulse response autocorrelation (independent of the state space)
        h = scipy.signal.lfilter(filt.b, filt.a, np.r_[1.0, np.zeros(20000)])
        assert r[0] == pytest.approx(1.0, rel=1e-9)
        assert r[5] == pytest.approx(float(h[:-5] @ h[5:]), abs=1e-9)


def test_stationary_draw_has_unit_variance_from_the_first_sample():
    filt = resonator(0.4108, 30.0, 50.0)
    y = draw_stationary(filt, 200, 4000, np.random.default_rng(0))
    v0, v_end = np.var(y[:, 0]), np.var(y[:, -1])
    assert v0 == pytest.approx(1.0, abs=0.07) and v_end == pytest.approx(1.0, abs=0.07)


def test_pendulation_peak_in_welch_spectrum(dspec):
    j = _jit(dspec, 11, duration_s=4000.0, rate_hz=25.0)
    f, p = scipy.signal.welch(j.focal_plane_arcsec[:, 1], fs=25.0, nperseg=25 * 400)
    band = (f > 0.35) & (f < 0.5)
    f_peak = f[band][np.argmax(p[band])]
    assert abs(f_peak - 0.4108) < 0.005
    # the side lines are visible in y but not in x (no pitch weight on them)
    _, px = scipy.signal.welch(j.focal_plane_arcsec[:, 0], fs=25.0, nperseg=25 * 400)
    i31 = np.argmin(np.abs(f - 0.31))
    assert p[i31] / p[np.argmin(np.abs(f - 0.25))] > 5.0
    assert px[i31] / px[np.argmin(np.abs(f - 0.25))] < 3.0


def test_n_samples_and_bad_arguments(dspec):
    assert n_samples(310.0, 1000.0) == 310001
    with pytest.raises(ValueError, match="duration_s"):
        _jit(dspec, duration_s=0.0)
    with pytest.raises(ValueError, match="elevation_deg"):
        _jit(dspec, elevation_deg=95.0)


def _model_text(old: str, new: str) -> str:
    text = (ROOT / "models" / "superbit.yaml").read_text()
    assert old in text
    return text.replace(old, new, 1)


def test_spec_without_pitch_weight_is_a_located_error():
    text = (ROOT / "models" / "superbit.yaml").read_text()
    for old in ("weight: {yaw: 1.0, pitch: 0.9, roll: 0.25}",
                "weight: {yaw: 0.25, pitch: 0.3, roll: 0.1}",
                "weight: {yaw: 0.08, pitch: 0.1, roll: 0.05}"):
        text = text.replace(old, "weight: {yaw: 0.2}")
    with pytest.raises(SpecError) as exc:
        validate_document(parse_yaml_text(text, "m.yaml"), ModelSpec)
    msg = str(exc.value)
    assert "m.yaml:" in msg and "pitch weight" in msg


def test_spec_rejects_bad_values_with_location():
    text = _model_text("rms_normalisation: exact", "rms_normalisation: sometimes")
    with pytest.raises(SpecError) as exc:
        validate_document(parse_yaml_text(text, "m.yaml"), ModelSpec)
    issue = exc.value.issues[0]
    line = text.splitlines()[issue.line - 1]
    assert "rms_normalisation" in line and "rms_normalisation" in issue.message
    text = _model_text("default_elevation_deg: 40.0", "default_elevation_deg: 95.0")
    with pytest.raises(SpecError, match="default_elevation_deg"):
        validate_document(parse_yaml_text(text, "m.yaml"), ModelSpec)


def test_both_shipped_models_load_their_sections():
    for name in ("superbit", "gigabit"):
        spec = load_model(ROOT / "models" / f"{name}.yaml").spec
        assert spec.disturbance.target_rms_arcsec.y == 0.4
        assert spec.sensors.fsc.mean_rate_hz == 12.0 and spec.sensors.gyro.rate_hz == 300.0


@pytest.mark.parametrize("quality_factor", [5.0, 20.0])
def test_resonator_line_shape_matches_the_driven_resonator_closed_form(quality_factor):
    # continuous band-pass resonator driven by white noise (f0 << fs, so warping is small):
    # one-sided PSD S(f) = a / (1 + Q^2 (f/f0 - f0/f)^2), unit variance <=> a = 2 Q / (pi f0)
    from scipy.optimize import curve_fit

    fs, f0 = 10.0, 1.0
    y = draw_stationary(resonator(f0, quality_factor, fs), 100_000, 4,
                        np.random.default_rng(5))
    f, p = scipy.signal.welch(y, fs=fs, nperseg=4000, axis=-1)
    p = p.mean(axis=0)
    band = (f > f0 * (1 - 4 / quality_factor)) & (f < f0 * (1 + 4 / quality_factor))

    def lorentz(f, a, fc, q):
        return a / (1.0 + q**2 * (f / fc - fc / f) ** 2)

    (a, fc, q), _ = curve_fit(lorentz, f[band], p[band], p0=[p.max(), 0.95, 2.0])
    assert fc == pytest.approx(f0, abs=0.005)
    assert q == pytest.approx(quality_factor, rel=0.08)  # -3 dB width f0/Q
    assert a == pytest.approx(2 * quality_factor / (math.pi * f0), rel=0.10)
