"""Parametric bootstrap of the gyro Allan fit (:mod:`.gyro`): exact block-mean records.

The fitted model's record, averaged over blocks of ``h`` seconds, is simulated exactly (the
continuous model the closed-form Allan variance describes), per axis and block k:

* white rate noise of density N: block mean N / sqrt(h) e_k;
* Ornstein-Uhlenbeck bias (std sigma, time T, phi = e^(-h/T), q = 2 sigma^2 / T): the state
  g_{k+1} = phi g_k + eps1_k and the block mean A_k = g_k T (1 - phi) / h + eps2_k, with
  Var eps1 = sigma^2 (1 - phi^2), Var (h eps2) = q T^3 [x - 2(1 - e^-x) + (1 - e^-2x)/2],
  Cov(eps1, h eps2) = q T^2 [(1 - e^-x) - (1 - e^-2x)/2], x = h / T; g_0 ~ N(0, sigma^2);
* rate random walk K: the walk r_{k+1} = r_k + K sqrt(h) z_k, the block mean
  (r_k + r_{k+1}) / 2 + K sqrt(h / 12) z'_k.

Each replicate's Allan points are the overlapping Allan variance of its block means (the
formula of ``allantools.oadev``, vectorised over replicates: the tests check it against
allantools), fitted like the record from the record's estimate. Interval: the union of the basic
bootstrap interval on the log scale, exp(2 log v - q_0.975*, 2 log v - q_0.025*) (it
corrects the estimator's bias) and the percentile interval exp(q_0.025*, q_0.975*) (right
where the estimate sits at a bound of T and the basic one is reflected off it): a widening
chosen for coverage, measured over seeds in ``tests/test_identify_coverage.py``; for K on
the linear scale, clipped at 0. Fixed seed: the same record gives the same intervals.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.signal

from .result import IdentificationError

#: Bootstrap replicates (simulated records) per fit, and the replicates simulated at once.
REPLICATES = 100
CHUNK = 20


def simulate_block_means(values, h_s: float, blocks: int, rng: np.random.Generator,
                         replicates: int) -> np.ndarray:
    """(R, B, 2) block means of ``replicates`` records of the model ``values`` = (N,
    sigma_b, T, K) (module docstring), arcsec/s."""
    n_arw, sb, tc, k_rrw = values
    shape = (replicates, blocks, 2)
    y = (n_arw / math.sqrt(h_s)) * rng.standard_normal(shape)
    if sb > 0:
        x = h_s / tc
        phi = math.exp(-x)
        e1, e2 = -math.expm1(-x), -math.expm1(-2.0 * x)
        q = 2.0 * sb * sb / tc
        v1 = sb * sb * e2
        v2 = q * tc ** 3 * (x - 2.0 * e1 + 0.5 * e2) / (h_s * h_s)
        c12 = q * tc * tc * (e1 - 0.5 * e2) / h_s
        s1 = math.sqrt(v1)
        a = c12 / s1
        s2 = math.sqrt(max(v2 - a * a, 0.0))
        z1 = rng.standard_normal(shape)
        z2 = rng.standard_normal(shape)
        drive = s1 * z1
        drive[:, 0, :] = sb * z1[:, 0, :]                 # g_0 ~ N(0, sigma^2)
        # g_k for k = 0..B-1: g_0 = drive_0, g_k = phi g_{k-1} + eps1_{k-1}
        g = scipy.signal.lfilter([1.0], [1.0, -phi], drive, axis=1)
        eps1_next = np.concatenate([z1[:, 1:, :], rng.standard_normal((replicates, 1, 2))],
                                   axis=1)       # the eps1 that drives g_{k+1}
        y += g * (tc * e1 / h_s) + a * eps1_next + s2 * z2
    if k_rrw > 0:
        steps = k_rrw * math.sqrt(h_s) * rng.standard_normal(shape)
        r = np.cumsum(steps, axis=1) - steps              # r_k, r_0 = 0
        y += r + 0.5 * steps + k_rrw * math.sqrt(h_s / 12.0) * rng.standard_normal(shape)
    return y


def oavar_of_block_means(y: np.ndarray, h_s: float, ms: np.ndarray) -> np.ndarray:
    """(R, M) overlapping Allan variance, axes averaged, of block means ``y`` (R, B, 2) at
    cluster sizes ``ms`` (the formula of ``allantools.oadev`` for frequency data)."""
    yc = y - y.mean(axis=1, keepdims=True)
    x = np.concatenate([np.zeros((y.shape[0], 1, 2)), np.cumsum(yc, axis=1) * h_s], axis=1)
    out = np.empty((y.shape[0], len(ms)))
    for j, m in enumerate(ms):
        m = int(m)
        d = x[:, 2 * m:] - 2.0 * x[:, m:-m] + x[:, :-2 * m]
        n = d.shape[1]
        out[:, j] = np.mean(np.sum(d * d, axis=1) / (2.0 * n) / (m * h_s) ** 2, axis=1)
    return out


def bootstrap_intervals(pts, values, *, rrw_free: bool, replicates: int, seed: int,
                        fit_points, scales) -> tuple[tuple[tuple[float, float], ...], int]:
    """(95 % intervals of (N, sigma_b, T, K), failed replicates) of the fit ``values`` to
    the Allan points ``pts`` (module docstring); ``replicates`` 0: point intervals.
    ``fit_points`` / ``scales``: :func:`.gyro.fit_points` and :func:`.gyro._scales` (handed
    over so that this module does not import the one that calls it)."""
    if replicates <= 0:
        return tuple((v, v) for v in values), 0
    rng = np.random.default_rng(np.random.SeedSequence([seed, 952]))
    n0, sb0, tc0, k0 = values
    _, k_scale = scales(pts)
    start = np.array([math.log(n0), math.log(max(sb0, 1e-12)), math.log(tc0),
                      k0 / k_scale])
    est, failed = [], 0
    done = 0
    while done < replicates:
        r = min(CHUNK, replicates - done)
        av = oavar_of_block_means(simulate_block_means(values, pts.h_s, pts.blocks, rng, r),
                                  pts.h_s, pts.ms)
        for row in av:
            try:
                x, _ = fit_points(pts, fix_rrw_zero=not rrw_free, avar=row, start=start)
            except IdentificationError:
                failed += 1
                continue
            est.append([x[0], x[1], x[2], x[3] * k_scale if rrw_free else 0.0])
        done += r
    if len(est) < max(20, replicates // 2):
        raise IdentificationError(f"the Allan fit's bootstrap failed on {failed} of "
                                  f"{replicates} simulated records; the record cannot bound "
                                  "the gyro parameters")
    e = np.array(est)
    lo_q, hi_q = np.quantile(e, [0.025, 0.975], axis=0)
    ints = []
    for i in range(3):      # the union of the basic and the percentile interval
        c = math.log(values[i])
        ints.append((math.exp(min(2.0 * c - hi_q[i], lo_q[i])),
                     math.exp(max(2.0 * c - lo_q[i], hi_q[i]))))
    ints.append((max(0.0, min(2.0 * k0 - hi_q[3], lo_q[3])),
                 max(0.0, 2.0 * k0 - lo_q[3], hi_q[3])) if rrw_free else (0.0, 0.0))
    return tuple(ints), failed


__all__ = ["CHUNK", "REPLICATES", "bootstrap_intervals", "oavar_of_block_means",
           "simulate_block_means"]
