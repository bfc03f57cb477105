"""FSC parameters from flight records: frame-rate distribution, centroid noise, latency.

* Frame rate: the periods between delivery time stamps of the first FSC. The model draws
  each period from a Beta law scaled to [1/max_rate, 1/min_rate] with mean 1/mean_rate:
  mean_rate = 1 / mean period, min/max rate = 1 / the longest / shortest period seen,
  ``period_concentration`` alpha + beta = m (1 - m) / v - 1 by moments of the scaled period
  (mean m, variance v). Intervals: the mean period's standard error; the concentration's by
  the delta method on the sample variance (chi-square, n - 1 dof).
* Centroid noise (two cameras that share the frame schedule and the true centroid): the
  variance of FSC1 - FSC2 is 2 sigma^2 + 2 q^2 / 12 (each camera's quantisation error,
  uniform over the step q = quantum_px * pixel scale, Sheppard's correction), so
  sigma^2 = var / 2 - q^2 / 12 per axis, the two axes pooled; chi-square interval.
* Latency: the lag of the mean FSC behind the integrated gyro
  (:func:`fgs_verify.disturbance.analysis.fsc_gyro_lag`) is exposure / 2 + latency; the
  exposure is the base model's (a frame's exposure is not in the telemetry). Interval from
  the scatter of the lag over four quarters of the record (Student t, 3 dof).
"""

from __future__ import annotations

import numpy as np
import scipy.stats

from ..disturbance.analysis import _mean_fsc, fsc_gyro_lag, sensor_angle_arcsec
from ..disturbance.telemetry_model import Telemetry
from ..spec.sensors import FscSpec
from .result import Identified, IdentificationError, normal_interval
import itertools

#: Fewest frames of an FSC record for its rate distribution and noise.
MIN_FRAMES = 50


def frame_rate_parameters(path, tel: Telemetry, base: FscSpec) -> list[Identified]:
    cam = tel.fsc[0]
    if cam.samples < MIN_FRAMES:
        raise IdentificationError(f"{path}: {cam.name} has {cam.samples} frames; the frame-rate "
                                  f"distribution needs at least {MIN_FRAMES}")
    per = np.diff(cam.t_s)
    n = per.size
    t_mean, sd = float(per.mean()), float(per.std(ddof=1))
    se = sd / np.sqrt(n)
    t_lo, t_hi = float(per.min()), float(per.max())
    q = {"frames": int(cam.samples), "period_mean_ms": t_mean * 1e3,
         "period_std_ms": sd * 1e3}
    m = "frame-period statistics of the FSC delivery time stamps"
    out = [Identified("sensors.fsc.mean_rate_hz", 1.0 / t_mean, "Hz",
                      (1.0 / (t_mean + 1.96 * se), 1.0 / (t_mean - 1.96 * se)), m, q)]
    # The support of the period law: the base model's rate limits (the camera's configured
    # 10-20 Hz), unless frames fall outside them. The extremes of a Beta sample estimate
    # the support poorly (its density vanishes at the ends), so they only widen it.
    a, b = 1.0 / base.max_rate_hz, 1.0 / base.min_rate_hz
    q["shortest_period_ms"], q["longest_period_ms"] = t_lo * 1e3, t_hi * 1e3
    if t_lo < a or t_hi > b:
        a, b = min(a, t_lo), max(b, t_hi)
        out += [Identified("sensors.fsc.min_rate_hz", 1.0 / b, "Hz", (1.0 / b, 1.0 / b), m, q,
                           note="the longest period seen (outside the base model's range)"),
                Identified("sensors.fsc.max_rate_hz", 1.0 / a, "Hz", (1.0 / a, 1.0 / a), m, q,
                           note="the shortest period seen (outside the base model's range)")]
    if t_hi > t_lo * (1.0 + 1e-9) and b > a:
        x = (per - a) / (b - a)
        mm, v = float(x.mean()), float(x.var(ddof=1))
        conc = mm * (1 - mm) / v - 1.0
        chi = scipy.stats.chi2.ppf([0.975, 0.025], n - 1) / (n - 1)
        c_lo, c_hi = sorted(mm * (1 - mm) / (v / c) - 1.0 for c in chi)
        if conc > 0:
            out.append(Identified("sensors.fsc.period_concentration", float(conc), "",
                                  (max(0.01, float(c_lo)), float(c_hi)),
                                  "moments of the frame period scaled to the rate limits "
                                  "(Beta law), chi-square on the variance", q))
    return out


def centroid_noise_parameters(path, tel: Telemetry, base: FscSpec) -> list[Identified]:
    if len(tel.fsc) < 2:
        return []
    a, b = tel.fsc[0], tel.fsc[1]
    if a.samples != b.samples or np.max(np.abs(a.t_s - b.t_s)) > 1e-6:
        raise IdentificationError(f"{path}: {a.name} and {b.name} do not share their frame "
                                  "time stamps; the centroid noise needs simultaneous frames")
    d = tel.fsc_arcsec(a.name) - tel.fsc_arcsec(b.name)
    n = d.shape[0]
    var = float(np.mean(np.var(d, axis=0, ddof=1)))      # per axis, pooled
    qa = base.quantum_px * float(tel.pixel_scale_arcsec_per_px)
    s2 = var / 2.0 - qa * qa / 12.0
    if not s2 > 0:
        raise IdentificationError(f"{path}: the {a.name} - {b.name} difference is within the "
                                  "quantisation step; it cannot inform the centroid noise")
    dof = 2 * (n - 1)
    lo_c, hi_c = scipy.stats.chi2.ppf([0.975, 0.025], dof) / dof
    q = {"frames": int(n), "difference_std_arcsec": float(np.sqrt(var)),
         "quantum_arcsec": qa}
    m = "variance of FSC1 - FSC2 / 2 minus the quantisation variance q^2/12, chi-square"
    ints = (float(np.sqrt(max(var / lo_c / 2 - qa * qa / 12, 0.0))),
            float(np.sqrt(var / hi_c / 2 - qa * qa / 12)))
    return [Identified(f"sensors.fsc.cameras.{i}.centroid_noise_arcsec", float(np.sqrt(s2)),
                       "arcsec", ints, m, q) for i in range(min(2, len(base.cameras)))]


def latency_parameters(path, tel: Telemetry, base: FscSpec) -> list[Identified]:
    if not tel.gyros:
        return []
    t_f, fsc = _mean_fsc(tel)
    g = tel.gyros[0]
    ang = sensor_angle_arcsec(tel, g)
    try:
        lag, _, corr = fsc_gyro_lag(t_f, fsc, g.t_s, ang)
        quarters = []
        edges = np.linspace(t_f[0], t_f[-1], 5)
        for lo, hi in itertools.pairwise(edges):
            sf = (t_f >= lo) & (t_f <= hi)
            sg = (g.t_s >= lo) & (g.t_s <= hi)
            quarters.append(fsc_gyro_lag(t_f[sf], fsc[sf], g.t_s[sg], ang[sg])[0])
    except Exception as exc:   # TelemetryError (too short) or a degenerate correlation
        raise IdentificationError(f"{path}: the FSC latency cannot be estimated: {exc}") from None
    sd = float(np.std(quarters, ddof=1)) / 2.0 * scipy.stats.t.ppf(0.975, 3) / 1.959963984540054
    latency = lag - 0.5 * base.exposure_s
    q = {"lag_s": lag, "correlation": round(corr, 4), "quarter_lags_s": str(
        [round(v, 5) for v in quarters])}
    return [Identified("sensors.fsc.latency_s", float(latency), "s",
                       normal_interval(latency, sd, 0.0, 1.0),
                       "FSC-gyro cross-correlation lag minus exposure/2 (base model's "
                       "exposure_s)", q)]


def fsc_parameters(path, tel: Telemetry, base: FscSpec) -> list[Identified]:
    """Every FSC parameter the record informs (see module)."""
    return (frame_rate_parameters(path, tel, base) + centroid_noise_parameters(path, tel, base)
            + latency_parameters(path, tel, base))


__all__ = ["fsc_parameters"]
