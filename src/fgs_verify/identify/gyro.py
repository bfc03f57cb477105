"""Gyro noise from a static record: overlapping Allan variance (IEEE Std 952-1997 Annex C).

The model (:mod:`fgs_verify.sensors.gyro`): measured rate = white noise (ARW N, arcsec/sqrt(s))
+ first-order Gauss-Markov bias (std sigma_b, correlation time T) + rate random walk (K,
arcsec/s/sqrt(s)). Its Allan variance, closed form::

    AVAR(tau) = N^2 / tau
              + (q T^2 / tau) [1 - (T / 2 tau)(3 - 4 e^(-tau/T) + e^(-2 tau/T))]
              + K^2 tau / 3,                                  q = 2 sigma_b^2 / T

The estimator: the rate is averaged over blocks of ``h`` ~ :data:`BLOCK_S` (a whole number of
samples; at 300 Hz, 30 samples; longer when the record holds more than :data:`MAX_BLOCKS`
blocks: 2 h at 300 Hz, 0.36 s), the overlapping Allan deviation of the block means
(``allantools.oadev``, cluster times h 2^j, at least :data:`MIN_CLUSTERS` clusters) of each
axis is taken and the two axes averaged (the model has one noise figure for both); N,
sigma_b, T (and K) are fitted by weighted least squares on log AVAR. The block averaging
loses nothing the model's parameters are seen in (at tau = 0.1 s the white noise is the
whole Allan variance of any gyro the model describes) and makes the estimator cheap enough
to repeat.

Intervals (95 %): the Allan points of one record are strongly correlated (overlapping
clusters, neighbouring tau), so the covariance of the least-squares fit is far too narrow
for sigma_b and T. They come instead from a parametric bootstrap (:mod:`.gyro_boot`): the
fitted model's block-mean record is simulated exactly (white + Ornstein-Uhlenbeck + random
walk, aggregated over each block in closed form) :data:`~.gyro_boot.REPLICATES` times with
a fixed seed, the same estimator is applied, and the interval is the union of the basic
and the percentile bootstrap intervals on the log scale (:mod:`.gyro_boot`). A static
record taken on the ground also senses the Earth's rotation: a constant, which the Allan
variance does not see.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from ..units import (arw_deg_per_sqrt_h_to_arcsec_per_sqrt_s, deg_per_h_to_arcsec_per_s,
                     rrw_deg_per_h_per_sqrt_h_to_arcsec_per_s_per_sqrt_s)
from .result import IdentificationError, Identified

#: Fewest samples of a static record, and the fewest clusters at the longest tau used.
MIN_SAMPLES = 1000
MIN_CLUSTERS = 4
#: Target block length of the averaged record, s (whole samples; 1 sample when slower).
BLOCK_S = 0.1
#: Fewest blocks the Allan analysis needs, and the most (longer records average longer
#: blocks: the bootstrap's cost is the block count).
MIN_BLOCKS = 200
MAX_BLOCKS = 20000
#: Bootstrap replicates of the free fit that bound K when K = 0 is kept.
K_REPLICATES = 40
#: chi^2(1) 95 % quantile: the rate random walk is kept when it lowers chi^2 by more.
CHI2_1_95 = 3.841458820694124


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
class AllanPoints:
    """The Allan points of a record: block length ``h_s``, cluster sizes ``ms`` (in blocks),
    ``tau_s`` = ms h, the mean AVAR of x and y, their ``edf`` (both axes) and the block
    count."""

    h_s: float
    ms: np.ndarray
    tau_s: np.ndarray
    avar: np.ndarray
    edf: np.ndarray
    blocks: int


@dataclass(frozen=True)
class AllanFit:
    """Fitted (N, sigma_b, T, K) in arcsec/sqrt(s), arcsec/s, s, arcsec/s/sqrt(s); their
    95 % intervals; the Allan points, the fit's reduced chi^2, whether K was fitted
    (``rrw_free``) and the bootstrap figures (replicates used, failed)."""

    values: tuple[float, float, float, float]
    intervals: tuple[tuple[float, float], ...]
    points: AllanPoints
    reduced_chi2: float
    rrw_free: bool
    replicates: int = 0
    failed_replicates: int = 0

    @property
    def tau_s(self) -> np.ndarray:
        return self.points.tau_s


def block_means(t_s: np.ndarray, rate: np.ndarray, path="") -> tuple[float, np.ndarray]:
    """(h_s, block means (B, 2)) of a uniform static record ``rate`` (K, 2) (module
    docstring); raises :class:`IdentificationError` naming ``path`` when unusable."""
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
    m0 = max(1, round(BLOCK_S * rate_hz), -(-k // MAX_BLOCKS))
    nb = k // m0
    if nb < MIN_BLOCKS:
        m0 = max(1, k // MIN_BLOCKS)
        nb = k // m0
    y = np.asarray(rate[:nb * m0], dtype=float).reshape(nb, m0, 2).mean(axis=1)
    return m0 / rate_hz, y


def cluster_sizes(blocks: int) -> np.ndarray:
    """Octave cluster sizes 1, 2, 4, ... with at least :data:`MIN_CLUSTERS` clusters."""
    m_max = blocks // (MIN_CLUSTERS + 1)
    ms = 2 ** np.arange(0, int(math.log2(max(m_max, 1))) + 1)
    return ms[ms <= max(m_max, 1)].astype(int)


def points_of(h_s: float, y: np.ndarray) -> AllanPoints:
    """Allan points of block means ``y`` (B, 2) by ``allantools.oadev`` (module docstring)."""
    from .result import optional_module

    allantools = optional_module("allantools")

    nb = y.shape[0]
    ms = cluster_sizes(nb)
    taus = ms * h_s
    av = []
    for i in range(2):
        tau_out, adev, _, _ = allantools.oadev(y[:, i], rate=1.0 / h_s, data_type="freq",
                                               taus=taus)
        if tau_out.size != taus.size:
            av.append(np.interp(taus, tau_out, adev ** 2))
        else:
            av.append(adev ** 2)
    edf = 2.0 * np.maximum(nb / ms - 1.0, 1.0)
    return AllanPoints(h_s, ms, taus, 0.5 * (av[0] + av[1]), edf, nb)


def allan_points(t_s: np.ndarray, rate: np.ndarray, path="") -> AllanPoints:
    """The Allan points of a static record ``rate`` (K, 2) at times ``t_s`` (K,)."""
    return points_of(*block_means(t_s, rate, path))


def fit_allan(t_s: np.ndarray, rate: np.ndarray, path="", *, replicates: int | None = None,
              seed: int = 0) -> AllanFit:
    """Fit the model's Allan variance to a static record, intervals by the parametric
    bootstrap (module docstring; ``replicates`` None: the default count, 0: none, the
    intervals then collapse to the value).

    Over one record a Gauss-Markov bias of long correlation time and a rate random walk
    look alike at long tau; the model's bias model (Gauss-Markov, K = 0) is kept unless the
    rate random walk lowers chi^2 by more than its 95 % chi^2(1) quantile; K's interval is
    then [0, the upper bound of the free fit's bootstrap]."""
    from .gyro_boot import REPLICATES, bootstrap_intervals

    pts = allan_points(t_s, rate, path)
    _check_points(pts, path)
    gm = fit_points(pts, fix_rrw_zero=True, path=path)
    free = fit_points(pts, fix_rrw_zero=False, path=path)
    dof = max(1, pts.tau_s.size - 4)
    keep_gm = (gm[1] - free[1]) * dof / max(free[1], 1.0) < CHI2_1_95
    x, chi2 = gm if keep_gm else free
    values = _values(x, fix_rrw_zero=keep_gm, pts=pts)
    b = REPLICATES if replicates is None else replicates
    ints, failed = bootstrap_intervals(pts, values, rrw_free=not keep_gm, replicates=b,
                                       seed=seed, fit_points=fit_points, scales=_scales)
    if keep_gm:          # K = 0 kept: its upper bound from the free fit's bootstrap
        free_vals = _values(free[0], fix_rrw_zero=False, pts=pts)
        k_ints, _ = bootstrap_intervals(pts, free_vals, rrw_free=True,
                                        replicates=min(b, K_REPLICATES), seed=seed + 1,
                                        fit_points=fit_points, scales=_scales)
        ints = ints[:3] + ((0.0, max(k_ints[3][1], free_vals[3])),)
    return AllanFit(values, ints, pts, float(chi2), not keep_gm, b, failed)


def _check_points(pts: AllanPoints, path) -> None:
    if not np.all(np.isfinite(pts.avar)) or np.all(pts.avar <= 0):
        raise IdentificationError(f"{path}: the gyro record is constant or not finite; the "
                                  "Allan variance cannot inform the noise")
    if pts.tau_s.size < 5:
        raise IdentificationError(f"{path}: only {pts.tau_s.size} Allan cluster times; the "
                                  "record is too short to separate white noise and bias")


def _scales(pts: AllanPoints) -> tuple[float, float]:
    """(N start, K scale) of the log-parameterisation."""
    n0 = math.sqrt(max(pts.avar[0] * pts.tau_s[0], 1e-30))
    k_scale = math.sqrt(3.0 * max(pts.avar[-1], 1e-30) / float(pts.tau_s[-1]))
    return n0, k_scale


def _bounds(pts: AllanPoints) -> tuple[np.ndarray, np.ndarray]:
    # T below a few shortest cluster times is white noise to the Allan variance, above ten
    # record lengths a rate random walk: bounded to where it can be told apart
    span = float(pts.tau_s[-1])
    lo = np.array([*np.log([1e-12, 1e-12, 4.0 * float(pts.tau_s[0])]), 0.0])
    hi = np.array([*np.log([1e6, 1e6, 10.0 * span]), 10.0])
    return lo, hi


def _residual(pts: AllanPoints, avar: np.ndarray, fix_rrw_zero: bool):
    w = np.sqrt(pts.edf / 2.0)                   # 1 / relative std of each AVAR point
    _, k_scale = _scales(pts)
    tau = pts.tau_s

    def resid(x):
        n, sb, tc = np.exp(x[:3])
        m = avar_model(tau, n, sb, tc, 0.0 if fix_rrw_zero else x[3] * k_scale)
        return w * np.log(np.maximum(m, 1e-300) / avar)
    return resid


def fit_points(pts: AllanPoints, *, fix_rrw_zero: bool, path="", avar: np.ndarray | None = None,
               start: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """(log-parameters x = (log N, log sigma_b, log T, K / k_scale), reduced chi^2) of the
    weighted fit to ``avar`` (default the record's); several starts unless ``start`` is
    given (the bootstrap starts from the record's fit)."""
    avar = pts.avar if avar is None else avar
    resid = _residual(pts, avar, fix_rrw_zero)
    lo, hi = _bounds(pts)
    n0, _ = _scales(pts)
    span = float(pts.tau_s[-1])
    sb0 = math.sqrt(max(float(np.max(avar)), 1e-30))
    if start is not None:        # the bootstrap: Levenberg-Marquardt from the record's
        # fit (fast), on the parameters clipped to the bounds (flat beyond them)
        sol = scipy.optimize.least_squares(lambda x: resid(np.clip(x, lo, hi)), start,
                                           method="lm", max_nfev=400)
        if not np.all(np.isfinite(sol.x)):
            raise IdentificationError(f"{path}: the Allan fit did not converge")
        dof = max(1, pts.tau_s.size - 4)
        return np.clip(sol.x, lo, hi), float(2.0 * sol.cost / dof)
    else:
        base = np.array([math.log(n0), math.log(max(sb0 * 0.1, 1e-9)), 0.0, 0.0])
        starts = []
        for tc0, k0 in ((span / 100.0, 0.0), (span / 10.0, 0.0), (span / 2.0, 0.0),
                        (span / 10.0, 0.3), (span, 0.3)):       # T is not convex
            s = base.copy()
            s[2], s[3] = math.log(max(tc0, 8.0 * float(pts.tau_s[0]))), k0
            starts.append(s)
    best = None
    for s in starts:
        s = np.clip(s, lo + 1e-6, hi - 1e-6)
        sol = scipy.optimize.least_squares(resid, s, bounds=(lo, hi), max_nfev=2000)
        if best is None or sol.cost < best.cost:
            best = sol
    if not best.success or not np.all(np.isfinite(best.x)):
        raise IdentificationError(f"{path}: the Allan fit did not converge ({best.message})")
    dof = max(1, pts.tau_s.size - 4)
    return best.x, float(2.0 * best.cost / dof)


def _values(x: np.ndarray, *, fix_rrw_zero: bool, pts: AllanPoints
            ) -> tuple[float, float, float, float]:
    _, k_scale = _scales(pts)
    n, sb, tc = (float(v) for v in np.exp(x[:3]))
    return n, sb, tc, 0.0 if fix_rrw_zero else float(x[3] * k_scale)


def gyro_parameters(fit: AllanFit, record_s: float) -> list[Identified]:
    """The fit at the model's ``sensors.gyro.*`` paths, in the model's datasheet units.

    A Gauss-Markov correlation time longer than a third of the record, or an interval
    spanning more than a factor 100, is poorly determined: ``quality.determined`` is
    ``no``."""
    arc_n = arw_deg_per_sqrt_h_to_arcsec_per_sqrt_s(1.0)
    arc_b = deg_per_h_to_arcsec_per_s(1.0)
    arc_k = rrw_deg_per_h_per_sqrt_h_to_arcsec_per_s_per_sqrt_s(1.0)
    q = {"reduced_chi2": round(fit.reduced_chi2, 4), "allan_points": int(fit.tau_s.size),
         "tau_min_s": float(fit.tau_s[0]), "tau_max_s": float(fit.tau_s[-1]),
         "bootstrap_replicates": fit.replicates,
         "bootstrap_failed_replicates": fit.failed_replicates,
         "rate_random_walk_fitted": "yes" if fit.rrw_free else "no"}
    m = ("overlapping Allan variance (allantools.oadev) of block means (h = tau_min_s), "
         "weighted fit "
         "of N, sigma_b, T (K when it lowers chi^2 significantly); 95 % intervals: union of "
         "the basic and percentile parametric-bootstrap intervals on the log scale "
         f"({fit.replicates} simulated records; widened for coverage)")
    n, sb, tc, k = fit.values
    (n_lo, n_hi), (b_lo, b_hi), (t_lo, t_hi), (k_lo, k_hi) = fit.intervals
    tq = dict(q, determined="yes" if tc < record_s / 3.0 and t_hi < 100 * max(t_lo, 1e-300)
              else "no")
    return [
        Identified("sensors.gyro.arw_deg_per_sqrt_h", n / arc_n, "deg/sqrt(h)",
                   (n_lo / arc_n, n_hi / arc_n), m, q),
        Identified("sensors.gyro.bias_instability_deg_per_h", sb / arc_b, "deg/h",
                   (b_lo / arc_b, b_hi / arc_b), m, q),
        Identified("sensors.gyro.bias_correlation_time_s", tc, "s", (t_lo, t_hi), m, tq),
        Identified("sensors.gyro.rate_random_walk_deg_per_h_per_sqrt_h", k / arc_k,
                   "deg/h/sqrt(h)", (k_lo / arc_k, k_hi / arc_k), m, q),
    ]


__all__ = ["AllanFit", "AllanPoints", "allan_points", "avar_model", "block_means",
           "cluster_sizes", "fit_allan", "fit_points", "gyro_parameters", "points_of"]
