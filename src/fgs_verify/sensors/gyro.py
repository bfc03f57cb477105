"""Rate-gyro model (fibre-optic gyro, projected to the focal-plane axes x, y).

Per axis, at sample times t_k with spacing dt (domain-notes §2.3)::

    measured_k = true_k + b_k + n_k
    n_k  ~ N(0, N^2 / dt)                       angle random walk N (arcsec/sqrt(s)),
                                                 ADEV(tau) = N / sqrt(tau) at short tau
    b_k  = b_init + g_k + r_k
    g_k  = phi g_{k-1} + sigma_b sqrt(1 - phi^2) e_k,  phi = exp(-dt / tau_b),
           g_0 ~ N(0, sigma_b^2)                bias instability (first-order Gauss-Markov)
    r_k  = r_{k-1} + K sqrt(dt) e'_k, r_0 = 0   rate random walk K (arcsec/s/sqrt(s))

Datasheet units in the spec (deg/sqrt(h), deg/h, deg/h/sqrt(h)) are converted by
``fgs_verify.units``. Draw order from ``rng``: white noise (K, 2), Gauss-Markov (K, 2),
rate random walk (K, 2), always all three (fixed stream use).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.signal

from ..spec.sensors import GyroSpec
from ..arrays import frozen_array




@dataclass(frozen=True)
class GyroSamples:
    """Gyro output. t_s (K,) s; rate_arcsec_per_s (K, 2) measured; bias_arcsec_per_s (K, 2)
    the true total bias (b_init + instability + random walk) in the measurement."""

    t_s: np.ndarray
    rate_arcsec_per_s: np.ndarray
    bias_arcsec_per_s: np.ndarray


def gyro_times_s(spec: GyroSpec, duration_s: float) -> np.ndarray:
    """Sample times k / rate_hz over [0, duration_s] inclusive, s."""
    n = round(duration_s * spec.rate_hz) + 1
    return np.arange(n, dtype=float) / spec.rate_hz


def simulate_gyro(spec: GyroSpec, *, t_s: np.ndarray, true_rate_arcsec_per_s: np.ndarray,
                  rng: np.random.Generator) -> GyroSamples:
    """Measured rates for the true focal-plane-axis rates (K, 2) at uniform times t_s (K,).

    ``t_s`` should be uniform (the noise density uses its mean spacing dt; normally
    1/spec.rate_hz, see :func:`gyro_times_s`).
    """
    t = np.asarray(t_s, dtype=float)
    w = np.asarray(true_rate_arcsec_per_s, dtype=float)
    if t.ndim != 1 or t.shape[0] < 2:
        raise ValueError(f"t_s must be 1-D with at least 2 samples, got shape {t.shape}")
    if w.shape != (t.shape[0], 2):
        raise ValueError(f"true_rate_arcsec_per_s must have shape ({t.shape[0]}, 2), "
                         f"got {w.shape}")
    steps = np.diff(t)
    if np.any(steps <= 0):
        raise ValueError("t_s must be strictly increasing")
    dt = float((t[-1] - t[0]) / (t.shape[0] - 1))
    if np.max(np.abs(steps - dt)) > 1e-6 * dt + 1e-12:
        raise ValueError("t_s must be uniformly spaced")
    k = t.shape[0]
    white = rng.standard_normal((k, 2)) * (spec.arw_arcsec_per_sqrt_s / math.sqrt(dt))
    e_gm = rng.standard_normal((k, 2))
    e_rw = rng.standard_normal((k, 2))
    sigma_b = spec.bias_instability_arcsec_per_s
    phi = math.exp(-dt / spec.bias_correlation_time_s)
    drive = e_gm * (sigma_b * math.sqrt(1.0 - phi * phi))
    drive[0] = e_gm[0] * sigma_b  # stationary start
    gm = scipy.signal.lfilter([1.0], [1.0, -phi], drive, axis=0)
    rw = np.cumsum(e_rw * (spec.rate_random_walk_arcsec_per_s_per_sqrt_s * math.sqrt(dt)),
                   axis=0)
    rw -= rw[0]
    bias = np.asarray(spec.initial_bias_arcsec_per_s)[None, :] + gm + rw
    return GyroSamples(t_s=frozen_array(t.copy()), rate_arcsec_per_s=frozen_array(w + bias + white),
                       bias_arcsec_per_s=frozen_array(bias))
