"""Gyro model: Allan deviation (ARW), bias terms, units, determinism."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from fgs_verify.seeds import random_streams
from fgs_verify.sensors import allan_deviation, gyro_times_s, simulate_gyro
from fgs_verify.spec import load_model

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def gspec():
    return load_model(ROOT / "models" / "superbit.yaml").spec.sensors.gyro


def _with(spec, **update):
    """A validated copy of ``spec`` with ``update`` applied (model_copy does not validate)."""
    return type(spec).model_validate({**spec.model_dump(), **update})


def _run(spec, seed=1, duration_s=100.0, true_rate=None):
    t = gyro_times_s(spec, duration_s)
    w = np.zeros((t.size, 2)) if true_rate is None else true_rate(t)
    return simulate_gyro(spec, t_s=t, true_rate_arcsec_per_s=w, rng=random_streams(seed)["gyro"])


def test_datasheet_unit_conversion(gspec):
    # 1 deg/sqrt(h) = 3600 arcsec / 60 sqrt(s) = 60 "/sqrt(s); 1 deg/h = 1 "/s
    assert gspec.arw_arcsec_per_sqrt_s == pytest.approx(0.002 * 60.0)
    assert gspec.bias_instability_arcsec_per_s == pytest.approx(0.01)
    assert gspec.initial_bias_arcsec_per_s == pytest.approx((0.01, -0.01))


def test_allan_deviation_slope_and_arw(gspec):
    spec = _with(gspec, **{"bias_instability_deg_per_h": 0.0})
    g = _run(spec, 3, duration_s=1200.0)
    n_arw = spec.arw_arcsec_per_sqrt_s
    for axis in range(2):
        tau, adev = allan_deviation(g.rate_arcsec_per_s[:, axis], 300.0, [3, 10, 30, 100, 300])
        slope = np.polyfit(np.log(tau), np.log(adev), 1)[0]
        assert slope == pytest.approx(-0.5, abs=0.05)
        arw_est = float(adev[tau == 1.0][0])  # ADEV(1 s) = N
        assert arw_est == pytest.approx(n_arw, rel=0.10)


def test_allan_deviation_of_known_white_noise_oracle():
    # independent of the gyro model: white noise of std s at f_s has N = s / sqrt(f_s)
    rng = np.random.default_rng(0)
    y = rng.standard_normal(300_000) * 2.0
    tau, adev = allan_deviation(y, 100.0, [10, 100])
    assert np.allclose(adev, 2.0 / math.sqrt(100.0) / np.sqrt(tau), rtol=0.05)


def test_noise_free_gyro_measures_true_rate_plus_initial_bias(gspec):
    spec = _with(gspec, **{"arw_deg_per_sqrt_h": 0.0,
                                    "bias_instability_deg_per_h": 0.0})
    g = _run(spec, true_rate=lambda t: np.stack([np.sin(t), 2 * np.cos(t)], axis=1))
    err = g.rate_arcsec_per_s - np.stack([np.sin(g.t_s), 2 * np.cos(g.t_s)], axis=1)
    assert np.allclose(err, [0.01, -0.01], atol=1e-15)
    assert np.allclose(g.bias_arcsec_per_s, [0.01, -0.01])


def test_bias_instability_is_stationary_gauss_markov(gspec):
    spec = _with(gspec, **{"arw_deg_per_sqrt_h": 0.0,
                                    "initial_bias_deg_per_h": {"x": 0.0, "y": 0.0},
                                    "bias_correlation_time_s": 5.0})
    b0, b_end = [], []
    for seed in range(150):
        g = _run(spec, seed, duration_s=20.0)
        b0.append(g.bias_arcsec_per_s[0])
        b_end.append(g.bias_arcsec_per_s[-1])
    assert np.std(b0) == pytest.approx(0.01, rel=0.15)
    assert np.std(b_end) == pytest.approx(0.01, rel=0.15)
    # correlation over one correlation time is exp(-1)
    g = _run(spec, 1, duration_s=3000.0)
    b = g.bias_arcsec_per_s[:, 0]
    lag = int(5.0 * 300)
    rho = np.corrcoef(b[:-lag], b[lag:])[0, 1]
    assert rho == pytest.approx(math.exp(-1.0), abs=0.1)


def test_rate_random_walk_variance_grows_linearly(gspec):
    spec = _with(gspec, **{"arw_deg_per_sqrt_h": 0.0, "bias_instability_deg_per_h": 0.0,
                                    "initial_bias_deg_per_h": {"x": 0.0, "y": 0.0},
                                    "rate_random_walk_deg_per_h_per_sqrt_h": 0.6})
    k_rrw = 0.6 / 60.0  # "/s/sqrt(s)
    b = _run(spec, 2, duration_s=6000.0).bias_arcsec_per_s
    step = int(10.0 * 300)
    incr = b[step::step] - b[:-step:step]  # independent 10 s increments, 2 x 599 samples
    assert np.var(incr) == pytest.approx(k_rrw ** 2 * 10.0, rel=0.2)  # ~3.5 standard errors
    assert abs(np.mean(incr)) < 4 * k_rrw * math.sqrt(10.0 / incr.size)


def test_deterministic_and_validates_inputs(gspec):
    a, b = _run(gspec, 5), _run(gspec, 5)
    assert np.array_equal(a.rate_arcsec_per_s, b.rate_arcsec_per_s)
    t = np.array([0.0, 0.1, 0.3])
    with pytest.raises(ValueError, match="uniform"):
        simulate_gyro(gspec, t_s=t, true_rate_arcsec_per_s=np.zeros((3, 2)),
                      rng=np.random.default_rng(0))
    with pytest.raises(ValueError, match="shape"):
        simulate_gyro(gspec, t_s=t[:2], true_rate_arcsec_per_s=np.zeros((3, 2)),
                      rng=np.random.default_rng(0))
