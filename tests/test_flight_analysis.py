"""Flight analysis on synthetic data with known content, and on closed-form oracles."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from fgs_verify.disturbance.analysis import (
    windowed_amplitude_spectrum,
    analyze_telemetry,
    find_peaks,
    fsc_gyro_lag,
)
from fgs_verify.disturbance.plots import write_figures
from fgs_verify.disturbance.synthetic import synthesize_flight
from fgs_verify.disturbance.telemetry import SensorSeries, Telemetry
from fgs_verify.spec import load_model

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def model():
    return load_model(ROOT / "models" / "superbit.yaml").spec


@pytest.fixture(scope="module")
def flights(model):
    """Three 840 s FGS-off records (the paper's dataset length) and their analyses."""
    out = []
    for seed in (0, 1, 2):
        tel = synthesize_flight(model, duration_s=840.0, seed=seed)
        out.append((tel, analyze_telemetry(tel)))
    return out


def test_recovers_pendulation_frequency(flights):
    for _, a in flights:
        for ax in ("x", "y"):
            assert abs(a.peaks[ax][0].frequency_hz - 0.4108) < 0.005, (ax, a.peaks[ax])
        # the smaller lines near 0.31 and 0.6 Hz show up in y
        ys = [p.frequency_hz for p in a.peaks["y"][1:]]
        assert any(abs(f - 0.31) < 0.015 for f in ys), ys
        assert any(abs(f - 0.6) < 0.015 for f in ys), ys


def test_recovers_injected_rms(flights):
    for tel, a in flights:
        truth = (float(tel.metadata["truth_jitter_std_arcsec_x"]),
                 float(tel.metadata["truth_jitter_std_arcsec_y"]))
        for name in ("FSC1", "FSC2"):
            assert np.allclose(a.sensors[name].std_arcsec, truth, rtol=0.02)
        # the gyro (integrated, high-passed) sees the same jitter within its drift
        assert np.allclose(a.sensors["GYRO"].std_arcsec, truth, rtol=0.15)


def test_recovers_mean_fsc_rate_and_gyro_rate(flights):
    for _, a in flights:
        assert a.sensors["FSC1"].mean_rate_hz == pytest.approx(12.0, rel=0.02)
        assert a.sensors["GYRO"].mean_rate_hz == pytest.approx(300.0, rel=1e-9)
        assert a.sensors["FSC1"].samples == pytest.approx(10080, rel=0.02)
        assert a.duration_s == pytest.approx(840.0, abs=0.1)


def test_recovers_fsc_latency_within_one_gyro_sample(flights, model):
    one_sample = 1.0 / model.sensors.gyro.rate_hz
    delay = model.sensors.fsc.effective_delay_s  # exposure/2 + latency
    for _, a in flights:
        assert abs(a.fsc_gyro_lag_s - delay) < one_sample


def test_lag_follows_a_changed_latency(model):
    fsc = model.sensors.fsc.model_copy(update={"latency_s": 0.02})
    sensors = model.sensors.model_copy(update={"fsc": fsc})
    m2 = model.model_copy(update={"sensors": sensors})
    a = analyze_telemetry(synthesize_flight(m2, duration_s=400.0, seed=5))
    assert abs(a.fsc_gyro_lag_s - (0.025 + 0.02)) < 1.0 / 300.0


def test_spectrum_amplitude_and_frequency_of_a_pure_tone():
    t = np.arange(0.0, 600.0, 1 / 20.0)
    xy = np.stack([0.5 * np.sin(2 * math.pi * 0.37 * t),
                   0.2 * np.cos(2 * math.pi * 0.83 * t) + 0.05 * t], axis=1)
    spec = windowed_amplitude_spectrum(t, xy, 20.0)
    px, py = find_peaks(spec, 0), find_peaks(spec, 1)
    assert px[0].frequency_hz == pytest.approx(0.37, abs=1e-3)
    assert px[0].amplitude_arcsec == pytest.approx(0.5, rel=0.02)  # Hann coherent gain
    assert py[0].frequency_hz == pytest.approx(0.83, abs=1e-3)
    assert py[0].amplitude_arcsec == pytest.approx(0.2, rel=0.02)   # trend removed


def test_peaks_are_sorted_strongest_first():
    t = np.arange(0.0, 400.0, 1 / 10.0)
    y = 0.1 * np.sin(2 * math.pi * 0.3 * t) + 0.4 * np.sin(2 * math.pi * 0.5 * t) \
        + 0.2 * np.sin(2 * math.pi * 0.7 * t)
    pk = find_peaks(windowed_amplitude_spectrum(t, np.stack([y, y], 1), 10.0), 0)
    assert [round(p.frequency_hz, 2) for p in pk] == [0.5, 0.7, 0.3]


def test_lag_oracle_on_a_known_shift():
    rng = np.random.default_rng(1)
    tg = np.arange(0.0, 200.0, 1 / 300.0)
    f = np.array([0.41, 0.9, 1.7, 3.1])
    ph = rng.uniform(0, 2 * math.pi, (2, f.size))

    def sig(t):
        return np.stack([np.sum(np.sin(2 * math.pi * f * t[:, None] + ph[i]), axis=1)
                         for i in range(2)], axis=1)

    shift = 0.1234
    tf = np.cumsum(rng.uniform(1 / 20, 1 / 10, 2000))
    tf = tf[tf < 199.0]
    lag, per_axis, corr = fsc_gyro_lag(tf, sig(tf - shift), tg, sig(tg))
    assert lag == pytest.approx(shift, abs=1e-3)
    assert per_axis["x"] == pytest.approx(shift, abs=2e-3) and corr > 0.9


def test_json_summary_has_the_documented_keys(flights):
    d = flights[0][1].to_dict()
    assert {"duration_s", "sensors", "peaks_hz", "fsc_gyro_lag_s"} <= set(d)
    for name in ("FSC1", "FSC2", "GYRO"):
        s = d["sensors"][name]
        assert {"samples", "mean_rate_hz", "std_arcsec"} <= set(s)
        assert set(s["std_arcsec"]) == {"x", "y"}
    assert isinstance(d["peaks_hz"]["x"], list) and isinstance(d["peaks_hz"]["y"], list)
    amps = [p["amplitude_arcsec"] for p in d["peaks"]["y"]]
    assert amps[0] == max(amps)


def test_figures_png_and_svg(tmp_path, model):
    tel = synthesize_flight(model, duration_s=60.0, seed=3)
    paths = write_figures(tel, analyze_telemetry(tel), tmp_path / "figs")
    names = sorted(p.name for p in paths)
    assert names == sorted(f"{s}.{e}" for s in ("centroid_scatter", "time_series",
                                                 "amplitude_spectrum") for e in ("png", "svg"))
    for p in paths:
        data = p.read_bytes()
        assert (data[:8] == b"\x89PNG\r\n\x1a\n") if p.suffix == ".png" else b"<svg" in data


def test_analysis_without_gyro_and_without_fsc(model):
    tel = synthesize_flight(model, duration_s=60.0, seed=3)
    no_gyro = Telemetry(tel.fsc, tel.pixel_scale_arcsec_per_px, True)
    assert analyze_telemetry(no_gyro).fsc_gyro_lag_s is None
    from fgs_verify.errors import TelemetryError
    only_gyro = Telemetry(tel.gyros, None, True)
    with pytest.raises(TelemetryError, match="no FSC"):
        analyze_telemetry(only_gyro)
    assert isinstance(tel.sensors[0], SensorSeries)


def test_scatter_zoom_window_sits_on_the_grid():
    from fgs_verify.disturbance.plots import zoom_window_px

    rng = np.random.default_rng(0)
    xy = np.round(rng.normal([3.04, -1.27], 1.0, (500, 2)) * 10) / 10
    x0, x1, y0, y1 = zoom_window_px(xy, 0.1, half_cells=6)
    assert x1 - x0 == pytest.approx(1.3) and y1 - y0 == pytest.approx(1.3)  # 13 cells
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    assert cx * 10 == pytest.approx(round(cx * 10), abs=1e-9)  # centred on a grid point
    med = np.median(xy, axis=0)
    assert abs(cx - med[0]) <= 0.05 + 1e-9 and abs(cy - med[1]) <= 0.05 + 1e-9


def test_spectrum_axis_ignores_drift_leakage_below_the_peak_band():
    from fgs_verify.disturbance.analysis import FlightAnalysis, SensorAnalysis, Spectrum
    from fgs_verify.disturbance.plots import spectrum_ylim_arcsec

    f = np.linspace(0.0, 2.0, 201)
    amp = np.zeros((f.size, 2))
    amp[np.argmin(np.abs(f - 0.41))] = 0.2  # the line
    leak = amp.copy()
    leak[f < 0.03] = 5.0                  # integrated-gyro drift leakage near 0 Hz
    empty = np.zeros((0, 2))

    def sensor(name, a):
        return SensorAnalysis(name, "fsc", 10, 1.0, 1.0, (0.0, 0.0), {"x": [], "y": []},
                              Spectrum(f, a), np.zeros(0), empty)

    an = FlightAnalysis(1.0, {"A": sensor("A", amp), "G": sensor("G", leak)},
                        {"x": [], "y": []}, None)
    assert spectrum_ylim_arcsec(an, 0, 0.05, 1.5) == pytest.approx(1.3 * 0.2)
