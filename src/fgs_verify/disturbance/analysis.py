"""Flight-data analysis, after the paper's "FGS FLIGHT DATA ANALYSIS" section.

For each sensor: samples, duration, mean sampling rate ((K-1)/duration), per-axis std of the
angle in sky arcsec, and the FFT amplitude spectrum with its peaks. Angles:

* FSC: centroid px * pixel scale;
* gyro: the rate integrated to an angle (cumulative trapezoid), minus its least-squares
  line (the bias turns into a ramp that is not jitter). Its ``std_arcsec`` is taken after a
  zero-phase high-pass at ``gyro_highpass_hz`` (0.05 Hz), because the integrated angle random walk
  (N sqrt(T): 3.5" over 840 s for 0.002 deg/sqrt(h)) would otherwise dominate it; FSC std is
  the plain std (the paper's figure).

Spectrum: the angle resampled linearly on a uniform grid at the sensor's mean rate, linear
trend removed, Hann window, one-sided amplitude 2|X|/sum(w) (a sine of amplitude A shows A).
Peaks: local maxima of the power smoothed over ``smooth_hz`` between ``min_peak_hz`` (drift
leakage near 0 Hz is ignored, as in the paper) and ``max_peak_hz``, at least 15 % of the
strongest in amplitude, at least ``min_separation_hz`` apart (the ragged skirt of a random
line is not a separate peak), strongest first; the frequency is the power-weighted centroid of the
raw spectrum within +-smooth_hz (a narrowband random line has a ragged top).

FSC-gyro lag: the mean of the FSCs and the gyro angle on a common grid at the gyro rate over
their overlap, both band-passed (zero phase, 2nd-order Butterworth) to ``lag_band_hz``
(default 0.5-5 Hz: above the drift and the gyro's angle-random-walk-dominated low frequencies,
below the FSC Nyquist frequency; on the synthetic data this gives ~0.7 ms rms error, against
~2 ms for 0.1-2 Hz), normalised cross-correlation summed over x and y, peak refined by a
parabola. Positive: the FSC lags the gyro.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.signal
from scipy.integrate import cumulative_trapezoid

from ..errors import TelemetryError
from .telemetry import SensorSeries, Telemetry

AXES = ("x", "y")
#: Fewest samples per sensor the analysis accepts (spectrum, zero-phase gyro high-pass).
MIN_SAMPLES = 16


@dataclass(frozen=True)
class Peak:
    frequency_hz: float
    amplitude_arcsec: float


@dataclass(frozen=True)
class Spectrum:
    """frequency_hz (F,), amplitude_arcsec (F, 2) for x, y."""

    frequency_hz: np.ndarray
    amplitude_arcsec: np.ndarray


@dataclass(frozen=True)
class SensorAnalysis:
    name: str
    kind: str
    samples: int
    duration_s: float
    mean_rate_hz: float
    std_arcsec: tuple[float, float]
    peaks: dict[str, list[Peak]]
    spectrum: Spectrum
    angle_t_s: np.ndarray
    angle_arcsec: np.ndarray  # (K, 2)


@dataclass(frozen=True)
class FlightAnalysis:
    duration_s: float
    sensors: dict[str, SensorAnalysis]
    peaks: dict[str, list[Peak]]           # of the FSC mean (all cameras)
    fsc_gyro_lag_s: float | None
    fsc_gyro_lag_axis_s: dict[str, float] = field(default_factory=dict)
    fsc_gyro_correlation: float | None = None
    fsc_gyro_lag_note: str | None = None   # why the lag is None although a gyro exists
    synthetic: bool = False
    metadata: dict[str, str] = field(default_factory=dict)

    def to_dict(self) -> dict:
        """JSON-ready summary (the ``--json`` output)."""
        def peaks(p):
            return {ax: [{"frequency_hz": k.frequency_hz, "amplitude_arcsec": k.amplitude_arcsec}
                         for k in p[ax]] for ax in AXES}
        return {
            "synthetic": self.synthetic,
            "duration_s": self.duration_s,
            "sensors": {n: {"kind": s.kind, "samples": s.samples, "duration_s": s.duration_s,
                            "mean_rate_hz": s.mean_rate_hz,
                            "std_arcsec": dict(zip(AXES, s.std_arcsec, strict=True)),
                            "peaks_hz": {ax: [k.frequency_hz for k in s.peaks[ax]] for ax in AXES}}
                        for n, s in self.sensors.items()},
            "peaks_hz": {ax: [k.frequency_hz for k in self.peaks[ax]] for ax in AXES},
            "peaks": peaks(self.peaks),
            "fsc_gyro_lag_s": self.fsc_gyro_lag_s,
            "fsc_gyro_lag_axis_s": self.fsc_gyro_lag_axis_s,
            "fsc_gyro_correlation": self.fsc_gyro_correlation,
            "fsc_gyro_lag_note": self.fsc_gyro_lag_note,
            "metadata": self.metadata,
        }


def sensor_angle_arcsec(tel: Telemetry, s: SensorSeries) -> np.ndarray:
    """(K, 2) angle in sky arcsec: FSC centroid, or detrended integrated gyro rate."""
    if s.kind == "fsc":
        return tel.fsc_arcsec(s.name)
    ang = cumulative_trapezoid(s.xy, s.t_s, axis=0, initial=0.0)
    a = np.vstack([s.t_s - s.t_s[0], np.ones_like(s.t_s)]).T
    coef, *_ = np.linalg.lstsq(a, ang, rcond=None)
    return ang - a @ coef


def windowed_amplitude_spectrum(t_s: np.ndarray, xy: np.ndarray, rate_hz: float) -> Spectrum:
    """One-sided Hann-windowed amplitude spectrum of (K, 2) samples at times ``t_s`` (K,),
    resampled at ``rate_hz`` and linearly detrended (amplitude-corrected by the window sum).
    The simulation figures' spectrum is the unwindowed DFT of uniform samples:
    :func:`fgs_verify.sim.plots.dft_amplitude_spectrum`."""
    n = int(np.floor((t_s[-1] - t_s[0]) * rate_hz * (1.0 + 1e-12))) + 1  # (K-1)/T * T = K-1
    grid = t_s[0] + np.arange(n) / rate_hz
    y = np.stack([np.interp(grid, t_s, xy[:, i]) for i in range(2)], axis=1)
    y = scipy.signal.detrend(y, axis=0, type="linear")
    w = np.hanning(n)[:, None]
    amp = 2.0 * np.abs(np.fft.rfft(y * w, axis=0)) / w.sum()
    return Spectrum(np.fft.rfftfreq(n, 1.0 / rate_hz), amp)


def find_peaks(spec: Spectrum, axis: int, *, min_hz: float = 0.05, max_hz: float = 2.0,
               smooth_hz: float = 0.01, n_max: int = 5, rel_height: float = 0.15,
               min_separation_hz: float = 0.05) -> list[Peak]:
    """Spectral peaks of one axis, strongest first (see module docstring)."""
    f, a = spec.frequency_hz, spec.amplitude_arcsec[:, axis]
    df = f[1] - f[0]
    half = max(1, round(smooth_hz / df))
    power = a * a
    kernel = np.ones(2 * half + 1) / (2 * half + 1)
    smooth = np.sqrt(np.convolve(power, kernel, mode="same"))
    band = (f >= min_hz) & (f <= max_hz)
    if not band.any():
        return []
    sep = max(1, round(min_separation_hz / df))
    idx, _ = scipy.signal.find_peaks(np.where(band, smooth, 0.0), distance=sep)
    idx = idx[band[idx]]
    if idx.size == 0:
        return []
    idx = idx[smooth[idx] >= rel_height * smooth[idx].max()]
    peaks = []
    for i in idx:
        lo, hi = max(0, i - half), min(len(f), i + half + 1)
        p = power[lo:hi]
        fc = float(np.sum(f[lo:hi] * p) / np.sum(p))
        peaks.append((float(smooth[i]), Peak(fc, float(a[lo:hi].max()))))
    peaks.sort(key=lambda x: -x[0])
    return [p for _, p in peaks[:n_max]]


def _mean_fsc(tel: Telemetry) -> tuple[np.ndarray, np.ndarray]:
    cams = tel.fsc
    base = max(cams, key=lambda c: c.samples)
    t0 = max(c.t_s[0] for c in cams)
    t1 = min(c.t_s[-1] for c in cams)
    t = base.t_s[(base.t_s >= t0) & (base.t_s <= t1)]
    acc = np.zeros((t.size, 2))
    for c in cams:
        xy = tel.fsc_arcsec(c.name)
        acc += np.stack([np.interp(t, c.t_s, xy[:, i]) for i in range(2)], axis=1)
    return t, acc / len(cams)


def fsc_gyro_lag(t_fsc: np.ndarray, fsc_arcsec: np.ndarray, t_gyro: np.ndarray,
                 gyro_angle_arcsec: np.ndarray, *, band_hz: tuple[float, float] = (0.5, 5.0),
                 max_lag_s: float = 1.0) -> tuple[float, dict[str, float], float]:
    """Lag of the FSC behind the gyro angle, s: (combined, per axis, correlation at peak)."""
    dt = float(np.median(np.diff(t_gyro)))
    t0, t1 = max(t_fsc[0], t_gyro[0]), min(t_fsc[-1], t_gyro[-1])
    if t1 - t0 < 10.0 * max_lag_s:
        raise TelemetryError(f"FSC and gyro overlap for only {t1 - t0:.2f} s; need at least "
                             f"{10 * max_lag_s:.0f} s for the lag estimate")
    grid = t0 + np.arange(int(np.floor((t1 - t0) / dt)) + 1) * dt
    sos = scipy.signal.butter(2, band_hz, btype="bandpass", fs=1.0 / dt, output="sos")
    max_k = int(np.ceil(max_lag_s / dt))
    total = np.zeros(2 * max_k + 1)
    per_axis = {}
    for i, ax in enumerate(AXES):
        a = scipy.signal.sosfiltfilt(sos, np.interp(grid, t_fsc, fsc_arcsec[:, i]))
        b = scipy.signal.sosfiltfilt(sos, np.interp(grid, t_gyro, gyro_angle_arcsec[:, i]))
        c = scipy.signal.correlate(a, b, mode="full", method="fft")
        lags = scipy.signal.correlation_lags(a.size, b.size, mode="full")
        sel = np.abs(lags) <= max_k
        c = c[sel] / (np.linalg.norm(a) * np.linalg.norm(b))
        total += c
        per_axis[ax] = _parabolic_peak(c, lags[sel]) * dt
    lag_k = _parabolic_peak(total, np.arange(-max_k, max_k + 1))
    return lag_k * dt, per_axis, float(total.max() / 2.0)


def _parabolic_peak(c: np.ndarray, lags: np.ndarray) -> float:
    k = int(np.argmax(c))
    if 0 < k < c.size - 1:
        y0, y1, y2 = c[k - 1], c[k], c[k + 1]
        den = y0 - 2 * y1 + y2
        off = 0.5 * (y0 - y2) / den if den != 0 else 0.0
        return float(lags[k] + off)
    return float(lags[k])


def analyze_telemetry(tel: Telemetry, *, min_peak_hz: float = 0.05, max_peak_hz: float = 2.0,
                      smooth_hz: float = 0.01, n_peaks: int = 5,
                      lag_band_hz: tuple[float, float] = (0.5, 5.0),
                      gyro_highpass_hz: float = 0.05) -> FlightAnalysis:
    """The paper's flight-data analysis of ``tel`` (needs at least one FSC)."""
    if not tel.fsc:
        raise TelemetryError("telemetry has no FSC sensor; the analysis needs at least one")
    flight = [s for s in tel.sensors if s.kind in ("fsc", "gyro")]   # not FSM bench kinds
    for s in flight:
        if s.samples < MIN_SAMPLES:
            raise TelemetryError(f"sensor {s.name} has {s.samples} samples over "
                                 f"{float(s.t_s[-1] - s.t_s[0]):.3g} s; the analysis needs at "
                                 f"least {MIN_SAMPLES} per sensor (a record of several "
                                 "pendulation periods, ideally minutes)")
    t_all0 = min(s.t_s[0] for s in flight)
    t_all1 = max(s.t_s[-1] for s in flight)
    out = {}
    for s in flight:
        ang = sensor_angle_arcsec(tel, s)
        dur = float(s.t_s[-1] - s.t_s[0])
        rate = (s.samples - 1) / dur
        spec = windowed_amplitude_spectrum(s.t_s, ang, rate)
        pk = {ax: find_peaks(spec, i, min_hz=min_peak_hz, max_hz=max_peak_hz,
                             smooth_hz=smooth_hz, n_max=n_peaks) for i, ax in enumerate(AXES)}
        if s.kind == "gyro":
            sos = scipy.signal.butter(2, gyro_highpass_hz, btype="highpass", fs=rate,
                                      output="sos")
            std = np.std(scipy.signal.sosfiltfilt(sos, ang, axis=0), axis=0)
        else:
            std = np.std(ang, axis=0)
        out[s.name] = SensorAnalysis(s.name, s.kind, s.samples, dur, float(rate),
                                     (float(std[0]), float(std[1])), pk, spec, s.t_s, ang)
    t_f, fsc_mean = _mean_fsc(tel)
    rate_f = (t_f.size - 1) / (t_f[-1] - t_f[0])
    spec_f = windowed_amplitude_spectrum(t_f, fsc_mean, rate_f)
    peaks = {ax: find_peaks(spec_f, i, min_hz=min_peak_hz, max_hz=max_peak_hz,
                            smooth_hz=smooth_hz, n_max=n_peaks) for i, ax in enumerate(AXES)}
    lag = corr = note = None
    lag_axis: dict[str, float] = {}
    if tel.gyros:
        g = out[tel.gyros[0].name]
        try:
            lag, lag_axis, corr = fsc_gyro_lag(t_f, fsc_mean, g.angle_t_s, g.angle_arcsec,
                                               band_hz=lag_band_hz)
        except TelemetryError as exc:  # too short a record: report, keep the other results
            note = f"not estimated: {exc}"
    return FlightAnalysis(duration_s=float(t_all1 - t_all0), sensors=out, peaks=peaks,
                          fsc_gyro_lag_s=lag, fsc_gyro_lag_axis_s=lag_axis,
                          fsc_gyro_correlation=corr, fsc_gyro_lag_note=note,
                          synthetic=tel.synthetic,
                          metadata=dict(tel.metadata))
