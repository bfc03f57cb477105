"""Gyro noise from a static record: overlapping Allan variance (IEEE Std 952-1997 Annex C).

The model (:mod:`fgs_verify.sensors.gyro`): measured rate = white noise (ARW N, arcsec/sqrt(s))
+ first-order Gauss-Markov bias (std sigma_b, correlation time T) + rate random walk (K,
arcsec/s/sqrt(s)). Its Allan variance, closed form::

    AVAR(tau) = N^2 / tau
              + (q T^2 / tau) [1 - (T / 2 tau)(3 - 4 e^(-tau/T) + e^(-2 tau/T))],  q = 2 sigma_b^2 / T
              + K^2 tau / 3

The overlapping Allan deviation of each axis is ``allantools.oadev`` at octave-spaced
cluster times; the two axes are averaged (the model has one noise figure for both). The
four parameters are fitted by weighted least squares on log AVAR, each point weighted by its
equivalent degrees of freedom (relative std of AVAR ~ sqrt(2 / edf), edf ~ (n/m - 1) per axis,
so 2 (n/m - 1) for both); 95 % intervals from the fit covariance. A static record taken on
the ground also senses the Earth's rotation: it is a constant, which the Allan variance does
not see.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from ..units import (arw_deg_per_sqrt_h_to_arcsec_per_sqrt_s, deg_per_h_to_arcsec_per_s,
                     rrw_deg_per_h_per_sqrt_h_to_arcsec_per_s_per_sqrt_s)
from .result import Identified, IdentificationError

#: Fewest samples of a static record, and the fewest clusters at the longest tau used.
MIN_SAMPLES = 1000
MIN_CLUSTERS = 4


def avar_model(tau: np.ndarray, n_arw: float, sigma_b: float, t_c: float, k_rrw: float
               ) -> np.ndarray:
    """Closed-form Allan variance (module docstring), (arcsec/s)^2; tau (T,), s."""
    tau = np.asarray(tau, dtype=float)
    q = 2.0 * sigma_b ** 2 / t_c
    r = t_c / tau
    gm = (q * t_c ** 2 / tau) * (1.0 - 0.5 * r * (3.0 - 4.0 * np.exp(-tau / t_c)
                                                  + np.exp(-2.0 * tau / t_c)))
    return n_arw ** 2 / tau + gm + k_rrw ** 2 * tau / 3.0


@dataclass(frozen=True)
class AllanFit:
    """Fitted (N, sigma_b, T, K) in arcsec/sqrt(s), arcsec/s, s, arcsec/s/sqrt(s); their
    95 % intervals; the Allan points (tau_s, avar, edf) and the fit's reduced chi^2."""

    values: tuple[float, float, float, float]
    intervals: tuple[tuple[float, float], ...]
    tau_s: np.ndarray
    avar: np.ndarray
    edf: np.ndarray
    reduced_chi2: float


def allan_points(t_s: np.ndarray, rate: np.ndarray, path="") -> tuple[float, np.ndarray,
                                                                      np.ndarray, np.ndarray]:
    """(rate_hz, tau_s, mean AVAR of x and y, edf) of a static record ``rate`` (K, 2)."""
    import allantools

    k = t_s.size
    if k < MIN_SAMPLES:
        raise IdentificationError(f"{path}: the gyro record has {k} samples; the Allan "
                                  f"analysis needs at least {MIN_SAMPLES}")
    rate_hz = (k - 1) / float(t_s[-1] - t_s[0])
    d = np.diff(t_s)
    if np.max(np.abs(d * rate_hz - 1.0)) > 0.01:
        raise IdentificationError(f"{path}: the gyro time stamps are not uniform (steps "
                                  f"{d.min():.6g} to {d.max():.6g} s); the Allan variance needs "
                                  "a fixed-rate record")
    m_max = k // (MIN_CLUSTERS + 1)
    ms = np.unique(np.round(2.0 ** np.arange(0, math.log2(max(m_max, 1)) + 1e-9, 0.5)))
    ms = ms[ms <= m_max].astype(int)
    taus = ms / rate_hz
    av = []
    for i in range(2):
        tau_out, adev, _, _ = allantools.oadev(np.asarray(rate[:, i], dtype=float),
                                               rate=rate_hz, data_type="freq", taus=taus)
        av.append(np.interp(taus, tau_out, adev ** 2))
    avar = 0.5 * (av[0] + av[1])
    edf = 2.0 * np.maximum(k / ms - 1.0, 1.0)
    return rate_hz, taus, avar, edf


def fit_allan(t_s: np.ndarray, rate: np.ndarray, path="") -> AllanFit:
    """Fit the model's Allan variance to a static record (module docstring).

    Over one record a Gauss-Markov bias of long correlation time and a rate random walk
    look alike at long tau; the model's bias model (Gauss-Markov, K = 0) is kept unless the
    rate random walk lowers chi^2 by more than its 95 % chi^2(1) quantile (3.84); K's
    interval then runs from 0 to the upper bound of the free fit."""
    pts = allan_points(t_s, rate, path)
    free = _fit_points(*pts, path=path, fix_rrw_zero=False)
    gm = _fit_points(*pts, path=path, fix_rrw_zero=True)
    dof = max(1, pts[1].size - 4)
    if (gm.reduced_chi2 - free.reduced_chi2) * dof / max(free.reduced_chi2, 1.0) < 3.84:
        ints = gm.intervals[:3] + ((0.0, max(free.intervals[3][1], free.values[3])),)
        return AllanFit(gm.values, ints, gm.tau_s, gm.avar, gm.edf, gm.reduced_chi2)
    return free


def _fit_points(rate_hz, tau, avar, edf, *, path, fix_rrw_zero: bool) -> AllanFit:
    if not np.all(np.isfinite(avar)) or np.all(avar <= 0):
        raise IdentificationError(f"{path}: the gyro record is constant or not finite; the "
                                  "Allan variance cannot inform the noise")
    w = np.sqrt(edf / 2.0)                   # 1 / relative std of each AVAR point
    n0 = math.sqrt(max(avar[0] * tau[0], 1e-30))
    span = float(tau[-1])
    sb0 = math.sqrt(max(np.max(avar) , 1e-30))
    k_scale = math.sqrt(3.0 * max(avar[-1], 1e-30) / span)   # K that alone makes the last point
    x0 = np.array([*np.log([n0, max(sb0 * 0.1, 1e-9), max(span / 10.0, 1.0 / rate_hz)]), 0.01])

    def model(x):
        n, sb, tc = np.exp(x[:3])
        return avar_model(tau, n, sb, tc, 0.0 if fix_rrw_zero else x[3] * k_scale)

    def resid(x):
        return w * np.log(np.maximum(model(x), 1e-300) / avar)

    # T below a few shortest cluster times is white noise to the Allan variance, above ten
    # record lengths a rate random walk: bounded to where it can be told apart
    lo = np.array([*np.log([1e-12, 1e-12, 4.0 * float(tau[0])]), 0.0])
    hi = np.array([*np.log([1e6, 1e6, 10.0 * span]), 10.0])
    best = None
    for tc0, k0 in ((span / 100.0, 0.0), (span / 10.0, 0.0), (span / 2.0, 0.0),
                    (span / 10.0, 0.3), (span, 0.3)):       # a few starts: T is not convex
        x_start = x0.copy()
        x_start[2] = math.log(max(tc0, 8.0 * float(tau[0])))
        x_start[3] = k0
        x_start = np.clip(x_start, lo + 1e-6, hi - 1e-6)
        sol = scipy.optimize.least_squares(resid, x_start, bounds=(lo, hi), max_nfev=2000)
        if best is None or sol.cost < best.cost:
            best = sol
    if not best.success:
        raise IdentificationError(f"{path}: the Allan fit did not converge ({best.message})")
    x = best.x
    jac = best.jac
    dof = max(1, tau.size - 4)
    chi2 = 2.0 * best.cost / dof
    try:
        cov = np.linalg.pinv(jac.T @ jac) * max(chi2, 1.0)
    except np.linalg.LinAlgError:
        raise IdentificationError(f"{path}: the Allan fit is singular") from None
    sd = np.sqrt(np.maximum(np.diag(cov), 0.0))
    vals = np.exp(x[:3])
    z = 1.959963984540054
    ints = tuple((float(np.exp(x[i] - z * sd[i])), float(np.exp(x[i] + z * sd[i])))
                 for i in range(3))
    k = 0.0 if fix_rrw_zero else float(x[3] * k_scale)
    ints += ((max(0.0, k - z * sd[3] * k_scale), k + z * sd[3] * k_scale),)
    values = (float(vals[0]), float(vals[1]), float(vals[2]), k)
    return AllanFit(values, ints, tau, avar, edf, float(chi2))


def gyro_parameters(fit: AllanFit, record_s: float) -> list[Identified]:
    """The fit at the model's ``sensors.gyro.*`` paths, in the model's datasheet units.

    A Gauss-Markov correlation time longer than a third of the record, or a bias std or rate
    random walk whose interval reaches zero within a factor 1e3, is poorly determined: the
    interval says so and ``quality.determined`` is ``no``."""
    arc_n = arw_deg_per_sqrt_h_to_arcsec_per_sqrt_s(1.0)
    arc_b = deg_per_h_to_arcsec_per_s(1.0)
    arc_k = rrw_deg_per_h_per_sqrt_h_to_arcsec_per_s_per_sqrt_s(1.0)
    q = {"reduced_chi2": round(fit.reduced_chi2, 4), "allan_points": int(fit.tau_s.size),
         "tau_max_s": float(fit.tau_s[-1])}
    m = "overlapping Allan variance (allantools.oadev), weighted fit of N, sigma_b, T, K"
    n, sb, tc, k = fit.values
    (n_lo, n_hi), (b_lo, b_hi), (t_lo, t_hi), (k_lo, k_hi) = fit.intervals
    tq = dict(q, determined="yes" if tc < record_s / 3.0 and t_hi / t_lo < 100 else "no")
    return [
        Identified("sensors.gyro.arw_deg_per_sqrt_h", n / arc_n, "deg/sqrt(h)",
                   (n_lo / arc_n, n_hi / arc_n), m, q),
        Identified("sensors.gyro.bias_instability_deg_per_h", sb / arc_b, "deg/h",
                   (b_lo / arc_b, b_hi / arc_b), m, q),
        Identified("sensors.gyro.bias_correlation_time_s", tc, "s", (t_lo, t_hi), m, tq),
        Identified("sensors.gyro.rate_random_walk_deg_per_h_per_sqrt_h", k / arc_k,
                   "deg/h/sqrt(h)", (k_lo / arc_k, k_hi / arc_k), m, q),
    ]


__all__ = ["AllanFit", "allan_points", "avar_model", "fit_allan", "gyro_parameters"]
