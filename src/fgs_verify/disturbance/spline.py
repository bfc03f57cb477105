"""Cubic spline (not-a-knot) through uniform samples, fitted and evaluated in compiled code.

The jitter components are drawn at a slow base rate and carried to the simulation rate by a
cubic spline. The fit is ``scipy.interpolate.CubicSpline(x, y, axis=0)`` (not-a-knot ends)
written out as one numba loop: the same tridiagonal system, solved in the operation order of
LAPACK's ``dgtsv`` (which scipy calls), then the same Hermite coefficients, so the result is
bit-identical to scipy's (``tests/test_disturbance_compiled.py`` checks it) at a fraction of
the cost and without importing scipy in a Monte Carlo worker.

Evaluation maps the channels linearly *per interval* (``y @ M.T`` on the coefficients, as
:meth:`Spline.mapped` does) and runs Horner's rule straight into the output, so a projected
series costs one pass over the output and no coefficient copies; the focal plane's pass
also interpolates it at the gyro's sample times (:meth:`Spline.evaluate_plane`). The
standard deviations a run needs (the exact normalisation's, the field rotation's) are
``np.std`` of a mapped series, bit for bit, computed without the series
(:meth:`Spline.window_std`): numpy's pairwise summation over samples evaluated again, block
by block, into a window that stays in cache.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit


@njit(cache=True)
def fit_not_a_knot(x, y):  # pragma: no cover - compiled
    """Per-interval power coefficients of the not-a-knot cubic spline through ``(x, y)``.

    ``x`` (n,) strictly increasing, n >= 4; ``y`` (n, c). Returns ``(coef (n-1, 4, c)`` with
    rows (u^3, u^2, u, 1) for ``u = t - x[i]``, ``slope_end (c,)`` the derivative at
    ``x[-1]``), both equal to ``CubicSpline(x, y, axis=0)``'s ``c.transpose(1, 0, 2)`` and
    ``cs(x[-1], 1)``.
    """
    n, nc = y.shape
    dx = np.empty(n - 1)
    for i in range(n - 1):
        dx[i] = x[i + 1] - x[i]
    slope = np.empty((n - 1, nc))
    for i in range(n - 1):
        for c in range(nc):
            slope[i, c] = (y[i + 1, c] - y[i, c]) / dx[i]
    # the tridiagonal system of scipy's CubicSpline: sub- (dl), main (d), super-diagonal (du)
    d = np.empty(n)
    du = np.empty(n - 1)
    dl = np.empty(n - 1)
    b = np.empty((n, nc))
    for i in range(1, n - 1):
        d[i] = 2 * (dx[i - 1] + dx[i])
        du[i] = dx[i - 1]
        for c in range(nc):
            b[i, c] = 3 * (dx[i] * slope[i - 1, c] + dx[i - 1] * slope[i, c])
    for i in range(n - 2):
        dl[i] = dx[i + 1]
    # not-a-knot at both ends
    d[0] = dx[1]
    du[0] = x[2] - x[0]
    w = x[2] - x[0]
    for c in range(nc):
        b[0, c] = ((dx[0] + 2 * w) * dx[1] * slope[0, c] + dx[0] * dx[0] * slope[1, c]) / w
    d[n - 1] = dx[n - 3]
    dl[n - 2] = x[n - 1] - x[n - 3]
    w = x[n - 1] - x[n - 3]
    for c in range(nc):
        b[n - 1, c] = ((dx[n - 2] * dx[n - 2] * slope[n - 3, c]
                        + (2 * w + dx[n - 2]) * dx[n - 3] * slope[n - 2, c]) / w)
    # LAPACK dgtsv: elimination with partial pivoting (dl becomes the 2nd super-diagonal)
    for i in range(n - 1):
        if abs(d[i]) >= abs(dl[i]):
            fact = dl[i] / d[i]
            d[i + 1] = d[i + 1] - fact * du[i]
            for c in range(nc):
                b[i + 1, c] = b[i + 1, c] - fact * b[i, c]
            dl[i] = 0.0
        else:
            fact = d[i] / dl[i]
            d[i] = dl[i]
            temp = d[i + 1]
            d[i + 1] = du[i] - fact * temp
            if i < n - 2:
                dl[i] = du[i + 1]
                du[i + 1] = -fact * dl[i]
            else:
                dl[i] = 0.0
            du[i] = temp
            for c in range(nc):
                temp = b[i, c]
                b[i, c] = b[i + 1, c]
                b[i + 1, c] = temp - fact * b[i + 1, c]
    s = b   # back substitution in place: the slopes at the knots
    for c in range(nc):
        s[n - 1, c] = s[n - 1, c] / d[n - 1]
        s[n - 2, c] = (s[n - 2, c] - du[n - 2] * s[n - 1, c]) / d[n - 2]
    # channels inner: their division chains are independent and overlap
    for i in range(n - 3, -1, -1):
        for c in range(nc):
            s[i, c] = (s[i, c] - du[i] * s[i + 1, c] - dl[i] * s[i + 2, c]) / d[i]
    coef = np.empty((n - 1, 4, nc))
    for i in range(n - 1):
        for c in range(nc):
            t = (s[i, c] + s[i + 1, c] - 2 * slope[i, c]) / dx[i]
            coef[i, 0, c] = t / dx[i]
            coef[i, 1, c] = (slope[i, c] - s[i, c]) / dx[i] - t
            coef[i, 2, c] = s[i, c]
            coef[i, 3, c] = y[i, c]
    # the derivative at the last knot, as scipy's PPoly evaluates it (last interval)
    h = x[n - 1] - x[n - 2]
    slope_end = np.empty(nc)
    for c in range(nc):
        r = 0.0 + coef[n - 2, 2, c] * 1.0 * 1.0
        r = r + coef[n - 2, 1, c] * h * 2.0
        slope_end[c] = r + coef[n - 2, 0, c] * (h * h) * 3.0
    return coef, slope_end


@njit(cache=True)
def eval_mapped(coef, pre, mat, u, last, n, out, by_channel):  # pragma: no cover - compiled
    """Values of the spline mapped by ``pre`` (3, 3) (skipped when empty) then by ``mat``
    (r, 3), at the ``m = len(u)`` offsets ``u`` of every interval, into ``out``: (r, n) if
    ``by_channel`` else (n, r); sample k is the value at ``k / (m base_hz)``; ``last`` (r,)
    the mapped value at the final knot (used for a sample exactly there). A map is computed
    as :meth:`Spline.mapped` does, ``((0 + c0 m0) + c1 m1) + c2 m2``, so the values are
    those of the mapped splines bit for bit."""
    n_int = coef.shape[0]
    m = u.shape[0]
    nr = mat.shape[0]
    c1 = np.empty((4, 3))
    cm = np.empty((nr, 4))
    use_pre = pre.shape[0] > 0
    for i in range(n_int):
        k0 = i * m
        j_end = min(m, n - k0)
        if j_end <= 0:
            break
        for p in range(4):
            if use_pre:
                for r in range(3):
                    c1[p, r] = ((0.0 + coef[i, p, 0] * pre[r, 0]) + coef[i, p, 1] * pre[r, 1]
                                + coef[i, p, 2] * pre[r, 2])
            else:
                for r in range(3):
                    c1[p, r] = coef[i, p, r]
            for r in range(nr):
                cm[r, p] = ((0.0 + c1[p, 0] * mat[r, 0]) + c1[p, 1] * mat[r, 1]
                            + c1[p, 2] * mat[r, 2])
        if by_channel:
            for r in range(nr):
                a3, a2, a1, a0 = cm[r, 0], cm[r, 1], cm[r, 2], cm[r, 3]
                for j in range(j_end):
                    uu = u[j]
                    out[r, k0 + j] = ((a3 * uu + a2) * uu + a1) * uu + a0
        elif nr == 2:   # the focal plane (x, y): both channels per sample
            a3, a2, a1, a0 = cm[0, 0], cm[0, 1], cm[0, 2], cm[0, 3]
            b3, b2, b1, b0 = cm[1, 0], cm[1, 1], cm[1, 2], cm[1, 3]
            for j in range(j_end):
                uu = u[j]
                out[k0 + j, 0] = ((a3 * uu + a2) * uu + a1) * uu + a0
                out[k0 + j, 1] = ((b3 * uu + b2) * uu + b1) * uu + b0
        else:
            for j in range(j_end):
                uu = u[j]
                for r in range(nr):
                    out[k0 + j, r] = ((cm[r, 0] * uu + cm[r, 1]) * uu + cm[r, 2]) * uu + cm[r, 3]
    k = n_int * m
    if k < n:
        for r in range(nr):
            if by_channel:
                out[r, k] = last[r]
            else:
                out[k, r] = last[r]


@njit(cache=True)
def interpolate_points(out, p_j, p_h, p_dx, p_out, g, k_end):  # pragma: no cover
    """``p_out[g:]`` (K, 2): the series ``out`` (n, 2) linearly interpolated at the points
    (``p_j`` int64, ``p_h``, ``p_dx`` (K,), non-decreasing ``p_j``) whose samples it has up
    to ``k_end`` (exclusive), as ``np.interp`` weighs them: ``(y[j + 1] - y[j]) / h * dx +
    y[j]``, ``y[j]`` where ``h == 0``. Returns the first point not done."""
    while g < p_j.shape[0]:
        j = p_j[g]
        h = p_h[g]
        if h == 0.0:
            if j >= k_end:
                break
            p_out[g, 0] = out[j, 0]
            p_out[g, 1] = out[j, 1]
        else:
            if j + 1 >= k_end:
                break
            dx = p_dx[g]
            p_out[g, 0] = (out[j + 1, 0] - out[j, 0]) / h * dx + out[j, 0]
            p_out[g, 1] = (out[j + 1, 1] - out[j, 1]) / h * dx + out[j, 1]
        g += 1
    return g


@njit(cache=True)
def eval_plane(coef, pre, mat, u, last, n, out, p_j, p_h, p_dx, p_out):  # pragma: no cover
    """:func:`eval_mapped` for a (2, 3) ``mat`` into ``out`` (n, 2) (same bits), and the
    series linearly interpolated at K points (``p_j``, ``p_h``, ``p_dx`` (K,); as
    :func:`interpolate_points`) into ``p_out`` (K, 2), each as soon as its samples are
    written (still in cache)."""
    n_int = coef.shape[0]
    m = u.shape[0]
    c1 = np.empty((4, 3))
    cm = np.empty((2, 4))
    use_pre = pre.shape[0] > 0
    diag_pre = use_pre and (pre[0, 1] == 0.0 and pre[0, 2] == 0.0 and pre[1, 0] == 0.0
                            and pre[1, 2] == 0.0 and pre[2, 0] == 0.0 and pre[2, 1] == 0.0)
    n_pts = p_j.shape[0]
    g = 0
    for i in range(n_int + 1):
        k0 = i * m
        if i == n_int or k0 >= n:   # the final knot's sample, if in range; then the rest
            if i == n_int and k0 < n:
                out[k0, 0] = last[0]
                out[k0, 1] = last[1]
            k_end = n
        else:
            j_end = min(m, n - k0)
            for p in range(4):
                if diag_pre:   # the same bits: with zeros off the diagonal, the general
                    # sum ((0 + c0 p0) + c1 p1) + c2 p2 is the diagonal product, or +0 for 0
                    for r in range(3):
                        c1[p, r] = coef[i, p, r] * pre[r, r] + 0.0
                elif use_pre:
                    for r in range(3):
                        c1[p, r] = ((0.0 + coef[i, p, 0] * pre[r, 0])
                                    + coef[i, p, 1] * pre[r, 1] + coef[i, p, 2] * pre[r, 2])
                else:
                    for r in range(3):
                        c1[p, r] = coef[i, p, r]
                for r in range(2):
                    cm[r, p] = ((0.0 + c1[p, 0] * mat[r, 0]) + c1[p, 1] * mat[r, 1]
                                + c1[p, 2] * mat[r, 2])
            a3, a2, a1, a0 = cm[0, 0], cm[0, 1], cm[0, 2], cm[0, 3]
            b3, b2, b1, b0 = cm[1, 0], cm[1, 1], cm[1, 2], cm[1, 3]
            o = out[k0:k0 + j_end]   # indices from 0: no negative-index handling
            for j in range(j_end):
                uu = u[j]
                o[j, 0] = ((a3 * uu + a2) * uu + a1) * uu + a0
                o[j, 1] = ((b3 * uu + b2) * uu + b1) * uu + b0
            k_end = k0 + j_end
        # the points whose samples are now written (inline: a call here costs more);
        # unsigned indices (all are >= 0): no negative-index handling either
        while g < n_pts and p_j[g] + (p_h[g] != 0.0) < k_end:
            j = np.uint64(p_j[g])
            gu = np.uint64(g)
            if p_h[gu] == 0.0:
                p_out[gu, 0] = out[j, 0]
                p_out[gu, 1] = out[j, 1]
            else:
                j1 = j + np.uint64(1)
                p_out[gu, 0] = (out[j1, 0] - out[j, 0]) / p_h[gu] * p_dx[gu] + out[j, 0]
                p_out[gu, 1] = (out[j1, 1] - out[j, 1]) / p_h[gu] * p_dx[gu] + out[j, 1]
            g += 1
        if k_end >= n:
            break


#: numpy's pairwise summation: blocks of at most this many elements are summed with 8
#: partial sums (``PW_BLOCKSIZE`` of numpy's ``pairwise_sum``).
PAIRWISE_BLOCK = 128
#: Samples a row :func:`mapped_moments` evaluates per refill of its window (32 KiB a row:
#: stays in cache).
STD_WINDOW = 4096


@njit(cache=True)
def _eval_intervals(rc, u, out):  # pragma: no cover - compiled
    """``out[q m + j]`` = the row spline of coefficients ``rc`` (q, 4) at offset ``u[j]`` of
    interval q, for every q and j < m = len(u) (Horner's rule, as :func:`eval_mapped`)."""
    m = u.shape[0]
    for q in range(rc.shape[0]):
        a3, a2, a1, a0 = rc[q, 0], rc[q, 1], rc[q, 2], rc[q, 3]
        b = q * m
        for j in range(m):
            uu = u[j]
            out[b + j] = ((a3 * uu + a2) * uu + a1) * uu + a0


@njit(cache=True)
def _block_sum(w):  # pragma: no cover - compiled
    """numpy's ``pairwise_sum`` of a block ``w`` (c,) of at most :data:`PAIRWISE_BLOCK`:
    below 8 one running sum from 0, else 8 partial sums started at the first 8 values, their
    tree, then the rest one by one. (Indexing a slice from 0: no negative-index handling in
    the loop, twice as fast.)"""
    c = w.shape[0]
    if c < 8:
        res = 0.0
        for t in range(c):
            res += w[t]
        return res
    t0, t1, t2, t3, t4, t5, t6, t7 = w[0], w[1], w[2], w[3], w[4], w[5], w[6], w[7]
    n8 = c // 8
    for i in range(1, n8):
        o = 8 * i
        t0 += w[o]
        t1 += w[o + 1]
        t2 += w[o + 2]
        t3 += w[o + 3]
        t4 += w[o + 4]
        t5 += w[o + 5]
        t6 += w[o + 6]
        t7 += w[o + 7]
    res = ((t0 + t1) + (t2 + t3)) + ((t4 + t5) + (t6 + t7))
    for t in range(8 * n8, c):
        res += w[t]
    return res


@njit(cache=True)
def _block_sq(w, ctr):  # pragma: no cover - compiled
    """:func:`_block_sum` of the squared deviations ``(w - ctr) ** 2``, each formed as
    numpy's ``var`` does (``x = w - ctr``, then ``x * x``)."""
    c = w.shape[0]
    if c < 8:
        res = 0.0
        for t in range(c):
            x = w[t] - ctr
            res += x * x
        return res
    x0, x1, x2, x3 = w[0] - ctr, w[1] - ctr, w[2] - ctr, w[3] - ctr
    x4, x5, x6, x7 = w[4] - ctr, w[5] - ctr, w[6] - ctr, w[7] - ctr
    t0, t1, t2, t3 = x0 * x0, x1 * x1, x2 * x2, x3 * x3
    t4, t5, t6, t7 = x4 * x4, x5 * x5, x6 * x6, x7 * x7
    n8 = c // 8
    for i in range(1, n8):
        o = 8 * i
        x0, x1, x2, x3 = w[o] - ctr, w[o + 1] - ctr, w[o + 2] - ctr, w[o + 3] - ctr
        x4, x5, x6, x7 = w[o + 4] - ctr, w[o + 5] - ctr, w[o + 6] - ctr, w[o + 7] - ctr
        t0 += x0 * x0
        t1 += x1 * x1
        t2 += x2 * x2
        t3 += x3 * x3
        t4 += x4 * x4
        t5 += x5 * x5
        t6 += x6 * x6
        t7 += x7 * x7
    res = ((t0 + t1) + (t2 + t3)) + ((t4 + t5) + (t6 + t7))
    for t in range(8 * n8, c):
        x = w[t] - ctr
        res += x * x
    return res


@njit(cache=True)
def mapped_moments(coef, pre, mat, u, last, n, start, out):  # pragma: no cover - compiled
    """Per row r of ``mat`` (r, 3), over samples ``start .. n - 1`` of the spline mapped by
    ``pre`` (3, 3) (skipped when empty) then by that row: ``out[0, r]`` their sum
    (``np.sum``), ``out[1, r]`` the sum of their squared deviations from the mean
    ``out[0, r] / count``, ``out[2, r]`` their ``np.std``, all the same bits as numpy's,
    without storing the samples; ``last`` (r,): the mapped values at the final knot.

    numpy's two passes, each evaluating the samples again into a small window ``buf``:
    ``add.reduce`` of the samples, then of their squared deviations ``(v - mean)^2`` (formed
    as numpy's ``var`` does), each the reduction's initial 0 plus numpy's ``pairwise_sum``
    (``loops_utils.h``): blocks of at most :data:`PAIRWISE_BLOCK` summed with 8 partial
    sums (below 8 one running sum), above that the sum of the two halves split at ``cnt //
    2`` rounded down to a multiple of 8; that recursion runs on an explicit stack (a
    compiled recursive call costs more than a block's sum)."""
    nr = mat.shape[0]
    cnt = n - start
    if cnt <= 0:
        out[:, :] = np.nan
        return
    m = u.shape[0]
    n_int = coef.shape[0]
    # per row, per interval: the coefficients mapped in eval_mapped's operation order
    rc = np.empty((nr, n_int, 4))
    use_pre = pre.shape[0] > 0
    diag_pre = use_pre and (pre[0, 1] == 0.0 and pre[0, 2] == 0.0 and pre[1, 0] == 0.0
                            and pre[1, 2] == 0.0 and pre[2, 0] == 0.0 and pre[2, 1] == 0.0)
    for r in range(nr):
        w0, w1, w2 = mat[r, 0], mat[r, 1], mat[r, 2]
        for i in range(n_int):
            for p in range(4):
                c0, c1, c2 = coef[i, p, 0], coef[i, p, 1], coef[i, p, 2]
                if diag_pre:   # as eval_plane: the same bits
                    c0, c1, c2 = c0 * pre[0, 0] + 0.0, c1 * pre[1, 1] + 0.0, c2 * pre[2, 2] + 0.0
                elif use_pre:
                    c0, c1, c2 = (((0.0 + c0 * pre[0, 0]) + c1 * pre[0, 1]) + c2 * pre[0, 2],
                                  ((0.0 + c0 * pre[1, 0]) + c1 * pre[1, 1]) + c2 * pre[1, 2],
                                  ((0.0 + c0 * pre[2, 0]) + c1 * pre[2, 1]) + c2 * pre[2, 2])
                rc[r, i, p] = ((0.0 + c0 * w0) + c1 * w1) + c2 * w2
    # the window: whole intervals from w_lo, the final knot's sample after the last one
    per_fill = max(STD_WINDOW // m, 2 + (PAIRWISE_BLOCK + m) // m)
    buf = np.empty((nr, per_fill * m + 1))
    # range stack: (lo, cnt, halves done); partial sums of the finished halves per row
    s_lo = np.empty(64, np.int64)
    s_cnt = np.empty(64, np.int64)
    s_done = np.empty(64, np.int64)
    sums = np.empty((64, nr))
    mean = np.zeros(nr)
    w_lo = w_hi = 0              # the samples in the window (the squares never overwrite it)
    for pass_ in range(2):       # the sum, then the squared deviations from the mean
        squared = pass_ == 1
        s_lo[0], s_cnt[0], s_done[0] = start, cnt, 0
        depth = 1
        n_sums = 0
        while depth > 0:
            top = depth - 1
            a, c = s_lo[top], s_cnt[top]
            if c > PAIRWISE_BLOCK:
                half = c // 2
                half -= half % 8
                if s_done[top] == 0:       # left half next
                    s_done[top] = 1
                    s_lo[depth], s_cnt[depth], s_done[depth] = a, half, 0
                    depth += 1
                elif s_done[top] == 1:     # then the right half
                    s_done[top] = 2
                    s_lo[depth], s_cnt[depth], s_done[depth] = a + half, c - half, 0
                    depth += 1
                else:                      # both done: left + right
                    n_sums -= 1
                    for r in range(nr):
                        sums[n_sums - 1, r] = sums[n_sums - 1, r] + sums[n_sums, r]
                    depth -= 1
                continue
            if a < w_lo or a + c > w_hi:   # evaluate the window on from a's interval
                i0 = a // m
                n_fill = min(per_fill, n_int - i0)
                for r in range(nr):
                    _eval_intervals(rc[r, i0:i0 + n_fill], u, buf[r])
                    buf[r, n_fill * m] = last[r]   # read only when i0 + n_fill == n_int
                w_lo = i0 * m
                w_hi = w_lo + n_fill * m + (1 if i0 + n_fill == n_int else 0)
            off = a - w_lo
            for r in range(nr):
                w = buf[r, off:off + c]
                sums[n_sums, r] = _block_sq(w, mean[r]) if squared else _block_sum(w)
            n_sums += 1
            depth -= 1
        for r in range(nr):
            out[pass_, r] = 0.0 + sums[0, r]
            if squared:
                out[2, r] = np.sqrt(out[1, r] / cnt)
            else:
                mean[r] = out[0, r] / cnt


@njit(cache=True)
def _eval_spline(coef, u, last, last_der, n, derivative):  # pragma: no cover - compiled
    """Horner evaluation of per-interval cubics; row k = i m + j uses interval i, offset u[j]."""
    n_int, _, nch = coef.shape
    m = u.shape[0]
    val = np.empty((n, nch))
    der = np.empty((n if derivative else 0, nch))
    for i in range(n_int):
        k0 = i * m
        j_end = min(m, n - k0)
        if j_end <= 0:
            break
        for c in range(nch):
            a3, a2, a1, a0 = coef[i, 0, c], coef[i, 1, c], coef[i, 2, c], coef[i, 3, c]
            for j in range(j_end):
                uu = u[j]
                val[k0 + j, c] = ((a3 * uu + a2) * uu + a1) * uu + a0
            if derivative:
                b2, b1 = 3.0 * a3, 2.0 * a2
                for j in range(j_end):
                    uu = u[j]
                    der[k0 + j, c] = (b2 * uu + b1) * uu + a1
    k = n_int * m
    if k < n:
        for c in range(nch):
            val[k, c] = last[c]
            if derivative:
                der[k, c] = last_der[c]
    return val, der


# "no pre-map" and "no points" for the compiled evaluators (empty, so never written; not
# read-only either: that would be another numba type, so another compiled copy)
_NO_PRE = np.zeros((0, 3))
_NO_POINTS_J = np.zeros(0, np.int64)
_NO_POINTS = np.zeros(0)


@dataclass(frozen=True)
class Spline:
    """Cubic spline through base-rate samples, evaluated on the m-times finer grid.

    ``coef`` (n_b - 1, 4, c): per-interval power coefficients (u^3, u^2, u, 1), u = t - knot;
    ``last`` / ``last_der`` (c,): value and slope at the final knot.
    """

    coef: np.ndarray
    last: np.ndarray
    last_der: np.ndarray
    base_hz: float
    m: int

    @classmethod
    def fit(cls, y_base: np.ndarray, base_hz: float, m: int) -> Spline:
        """The not-a-knot spline through ``y_base`` (n_b, c) at ``k / base_hz`` (n_b >= 2)."""
        y = np.ascontiguousarray(y_base, dtype=np.float64)
        x = np.arange(y.shape[0]) / base_hz
        if y.shape[0] < 4:  # scipy's special cases (a line, a parabola): very short runs only
            from scipy.interpolate import CubicSpline

            cs = CubicSpline(x, y, axis=0)
            return cls(np.ascontiguousarray(cs.c.transpose(1, 0, 2)), y[-1].copy(),
                       np.asarray(cs(cs.x[-1], 1)), base_hz, m)
        coef, slope_end = fit_not_a_knot(x, y)
        return cls(coef, y[-1].copy(), slope_end, base_hz, m)

    @property
    def offsets_s(self) -> np.ndarray:
        """(m,) offsets of the output samples inside an interval, s."""
        return np.arange(self.m) / self.m / self.base_hz

    def mapped(self, matrix: np.ndarray) -> Spline:
        """The spline of ``y @ matrix.T`` (a linear map of the channels)."""
        # elementwise sums, not ``@``: a BLAS call here starts OpenBLAS threads that fight
        # over the cores when Monte Carlo workers run in parallel (measured 2.3x slower)
        coef = sum(self.coef[..., k, None] * matrix[:, k] for k in range(matrix.shape[1]))
        return Spline(coef, matrix @ self.last, matrix @ self.last_der, self.base_hz, self.m)

    def evaluate(self, n: int, derivative: bool = False
                 ) -> tuple[np.ndarray, np.ndarray | None]:
        """(n, c) values at k / (m base_hz), k = 0..n-1, and their time derivatives (or None)."""
        val, der = _eval_spline(self.coef, self.offsets_s, self.last, self.last_der, n,
                                derivative)
        return val, (der if derivative else None)

    def _mapped_last(self, mat: np.ndarray, pre: np.ndarray | None
                     ) -> tuple[np.ndarray, np.ndarray]:
        """(pre as a (3, 3) or (0, 3) array, the mapped value at the final knot (r,)), the
        latter as numpy computes it for :meth:`mapped` (the same matrix products)."""
        if pre is None:
            return _NO_PRE, np.ascontiguousarray(mat @ self.last)
        pre_a = np.ascontiguousarray(pre, dtype=np.float64)
        return pre_a, np.ascontiguousarray(mat @ (pre_a @ self.last))

    def window_std(self, n: int, matrix: np.ndarray, pre: np.ndarray | None = None, *,
                   start: int = 0) -> tuple[float, ...]:
        """Per row of ``matrix`` (r, 3): ``np.std`` of samples ``start .. n - 1`` of
        :meth:`evaluate_mapped` ``(n, matrix, pre)``, the same bits, without evaluating the
        series into memory (two compiled passes over all rows)."""
        mat = np.ascontiguousarray(matrix, dtype=np.float64)
        pre_a, last = self._mapped_last(mat, pre)
        out = np.empty((3, mat.shape[0]))
        mapped_moments(self.coef, pre_a, mat, self.offsets_s, last, n, start, out)
        return tuple(float(v) for v in out[2])

    def evaluate_plane(self, n: int, matrix: np.ndarray, pre: np.ndarray | None = None,
                       points: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
                       ) -> tuple[np.ndarray, np.ndarray | None]:
        """:meth:`evaluate_mapped` ``(n, matrix, pre)`` for a (2, 3) ``matrix`` -> (n, 2),
        and those values linearly interpolated at ``points`` = ``(j, h, dx)`` (K,) each, as
        ``np.interp`` does (``(v[j + 1] - v[j]) / h * dx + v[j]``; ``v[j]`` where ``h`` is 0)
        -> (K, 2) (None without points), in the same pass."""
        mat = np.ascontiguousarray(matrix, dtype=np.float64)
        pre_a, last = self._mapped_last(mat, pre)
        out = np.empty((n, 2))
        if points is None:
            p_j, p_h, p_dx, at = _NO_POINTS_J, _NO_POINTS, _NO_POINTS, np.empty((0, 2))
        else:
            p_j, p_h, p_dx = points
            at = np.empty((p_j.shape[0], 2))
        eval_plane(self.coef, pre_a, mat, self.offsets_s, last, n, out, p_j, p_h, p_dx, at)
        return out, (None if points is None else at)

    def evaluate_mapped(self, n: int, matrix: np.ndarray, pre: np.ndarray | None = None, *,
                        by_channel: bool = False) -> np.ndarray:
        """(n, r) values (``by_channel``: (r, n)) of ``self.mapped(pre).mapped(matrix)``
        (``pre`` (3, 3) optional, ``matrix`` (r, 3)), bit-identical to evaluating those
        mapped splines, without building them."""
        mat = np.ascontiguousarray(matrix, dtype=np.float64)
        pre_a, last = self._mapped_last(mat, pre)
        out = np.empty((mat.shape[0], n) if by_channel else (n, mat.shape[0]))
        eval_mapped(self.coef, pre_a, mat, self.offsets_s, last, n, out, by_channel)
        return out
