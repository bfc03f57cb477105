"""Focal-plane star camera (FSC) model: frame schedule, exposure averaging, noise, quantisation.

One schedule is shared by all cameras (FSC1, FSC2: same trigger and the same true centroid;
the paper's curves "closely match"); each camera adds its own independent centroid noise.

Frame k (domain-notes §2.2)::

    exposure  [s_k, s_k + T_e]              T_e = spec.exposure_s
    value     z_k = (1/T_e) * integral of c(t) over the exposure + v_k,   v_k ~ N(0, sigma_cam^2)
    output    q(z_k) = floor(z_k / q + 1/2) * q,   q = quantum_px * pixel_scale  (arcsec)
    delivery  d_k = s_k + T_e + spec.latency_s, held (zero-order hold) until d_{k+1}

Frame periods s_{k+1} - s_k are i.i.d. Beta(a, b) scaled to [1/max_rate, 1/min_rate] with mean
1/mean_rate and a + b = period_concentration; the first frame starts at a uniform phase in
[0, first period). Only frames delivered within [0, duration_s] are kept.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..arrays import frozen_array
from ..normals import standard_normals
from ..spec.sensors import FscSpec


@dataclass(frozen=True)
class FscSchedule:
    """Frame timing and noise drawn up front (M frames, arrays read-only).

    exposure_start_s, exposure_end_s, delivery_s: (M,) s, strictly increasing.
    noise_arcsec: (n_cameras, M, 2) centroid noise per camera, frame and axis (x, y).
    camera_names: names from the spec, in the order of the first axis of ``noise_arcsec``.
    """

    exposure_start_s: np.ndarray
    exposure_end_s: np.ndarray
    delivery_s: np.ndarray
    noise_arcsec: np.ndarray
    camera_names: tuple[str, ...]

    @property
    def n_frames(self) -> int:
        return int(self.delivery_s.shape[0])

    @property
    def exposure_mid_s(self) -> np.ndarray:
        return 0.5 * (self.exposure_start_s + self.exposure_end_s)


@dataclass(frozen=True)
class FscFrames:
    """Open-loop FSC output for a known centroid history.

    schedule: the frame timing used.
    true_mean_arcsec: (M, 2) exposure-averaged true centroid.
    values_arcsec: (n_cameras, M, 2) noisy, quantised centroids (multiples of the quantum).
    """

    schedule: FscSchedule
    true_mean_arcsec: np.ndarray
    values_arcsec: np.ndarray

    @property
    def delivery_s(self) -> np.ndarray:
        return self.schedule.delivery_s

    def values_px(self, spec: FscSpec) -> np.ndarray:
        """(n_cameras, M, 2) centroids in px, rounded to the quantum grid (e.g. 12.3)."""
        steps = np.rint(self.values_arcsec / spec.quantum_arcsec)
        return np.round(steps * spec.quantum_px, 12)

    def held(self, t_s: np.ndarray, camera: int = 0) -> np.ndarray:
        """Zero-order-hold output of one camera at times t_s (N,) -> (N, 2); NaN before frame 0."""
        idx = np.searchsorted(self.schedule.delivery_s, np.asarray(t_s), side="right") - 1
        out = np.full((idx.shape[0], 2), np.nan)
        ok = idx >= 0
        out[ok] = self.values_arcsec[camera, idx[ok]]
        return out


def _periods(spec: FscSpec, n: int, rng: np.random.Generator) -> np.ndarray:
    p_min, p_max = 1.0 / spec.max_rate_hz, 1.0 / spec.min_rate_hz
    if p_max - p_min <= 0.0:
        rng.random(n)  # keep the stream use independent of the rate setting
        return np.full(n, p_min)
    mean = (1.0 / spec.mean_rate_hz - p_min) / (p_max - p_min)
    a = spec.period_concentration * mean
    b = spec.period_concentration * (1.0 - mean)
    return p_min + (p_max - p_min) * rng.beta(a, b, n)


def draw_fsc_schedule(spec: FscSpec, *, duration_s: float, rng: np.random.Generator,
                      noise_rng: np.random.Generator | None = None) -> FscSchedule:
    """Draw frame times and per-camera centroid noise for [0, duration_s].

    Args:
        spec: ``sensors.fsc``.
        duration_s: window, s; frames delivered after it are dropped.
        rng: timing stream (``random_streams(seed)["fsc_schedule"]``): the phase, then the
            periods.
        noise_rng: noise stream (``["fsc_noise"]``); None draws the noise from ``rng`` after
            the timing. Passing both keeps timing and noise independent of each other.
    """
    return draw_fsc_schedule_streams(spec, duration_s=duration_s, timing_rng=rng,
                                     noise_rng=rng if noise_rng is None else noise_rng)


def draw_fsc_schedule_streams(spec: FscSpec, *, duration_s: float,
                              timing_rng: np.random.Generator,
                              noise_rng: np.random.Generator) -> FscSchedule:
    """As :func:`draw_fsc_schedule`, timing from ``timing_rng``, noise from ``noise_rng``."""
    if not duration_s > 0:
        raise ValueError(f"duration_s must be > 0, got {duration_s!r}")
    # enough periods to cover the window with margin, drawn in one block (deterministic count)
    n_max = int(np.ceil(duration_s * spec.max_rate_hz)) + 2
    phase = timing_rng.random()
    periods = _periods(spec, n_max, timing_rng)
    start = np.concatenate([[phase * periods[0]], phase * periods[0] + np.cumsum(periods)])
    end = start + spec.exposure_s
    delivery = end + spec.latency_s
    # delivery is non-decreasing, so the frames delivered in time are a prefix
    m = int(np.searchsorted(delivery, duration_s, side="right"))
    start, end, delivery = start[:m], end[:m], delivery[:m]
    sigma = np.array([c.centroid_noise_arcsec for c in spec.cameras])
    noise = standard_normals(noise_rng, np.empty((spec.n_cameras, n_max + 1, 2)))[:, :m, :]
    noise = noise * sigma[:, None, None]
    return FscSchedule(exposure_start_s=frozen_array(start), exposure_end_s=frozen_array(end),
                       delivery_s=frozen_array(delivery), noise_arcsec=frozen_array(noise),
                       camera_names=tuple(c.name for c in spec.cameras))


def quantize_arcsec(value_arcsec, spec: FscSpec):
    """Round to the centroid grid: floor(v / q + 0.5) * q with q = quantum_px * pixel_scale."""
    q = spec.quantum_arcsec
    return np.floor(np.asarray(value_arcsec) / q + 0.5) * q


def exposure_average(t_s: np.ndarray, signal: np.ndarray, start_s: np.ndarray,
                     end_s: np.ndarray) -> np.ndarray:
    """Mean of a piecewise-linear signal (N, c) sampled at t_s (N,) over [start, end] (M,).

    Exact for the linear interpolant: the cumulative trapezoid integral, itself interpolated
    (piecewise quadratic) at the window ends. Windows must lie inside [t_s[0], t_s[-1]].
    """
    t = np.asarray(t_s, dtype=float)
    y = np.asarray(signal, dtype=float)
    if y.ndim == 1:
        y = y[:, None]
    if start_s.size and (start_s.min() < t[0] - 1e-12 or end_s.max() > t[-1] + 1e-12):
        raise ValueError(f"exposures [{start_s.min():.6g}, {end_s.max():.6g}] s exceed the "
                         f"signal time span [{t[0]:.6g}, {t[-1]:.6g}] s")
    dt = np.diff(t)
    cum = np.concatenate([np.zeros((1, y.shape[1])),
                          np.cumsum(0.5 * (y[1:] + y[:-1]) * dt[:, None], axis=0)])

    def integral_to(x: np.ndarray) -> np.ndarray:
        i = np.clip(np.searchsorted(t, x, side="right") - 1, 0, len(t) - 2)
        h = (x - t[i])[:, None]
        slope = (y[i + 1] - y[i]) / dt[i][:, None]
        return cum[i] + y[i] * h + 0.5 * slope * h * h

    width = (end_s - start_s)[:, None]
    return (integral_to(end_s) - integral_to(start_s)) / width


def measure_fsc(t_s: np.ndarray, centroid_arcsec: np.ndarray, schedule: FscSchedule,
                spec: FscSpec) -> FscFrames:
    """Open-loop FSC frames of a known centroid history (t_s (N,), centroid (N, 2) arcsec)."""
    true_mean = exposure_average(t_s, centroid_arcsec, schedule.exposure_start_s,
                                 schedule.exposure_end_s)
    values = quantize_arcsec(true_mean[None, :, :] + schedule.noise_arcsec, spec)
    return FscFrames(schedule=schedule, true_mean_arcsec=frozen_array(true_mean),
                     values_arcsec=frozen_array(values))
