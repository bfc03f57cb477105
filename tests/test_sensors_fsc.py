"""FSC model: frame schedule statistics, exposure averaging, quantisation, two cameras."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fgs_verify.errors import SpecError
from fgs_verify.seeds import random_streams
from fgs_verify.sensors import (
    draw_fsc_schedule,
    exposure_average,
    measure_fsc,
    quantize_arcsec,
)
from fgs_verify.spec import load_model
from fgs_verify.spec.model import ModelSpec
from fgs_verify.spec.validation import validate_document
from fgs_verify.spec.yaml_source import parse_yaml_text

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def fspec():
    return load_model(ROOT / "models" / "superbit.yaml").spec.sensors.fsc


def _sched(spec, seed=1, duration_s=840.0):
    s = random_streams(seed)
    return draw_fsc_schedule(spec, duration_s=duration_s, rng=s["fsc_schedule"],
                             noise_rng=s["fsc_noise"])


def test_schedule_timing_invariants(fspec):
    s = _sched(fspec)
    period = np.diff(s.exposure_start_s)
    assert np.all(period >= 1 / 20 - 1e-12) and np.all(period <= 1 / 10 + 1e-12)
    assert np.allclose(s.exposure_end_s - s.exposure_start_s, fspec.exposure_s, atol=1e-12)
    assert np.allclose(s.delivery_s - s.exposure_end_s, fspec.latency_s, atol=1e-12)
    assert s.exposure_start_s[0] >= 0.0 and s.delivery_s[-1] <= 840.0
    assert s.noise_arcsec.shape == (2, s.n_frames, 2)
    assert s.camera_names == ("FSC1", "FSC2")


def test_mean_rate_matches_the_paper_figure(fspec):
    # the paper: 10080 frames in ~840 s -> 12 Hz; check within 2 % over several seeds
    for seed in range(4):
        s = _sched(fspec, seed)
        rate = (s.n_frames - 1) / (s.delivery_s[-1] - s.delivery_s[0])
        assert rate == pytest.approx(12.0, rel=0.02)


def test_rate_and_latency_are_configurable(fspec):
    spec = fspec.model_copy(update={"mean_rate_hz": 17.0, "latency_s": 0.01})
    s = _sched(spec, 3, 300.0)
    assert (s.n_frames - 1) / (s.delivery_s[-1] - s.delivery_s[0]) == pytest.approx(17, 0.02)
    assert np.allclose(s.delivery_s - s.exposure_end_s, 0.01)
    fixed = fspec.model_copy(update={"mean_rate_hz": 15.0, "min_rate_hz": 15.0,
                                     "max_rate_hz": 15.0})
    assert np.allclose(np.diff(_sched(fixed).exposure_start_s), 1 / 15.0)


def test_schedule_is_deterministic_and_noise_has_the_configured_sigma(fspec):
    a, b = _sched(fspec, 9), _sched(fspec, 9)
    assert np.array_equal(a.delivery_s, b.delivery_s)
    assert np.array_equal(a.noise_arcsec, b.noise_arcsec)
    sd = a.noise_arcsec.reshape(2, -1).std(axis=1)
    assert np.allclose(sd, 0.017, rtol=0.03)
    corr = np.corrcoef(a.noise_arcsec[0, :, 0], a.noise_arcsec[1, :, 0])[0, 1]
    assert abs(corr) < 0.05  # independent noise per camera


def test_separate_noise_stream_leaves_timing_unchanged(fspec):
    s1 = random_streams(4)
    s2 = random_streams(4)
    a = draw_fsc_schedule(fspec, duration_s=60.0, rng=s1["fsc_schedule"], noise_rng=s1["gyro"])
    b = draw_fsc_schedule(fspec, duration_s=60.0, rng=s2["fsc_schedule"],
                          noise_rng=s2["fsc_noise"])
    assert np.array_equal(a.delivery_s, b.delivery_s)
    assert not np.array_equal(a.noise_arcsec, b.noise_arcsec)


@settings(max_examples=200, deadline=None)
@given(st.floats(-50.0, 50.0, allow_nan=False))
def test_quantize_is_a_multiple_of_a_tenth_pixel(value_arcsec):
    from fgs_verify.spec.sensors import FscCamera, FscSpec
    spec = FscSpec(pixel_scale_arcsec_per_px=0.1703, quantum_px=0.1, mean_rate_hz=12.0,
                   min_rate_hz=10.0, max_rate_hz=20.0, exposure_s=0.05, latency_s=0.05,
                   cameras=[FscCamera(name="FSC1", centroid_noise_arcsec=0.0)])
    q = float(quantize_arcsec(value_arcsec, spec))
    steps_px = q / 0.1703 / 0.1
    assert abs(steps_px - round(steps_px)) < 1e-9
    assert abs(q - value_arcsec) <= 0.5 * 0.01703 + 1e-12
    assert float(quantize_arcsec(q, spec)) == pytest.approx(q, abs=1e-12)  # idempotent


def test_exposure_average_against_closed_forms():
    t = np.arange(0.0, 20.0 + 1e-9, 1e-3)
    w = 2 * math.pi * 0.41
    y = np.stack([np.sin(w * t), 3.0 * t - 1.0], axis=1)
    a = np.array([1.0, 5.0123, 10.33])
    b = a + 0.05
    avg = exposure_average(t, y, a, b)
    ref_sin = (np.cos(w * a) - np.cos(w * b)) / (w * (b - a))
    assert np.allclose(avg[:, 0], ref_sin, atol=1e-7)
    assert np.allclose(avg[:, 1], 3.0 * 0.5 * (a + b) - 1.0, atol=1e-12)  # linear: exact
    with pytest.raises(ValueError, match="exceed"):
        exposure_average(t, y, np.array([19.99]), np.array([20.5]))


def test_measured_frames_two_cameras_grid_and_correlation(fspec):
    t = np.arange(0.0, 120.0 + 1e-9, 1e-3)
    c = np.stack([0.2 * np.sin(2 * np.pi * 0.4108 * t),
                  0.4 * np.cos(2 * np.pi * 0.4108 * t)], axis=1) * math.sqrt(2)
    s = _sched(fspec, 2, 120.0)
    fr = measure_fsc(t, c, s, fspec)
    assert fr.values_arcsec.shape == (2, s.n_frames, 2)
    px = fr.values_arcsec / fspec.pixel_scale_arcsec_per_px
    assert np.all(np.abs(px / 0.1 - np.rint(px / 0.1)) < 1e-9)
    assert np.all(np.abs(fr.values_px(fspec) * 10 - np.rint(fr.values_px(fspec) * 10)) < 1e-9)
    for ax in range(2):
        assert np.corrcoef(fr.values_arcsec[0, :, ax], fr.values_arcsec[1, :, ax])[0, 1] > 0.99
    diff_sd = np.std(fr.values_arcsec[0] - fr.values_arcsec[1], axis=0)
    # independent noise 0.017" each plus quantisation q/sqrt(12) each
    expect = math.sqrt(2 * (0.017 ** 2 + 0.01703 ** 2 / 12))
    assert np.allclose(diff_sd, expect, rtol=0.1)
    # zero-order hold: between deliveries the held value is the last frame
    tq = np.array([s.delivery_s[10] + 1e-6, s.delivery_s[11] - 1e-6])
    assert np.array_equal(fr.held(tq, 1), fr.values_arcsec[1, [10, 10]])
    assert np.all(np.isnan(fr.held(np.array([0.0]))))


def _text_with(old: str, new: str) -> str:
    text = (ROOT / "models" / "superbit.yaml").read_text()
    assert old in text
    return text.replace(old, new, 1)


@pytest.mark.parametrize("old,new,needle", [
    ("exposure_s: 0.05 ", "exposure_s: 0.08 ", "exposure_s"),
    ("mean_rate_hz: 12.0", "mean_rate_hz: 25.0", "mean_rate_hz"),
    ("{name: FSC2, centroid_noise_arcsec: 0.017}", "{name: fsc1, centroid_noise_arcsec: 0.01}",
     "unique"),
    ("arw_deg_per_sqrt_h: 0.002", "arw_deg_per_sqrt_h: -0.002", "arw_deg_per_sqrt_h"),
])
def test_bad_sensor_specs_are_located_errors(old, new, needle):
    text = _text_with(old, new)
    with pytest.raises(SpecError) as exc:
        validate_document(parse_yaml_text(text, "m.yaml"), ModelSpec)
    assert needle in str(exc.value) and "m.yaml:" in str(exc.value)


@settings(max_examples=40, deadline=None)
@given(st.floats(10.0, 19.0), st.floats(0.0, 0.2), st.floats(0.1, 1.0), st.integers(0, 10**6))
def test_schedule_invariants_for_any_valid_spec(mean_rate_hz, latency_s, exposure_frac, seed):
    from fgs_verify.spec.sensors import FscCamera, FscSpec
    spec = FscSpec(pixel_scale_arcsec_per_px=0.1703, quantum_px=0.1, mean_rate_hz=mean_rate_hz,
                   min_rate_hz=9.0, max_rate_hz=20.0, exposure_s=exposure_frac / 20.0,
                   latency_s=latency_s, cameras=[FscCamera(name="A", centroid_noise_arcsec=0.01)])
    s = draw_fsc_schedule(spec, duration_s=30.0, rng=np.random.default_rng(seed))
    assert np.all(np.diff(s.exposure_start_s) > 0)
    assert np.all(s.exposure_end_s <= s.delivery_s) and s.delivery_s[-1] <= 30.0
    assert np.all(s.exposure_end_s[:-1] <= s.exposure_start_s[1:] + 1e-12)  # no overlap
    assert s.noise_arcsec.shape == (1, s.n_frames, 2)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-5.0, 5.0), min_size=4, max_size=30), st.floats(0.0, 1.0),
       st.floats(0.01, 1.0))
def test_exposure_average_matches_fine_grid_mean(values, start_frac, width_frac):
    t = np.linspace(0.0, 1.0, len(values))
    y = np.asarray(values)[:, None]
    a = start_frac * 0.9
    b = min(1.0, a + width_frac * (1.0 - a) + 1e-3)
    avg = float(exposure_average(t, y, np.array([a]), np.array([b]))[0, 0])
    fine = np.linspace(a, b, 20001)
    ref = float(np.trapezoid(np.interp(fine, t, y[:, 0]), fine) / (b - a))
    assert avg == pytest.approx(ref, abs=1e-6 * (1 + np.max(np.abs(values))))
    assert min(values) - 1e-9 <= avg <= max(values) + 1e-9
