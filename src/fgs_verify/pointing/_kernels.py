"""Compiled single passes behind :mod:`fgs_verify.pointing.windows`.

Two ways to get every window's mean and population std of an (n, 2) series, chosen by
:func:`fgs_verify.pointing.windows.moments_of` (the results agree to rounding; the tests
check both against numpy):

* **direct**: per window, one pass of sums about the window's first sample; exact to
  rounding, O(total window samples). Used when the windows barely overlap (disjoint
  placement, a single window over the whole exposure) or are short.
* **sweep**: prefix sums of ``d = e - shift`` and ``d**2`` with ``shift`` the series mean
  (plain inside blocks of :data:`BLOCK` samples, compensated across blocks), accumulated in
  one pass and recorded only at the window ends, then each window in O(1) from two
  differences. Used for overlapping sliding windows, where the direct sums would cost
  O(n L / step).

The sweep's window sums are accurate to a few roundings of a block's running sum rather
than of the running total, so a long run with drift keeps its small windowed variance; the
variance is ``S2/L - (S1/L)**2`` about the shift, clamped at 0. For windows of few samples
whose variance is far below the series' that residue would still show, hence the direct
sums for short windows.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def column_means(e):
    """(2,) mean of each column of ``e`` (n, 2)."""
    n = e.shape[0]
    s0 = 0.0
    s1 = 0.0
    for i in range(n):
        s0 += e[i, 0]
        s1 += e[i, 1]
    out = np.empty(2)
    out[0] = s0 / n
    out[1] = s1 / n
    return out


@njit(cache=True)
def window_stats_direct(e, lo, hi, mean, std):
    """Fill ``mean``, ``std`` (J, 2) for windows ``e[lo[j]:hi[j]]``: one pass per window
    over ``d = e - e[lo[j]]`` (both axes together), ``var = (Σd² - (Σd)²/m) / m``.

    Shifting by a sample of the window bounds the cancellation: ``(e[lo] - mean)²`` is at
    most ``m var``, so the relative error of ``var`` stays within ~``m`` roundings, like a
    plain sum of ``m`` terms (checked against numpy's two-pass ``std``)."""
    for j in range(lo.shape[0]):
        a = lo[j]
        b = hi[j]
        m = b - a
        k0 = e[a, 0]
        k1 = e[a, 1]
        s0 = 0.0
        s1 = 0.0
        q0 = 0.0
        q1 = 0.0
        for i in range(a, b):
            d0 = e[i, 0] - k0
            d1 = e[i, 1] - k1
            s0 += d0
            s1 += d1
            q0 += d0 * d0
            q1 += d1 * d1
        mean[j, 0] = k0 + s0 / m
        mean[j, 1] = k1 + s1 / m
        v0 = (q0 - s0 * s0 / m) / m
        v1 = (q1 - s1 * s1 / m) / m
        std[j, 0] = math.sqrt(v0) if v0 > 0.0 else 0.0
        std[j, 1] = math.sqrt(v1) if v1 > 0.0 else 0.0


@njit(cache=True)
def magnitudes(v, want):
    """(4, J) rows ``|v_x|``, ``|v_y|``, ``sqrt(v_x² + v_y²)``, ``max(|v_x|, |v_y|)`` of
    ``v`` (J, 2) in one pass (rows with ``want[r]`` False are left unset), and whether every
    value of ``v`` is finite."""
    J = v.shape[0]
    out = np.empty((4, J))
    wx, wy, wr, wm = want[0], want[1], want[2], want[3]
    finite = True
    for j in range(J):
        x = abs(v[j, 0])
        y = abs(v[j, 1])
        if not (x < math.inf and y < math.inf):     # NaN or inf
            finite = False
        if wx:
            out[0, j] = x
        if wy:
            out[1, j] = y
        if wr:
            out[2, j] = math.sqrt(x * x + y * y)
        if wm:
            out[3, j] = x if x >= y else y
    return out, finite


@njit(cache=True, inline="always")
def _add(t, k, x):
    """Neumaier step: running sum ``t`` with compensation ``k`` plus ``x``."""
    s = t + x
    if abs(t) >= abs(x):
        k += (t - s) + x
    else:
        k += (x - s) + t
    return s, k


#: Samples per block of the sweep: plain sums inside a block, compensated across blocks.
BLOCK = 64


@njit(cache=True)
def _record(out, j, tot, run):
    for c in range(4):
        out[j, c] = tot[2 * c]
        out[j, 4 + c] = tot[2 * c + 1]
        out[j, 8 + c] = run[c]


@njit(cache=True)
def _window_sum(at_lo, at_hi, j, c):
    """Sum of component ``c`` (0, 1: d; 2, 3: d**2) over window ``j``."""
    return ((at_hi[j, c] - at_lo[j, c]) + (at_hi[j, 4 + c] - at_lo[j, 4 + c])
            + (at_hi[j, 8 + c] - at_lo[j, 8 + c]))


@njit(cache=True)
def window_stats_sweep(e, lo, hi, mean, std):
    """Fill ``mean``, ``std`` (J, 2) for windows ``e[lo[j]:hi[j]]`` (``lo`` and ``hi``
    non-decreasing) from prefix sums of ``d = e - column mean`` and ``d**2``, taken in one
    pass and recorded only at the window ends (no (n, 2) prefix arrays). The prefix sums
    are plain inside blocks of :data:`BLOCK` samples and compensated (Neumaier) across
    blocks, so their error stays near one rounding of a block sum."""
    n = e.shape[0]
    J = lo.shape[0]
    shift = column_means(e)
    at_lo = np.empty((J, 12))   # per end: 4 block totals, 4 compensations, 4 in-block sums
    at_hi = np.empty((J, 12))
    tot = np.zeros(8)
    run = np.zeros(4)
    ja = 0
    jb = 0
    for b0 in range(0, n + 1, BLOCK):
        r0 = 0.0
        r1 = 0.0
        r2 = 0.0
        r3 = 0.0
        for p in range(b0, min(b0 + BLOCK, n + 1)):
            if (ja < J and lo[ja] == p) or (jb < J and hi[jb] == p):
                run[0] = r0
                run[1] = r1
                run[2] = r2
                run[3] = r3
                while ja < J and lo[ja] == p:
                    _record(at_lo, ja, tot, run)
                    ja += 1
                while jb < J and hi[jb] == p:
                    _record(at_hi, jb, tot, run)
                    jb += 1
            if p == n:
                break
            d0 = e[p, 0] - shift[0]
            d1 = e[p, 1] - shift[1]
            r0 += d0
            r1 += d1
            r2 += d0 * d0
            r3 += d1 * d1
        if jb == J:
            break
        tot[0], tot[1] = _add(tot[0], tot[1], r0)
        tot[2], tot[3] = _add(tot[2], tot[3], r1)
        tot[4], tot[5] = _add(tot[4], tot[5], r2)
        tot[6], tot[7] = _add(tot[6], tot[7], r3)
    for j in range(J):
        m = hi[j] - lo[j]
        for c in range(2):
            mu = _window_sum(at_lo, at_hi, j, c) / m
            var = _window_sum(at_lo, at_hi, j, 2 + c) / m - mu * mu
            mean[j, c] = mu + shift[c]
            std[j, c] = math.sqrt(var) if var > 0.0 else 0.0
