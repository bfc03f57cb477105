"""Issue 21: the identified 95 % intervals cover the injected truth at their stated level.

Records are generated from known parameters (the model's own simulators, other seeds than
the examples), identified, and each interval is checked against the truth. With n seeds a
95 % interval misses on average 0.05 n times; the pooled coverage must be >= 85 % and each
parameter's >= 70 % (with 10 seeds and a true coverage of 95 % that fails with probability
< 1e-3; an interval with the under-coverage of the old least-squares covariance, ~40-60 %
for the gyro correlation time, fails it). The measured coverage is printed (``-s``).
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import pytest

from fgs_verify.disturbance.synthetic import synthesize_flight
from fgs_verify.identify.disturbance import disturbance_parameters, fit_whittle
from fgs_verify.identify.fsc import (centroid_noise_parameters, frame_rate_parameters,
                                     latency_parameters)
from fgs_verify.identify.gyro import fit_allan, gyro_parameters
from fgs_verify.identify.synth import gyro_static
from fgs_verify.spec import load_model

FLIGHT_SEEDS = range(1000, 1010)
GYRO_SEEDS = range(500, 512)


@pytest.fixture(scope="module")
def base():
    return load_model("superbit").spec


def _coverage(rows: dict[str, list[bool]], label: str) -> None:
    pooled = [h for v in rows.values() for h in v]
    print(f"\n{label}: pooled coverage {np.mean(pooled):.3f} over {len(pooled)} intervals")
    for k, v in rows.items():
        print(f"  {k:<48} {np.mean(v):.2f} ({sum(v)}/{len(v)})")
    assert np.mean(pooled) >= 0.85, rows
    for k, v in rows.items():
        assert np.mean(v) >= 0.70, (k, v)


@pytest.fixture(scope="module")
def flights(base):
    """(telemetry, identified parameters by path) of ten 840 s FGS-off records."""
    f = base.sensors.fsc
    out = []
    for seed in FLIGHT_SEEDS:
        tel = synthesize_flight(base, duration_s=840.0, seed=seed)
        ps = (frame_rate_parameters("x", tel, f) + centroid_noise_parameters("x", tel, f)
              + latency_parameters("x", tel, f))
        fit = fit_whittle("x", tel, base.disturbance, exposure_s=f.exposure_s)
        ps += disturbance_parameters("x", fit, base, float(tel.metadata["elevation_deg"]))
        out.append((tel, {p.path: p for p in ps}))
    return out


@pytest.mark.slow
def test_fsc_rate_noise_and_latency_intervals_cover_the_truth(base, flights):
    f = base.sensors.fsc
    truth = {"sensors.fsc.mean_rate_hz": f.mean_rate_hz,
             "sensors.fsc.period_concentration": f.period_concentration,
             "sensors.fsc.cameras.0.centroid_noise_arcsec": f.cameras[0].centroid_noise_arcsec,
             "sensors.fsc.latency_s": f.latency_s}
    rows = defaultdict(list)
    for _, ps in flights:
        for path, v in truth.items():
            lo, hi = ps[path].interval
            rows[path].append(lo <= v <= hi)
    _coverage(rows, "FSC")


@pytest.mark.slow
def test_disturbance_intervals_cover_the_truth_and_the_rms_is_the_records(base, flights):
    d = base.disturbance
    truth = {"disturbance.drift.corner_hz": d.drift.corner_hz,
             "disturbance.target_rms_arcsec.x": d.target_rms_arcsec.x,
             "disturbance.target_rms_arcsec.y": d.target_rms_arcsec.y}
    for i, ln in enumerate(d.lines):
        truth[f"disturbance.lines.{i}.frequency_hz"] = ln.frequency_hz
        truth[f"disturbance.lines.{i}.quality_factor"] = ln.quality_factor
    rows = defaultdict(list)
    ratios = []
    for tel, ps in flights:
        assert float(tel.metadata["elevation_deg"]) == d.calibration_elevation_deg
        for path, v in truth.items():
            lo, hi = ps[path].interval
            rows[path].append(lo <= v <= hi)
        for ax in "xy":
            # the record's own RMS (its realisation, ~15 % from the expectation) against
            # the identified expectation: it is what the fit saw
            own = float(tel.metadata[f"truth_jitter_std_arcsec_{ax}"])
            ratios.append(ps[f"disturbance.target_rms_arcsec.{ax}"].value / own)
    _coverage(rows, "disturbance")
    ratios = np.array(ratios)
    print(f"  identified / record rms: mean {ratios.mean():.3f}, range "
          f"[{ratios.min():.3f}, {ratios.max():.3f}]")
    assert abs(np.mean(ratios) - 1.0) < 0.1
    assert np.all(np.abs(ratios - 1.0) < 0.3)


@pytest.mark.slow
def test_gyro_bootstrap_intervals_cover_the_truth(base):
    """A gyro whose Gauss-Markov bias has a 60 s correlation time, 30 min records at 300 Hz:
    the four intervals (K = 0 included) at their stated coverage."""
    g = base.sensors.gyro.model_copy(update={"bias_correlation_time_s": 60.0})
    spec = base.model_copy(update={"sensors": base.sensors.model_copy(update={"gyro": g})})
    truth = {"sensors.gyro.arw_deg_per_sqrt_h": g.arw_deg_per_sqrt_h,
             "sensors.gyro.bias_instability_deg_per_h": g.bias_instability_deg_per_h,
             "sensors.gyro.bias_correlation_time_s": g.bias_correlation_time_s,
             "sensors.gyro.rate_random_walk_deg_per_h_per_sqrt_h": 0.0}
    rows = defaultdict(list)
    for seed in GYRO_SEEDS:
        s = gyro_static(spec, duration_s=1800.0, seed=seed).sensors[0]
        ps = {p.path: p for p in gyro_parameters(fit_allan(s.t_s, s.xy, "g"), 1800.0)}
        for path, v in truth.items():
            lo, hi = ps[path].interval
            rows[path].append(lo <= v <= hi)
    _coverage(rows, "gyro")
