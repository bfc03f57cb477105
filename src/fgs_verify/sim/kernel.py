"""The simulation kernel: one numba function that steps the closed loop on integer ticks.

Time is ``t_k = k * dt`` (never a running float sum). Per tick ``k``, in this order:

1. ``y = C x`` the FSM image shift, ``c = d_k + y`` the true residual centroid (arcsec).
2. Gyro sample (if one arrives at ``k``, mode fsc+gyro): Kalman propagate; every FSC frame
   whose exposure has started accumulates its gyro pseudo-measurement terms.
3. FSC frames delivered at ``k``: exposure mean of ``c`` over ``[start, end)`` + noise per
   camera, quantised ``floor(v/q + 0.5) q``, averaged over cameras; the FSM's mean shift
   over the exposure is removed, giving a measurement of the FGS-off star position; Kalman
   update (fsc+gyro) or hold (fsc).
4. Centroid-error estimate ``e = ed + y`` with ``ed`` the FGS-off star position: ideal ->
   the true ``d_k``; fsc -> the last frame (held); fsc+gyro -> ``d^ + (g_last - b^)(t -
   t_gyro)``. The FSM angle is taken as known (strain gauges / its model).
5. Controller update every ``n_ctrl`` ticks: ``u = Cc xc + Dc w``, saturation, ``xc`` update
   with anti-windup (see :mod:`fgs_verify.control.discrete`); the command is held between.
6. Plant update ``x <- Ad x + Bd u`` (exact ZOH); window statistics of ``c``.

How it is fast (the results are those of the tick order above, up to the order in which
sums are taken): only the FSC deliveries act on the loop, so the ticks run in *segments*
between deliveries (and inside blocks of :data:`SEGMENT_TICKS`). At a segment's first tick
its gyro samples and deliveries are handled; the gyro samples inside the segment do not
depend on the loop (the filter sees the loop only through frames), so they are run ahead
and leave ``ed`` per tick in a buffer. A frame's pseudo-measurement terms are summed over
its gyro samples when a delivery needs them (:func:`_pseudo_terms`), not per sample. The
plant / controller loop (:func:`_ticks`) then has no sensor branches and keeps nothing but
its states: it writes ``y`` and ``u`` per tick into a ring buffer, from which a delivery
takes its exposure sums (the ring spans the longest exposure-start-to-delivery lag) and
each finished block its window statistics, while the block is still in cache. Structural
zeros (the FSM's C, the controller's error feed-through / axis coupling, a controller
running every tick) are constants of specialised copies of that loop for the shipped
controller shapes, so they cost nothing; dropping an exact ``0 * v`` term leaves every sum
unchanged, and the general loop gives the same bits. Saturation is a (rarely taken)
branch, which keeps min/max off the tick-to-tick dependency chain ``x -> u -> x``.
Measured by ``benchmarks/bench_sim.py`` (README, "Performance").

The Kalman filter is written out here rather than calling filterpy: a per-step Python
filter costs ~5 µs per step, seconds per run. filterpy is the tests' oracle of the same
filter on the same inputs; python-control (``forced_response``) is the oracle of the loop.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

MODE_IDEAL, MODE_FSC, MODE_FSC_GYRO = 0, 1, 2
SENSOR_MODES = {"ideal": MODE_IDEAL, "fsc": MODE_FSC, "fsc+gyro": MODE_FSC_GYRO}

#: Ticks per block: segments never cross a block boundary (a power of two; bounds the
#: per-segment estimate buffer, and a block's window statistics are taken while in cache).
SEGMENT_TICKS = 2048


@njit(cache=True, error_model="numpy")
def _quantize(v, q):
    if q > 0.0:
        return math.floor(v / q + 0.5) * q
    return v


@njit(cache=True, error_model="numpy")
def _ring_ticks(f_start, f_deliv):
    """Ring length (ticks, a power-of-two multiple of :data:`SEGMENT_TICKS`) that still
    holds every exposure tick of a frame at its delivery."""
    lag = 0
    for i in range(f_start.shape[0]):
        lag = max(lag, f_deliv[i] - f_start[i])
    ring = SEGMENT_TICKS
    while ring < lag:
        ring *= 2
    return ring


#: Floating-point licence of :func:`_span_sums`: reassociation lets LLVM vectorise the sums
#: (deterministic for a given build and CPU); no FMA contraction, NaN / inf kept.
_REASSOCIATE = {"reassoc", "nsz"}


@njit(cache=True, fastmath=_REASSOCIATE, error_model="numpy")
def _span_sums(d, yr0, yr1, t0, r0, m):
    """Sums over ticks ``t0 .. t0+m-1`` (ring slots ``r0 .. r0+m-1``) of ``c = d + y`` and
    ``y`` per axis."""
    sc0 = sc1 = sy0 = sy1 = 0.0
    for i in range(m):
        y0 = yr0[r0 + i]
        y1 = yr1[r0 + i]
        sc0 += d[t0 + i, 0] + y0
        sc1 += d[t0 + i, 1] + y1
        sy0 += y0
        sy1 += y1
    return sc0, sc1, sy0, sy1


@njit(cache=True, error_model="numpy", inline="always")
def _exposure_sums(d, yr0, yr1, mask, start, end):
    """Sums over the exposure ticks ``[start, end)`` of ``c = d + y`` and ``y`` per axis,
    ``y`` read from the ring ``yr*`` (slot ``tick & mask``; at most one wrap)."""
    r = start & mask
    m1 = min(end - start, mask + 1 - r)
    sc0, sc1, sy0, sy1 = _span_sums(d, yr0, yr1, start, r, m1)
    if m1 < end - start:
        a0, a1, b0, b1 = _span_sums(d, yr0, yr1, start + m1, 0, end - start - m1)
        sc0 += a0
        sc1 += a1
        sy0 += b0
        sy1 += b1
    return sc0, sc1, sy0, sy1


@njit(cache=True, error_model="numpy")
def _block_window(d, yr0, yr1, k, r, m, ref, win):
    """Add ticks ``k .. k+m-1`` (ring slots ``r .. r+m-1``) to the window statistics ``win``
    (9, 2) (layout of :func:`run_kernel`'s ``window``), ``ref`` (4,) = [c_ref x, y, d_ref x,
    y]."""
    r0, r1, e0, e1 = ref[0], ref[1], ref[2], ref[3]
    s0 = s1 = q0 = q1 = ds0 = ds1 = dq0 = dq1 = 0.0
    lo0, lo1, hi0, hi1 = win[2, 0], win[2, 1], win[3, 0], win[3, 1]
    for i in range(m):
        dk0 = d[k + i, 0]
        dk1 = d[k + i, 1]
        c0 = dk0 + yr0[r + i]
        c1 = dk1 + yr1[r + i]
        lo0 = c0 if c0 < lo0 else lo0
        lo1 = c1 if c1 < lo1 else lo1
        hi0 = c0 if c0 > hi0 else hi0
        hi1 = c1 if c1 > hi1 else hi1
        t0 = c0 - r0
        t1 = c1 - r1
        s0 += t0
        s1 += t1
        q0 += t0 * t0
        q1 += t1 * t1
        u0 = dk0 - e0
        u1 = dk1 - e1
        ds0 += u0
        ds1 += u1
        dq0 += u0 * u0
        dq1 += u1 * u1
    win[0, 0] += s0
    win[0, 1] += s1
    win[1, 0] += q0
    win[1, 1] += q1
    win[2, 0] = lo0
    win[2, 1] = lo1
    win[3, 0] = hi0
    win[3, 1] = hi1
    win[6, 0] += ds0
    win[6, 1] += ds1
    win[7, 0] += dq0
    win[7, 1] += dq1


@njit(cache=True, error_model="numpy", inline="always")
def _gyro_step(j, g_rate, g_dt, kf, kb0, kb1, st):
    """Gyro sample ``j``: the per-axis Kalman propagation of ``st`` = (d^ x, y, P_dd x, y,
    P_db x, y, P_bb x, y) with the bias estimate ``kb0``, ``kb1`` (arcsec/s). Returns the new
    ``st`` and the bias-corrected rates ``g - b^`` per axis."""
    kd0, kd1, pdd0, pdd1, pdb0, pdb1, pbb0, pbb1 = st
    h = g_dt[j]
    g0 = g_rate[j, 0] - kb0
    g1 = g_rate[j, 1] - kb1
    kd0 += g0 * h
    kd1 += g1 * h
    pdd0 = pdd0 - 2.0 * h * pdb0 + h * h * pbb0 + kf[0] * h
    pdd1 = pdd1 - 2.0 * h * pdb1 + h * h * pbb1 + kf[1] * h
    pdb0 = pdb0 - h * pbb0
    pdb1 = pdb1 - h * pbb1
    pbb0 = pbb0 + kf[2] * h
    pbb1 = pbb1 + kf[3] * h
    return (kd0, kd1, pdd0, pdd1, pdb0, pdb1, pbb0, pbb1), g0, g1


@njit(cache=True, error_model="numpy", inline="always")
def _record(est_rec, j, kd, kb, p11, p12, p22):
    """Row ``j`` of the estimator trace: [d^, b^, P_dd, P_db, P_bb] per axis."""
    for a in range(2):
        est_rec[j, a, 0] = kd[a]
        est_rec[j, a, 1] = kb[a]
        est_rec[j, a, 2] = p11[a]
        est_rec[j, a, 3] = p12[a]
        est_rec[j, a, 4] = p22[a]


@njit(cache=True, error_model="numpy", inline="always")
def _gyro_sample(j, g_rate, g_dt, kf, kd, kb, p11, p12, p22, g_last, est_rec, rec):
    """:func:`_gyro_step` on the filter's arrays (updated in place), and the trace row."""
    st = (kd[0], kd[1], p11[0], p11[1], p12[0], p12[1], p22[0], p22[1])
    st, g_last[0], g_last[1] = _gyro_step(j, g_rate, g_dt, kf, kb[0], kb[1], st)
    kd[0], kd[1], p11[0], p11[1], p12[0], p12[1], p22[0], p22[1] = st
    if rec:
        _record(est_rec, j, kd, kb, p11, p12, p22)


@njit(cache=True, error_model="numpy", inline="always")
def _open_exposures(i_next, k, j, f_start, j_done):
    """Advance ``i_next`` past the frames whose exposure has started by tick ``k``; their
    pseudo-measurement terms start with gyro sample ``j``. Returns the new ``i_next``."""
    while i_next < f_start.shape[0] and f_start[i_next] <= k:
        j_done[i_next] = j
        i_next += 1
    return i_next


@njit(cache=True, error_model="numpy", inline="always")
def _pseudo_terms(i, j_end, g_tick, g_rate, g_dt, f_start, f_end, kf, kb, j_done, dg, db,
                  tau, varw, m1, m2):
    """Bring frame ``i``'s gyro pseudo-measurement terms up to the samples ``< j_end``.

    Sample ``j`` at tick ``k`` weighs its increment by the part ``a_j`` of the exposure
    ``[start, end)`` before it (``(k - start) / (end - start)``, clipped to [0, 1]): ``dg +=
    a g dt``, ``db += a (g - b^) dt``, ``tau += a dt``, ``varw += a^2 N^2 dt`` and the
    cross-covariance ``m1 -= dt m2 + a N^2 dt`` (``m2`` and ``b^`` change only at
    deliveries, so the samples since the last delivery are summed first). Summing lazily,
    at the deliveries, keeps this work out of the per-sample path."""
    s = f_start[i]
    ne = f_end[i] - s
    sh = sah = saah = sg0 = sg1 = 0.0
    for jj in range(j_done[i], j_end):
        dk = g_tick[jj] - s
        if dk <= 0:
            continue
        frac = 1.0 if dk >= ne else dk / ne
        h = g_dt[jj]
        ah = frac * h
        sh += h
        sah += ah
        saah += frac * ah
        sg0 += ah * g_rate[jj, 0]
        sg1 += ah * g_rate[jj, 1]
    j_done[i] = j_end
    tau[i] += sah
    for a in range(2):
        sg = sg0 if a == 0 else sg1
        dg[i, a] += sg
        db[i, a] += sg - kb[a] * sah
        varw[i, a] += kf[a] * saah
        m1[i, a] -= m2[i, a] * sh + kf[a] * sah


@njit(cache=True, error_model="numpy", inline="always")
def _pair_terms(i, i2, j_end, g_tick, g_dt, f_start, f_end, kf, j_done, cw):
    """Bring the covariance of frames ``i < i2``'s accumulated gyro noises (``cw[i, i2 - i -
    1]`` per axis, ``sum a_i a_i2 N^2 dt`` over the samples both see) up to the samples
    ``< j_end``; call before :func:`_pseudo_terms` moves ``j_done``."""
    s1 = f_start[i]
    n1 = f_end[i] - s1
    s2 = f_start[i2]
    n2 = f_end[i2] - s2
    acc = 0.0
    for jj in range(max(j_done[i], j_done[i2]), j_end):
        k1 = g_tick[jj] - s1
        k2 = g_tick[jj] - s2
        if k1 <= 0 or k2 <= 0:
            continue
        f1 = 1.0 if k1 >= n1 else k1 / n1
        f2 = 1.0 if k2 >= n2 else k2 / n2
        acc += f1 * f2 * g_dt[jj]
    for a in range(2):
        cw[i, i2 - i - 1, a] += kf[a] * acc


@njit(cache=True, error_model="numpy")
def _max_overlap(f_start, f_deliv):
    """Most frames whose exposure has started by another frame's delivery (at least 1)."""
    most = 1
    nxt = 0
    for i in range(f_start.shape[0]):
        while nxt < f_start.shape[0] and f_start[nxt] <= f_deliv[i]:
            nxt += 1
        most = max(most, nxt - i - 1)
    return most


@njit(cache=True, error_model="numpy")
def _structure(cm, gm, cflags):
    """Structural zeros of the FSM output ``cm`` (2, 4) and the padded controller ``gm``
    (6, 10), ``cflags`` (see :func:`fgs_verify.sim.loop.padded_controller`): ``(c_sel,
    e_out, z_diag, n4, x_out, x_state)``, the flags of :func:`_ticks`. Skipping an exact
    ``0 * v`` term leaves every sum unchanged."""
    # C = [[c00, 0, 0, 0], [0, 0, c12, 0]] (the FSM: image shift = J x angle)
    c_sel = (cm[0, 1] == 0.0 and cm[0, 2] == 0.0 and cm[0, 3] == 0.0 and cm[1, 0] == 0.0
             and cm[1, 1] == 0.0 and cm[1, 3] == 0.0)
    # the command uses the error directly (P, PID; not LQR, which integrates it)
    e_out = gm[0, 4] != 0.0 or gm[0, 5] != 0.0 or gm[1, 4] != 0.0 or gm[1, 5] != 0.0
    # each state row reads only its own axis (state i belongs to axis i % 2)
    z_diag = True
    for row in range(2, 6):
        for col in range(6):
            if (row + col) % 2 == 1 and gm[row, col] != 0.0:
                z_diag = False
    return c_sel, e_out, z_diag, cflags[0] > 2, cflags[1] != 0, cflags[2] != 0


@njit(cache=True, error_model="numpy", inline="always")
def _ticks(m, rb, eb0, eb1, yr0, yr1, ur0, ur1, ad, bd, cm, gm, aw, u_limit, n_ctrl, state,
           counts, store_u, every_tick, c_sel, e_out, z_diag, n4, x_out, x_state):
    """Steps 1, 4-6 for the ``m`` ticks of a segment: reads ``ed`` from ``eb*`` [0, m),
    writes ``y`` (and, if ``store_u``, the command) into the rings ``yr*`` / ``ur*`` at slots
    ``rb ..``.

    ``state`` = (x0..x3, z0..z3, held command x, y, max |u| x, y); ``counts`` =
    (countdown, saturated updates, updates); both are returned updated. The structure flags
    (``every_tick``: n_ctrl == 1; ``c_sel``: C reads only x0, x2; ``e_out``: the command
    reads the error; ``z_diag``: each controller state reads its own axis; ``n4``: four
    controller states; ``x_out`` / ``x_state``: command / state rows read the FSM state) skip
    structural zeros; inlined with constant flags, each call is its own specialised loop."""
    a00, a01, a02, a03 = ad[0, 0], ad[0, 1], ad[0, 2], ad[0, 3]
    a10, a11, a12, a13 = ad[1, 0], ad[1, 1], ad[1, 2], ad[1, 3]
    a20, a21, a22, a23 = ad[2, 0], ad[2, 1], ad[2, 2], ad[2, 3]
    a30, a31, a32, a33 = ad[3, 0], ad[3, 1], ad[3, 2], ad[3, 3]
    b00, b01, b10, b11 = bd[0, 0], bd[0, 1], bd[1, 0], bd[1, 1]
    b20, b21, b30, b31 = bd[2, 0], bd[2, 1], bd[3, 0], bd[3, 1]
    c00, c01, c02, c03 = cm[0, 0], cm[0, 1], cm[0, 2], cm[0, 3]
    c10, c11, c12, c13 = cm[1, 0], cm[1, 1], cm[1, 2], cm[1, 3]
    g00, g01, g02, g03, g04, g05, g06, g07, g08, g09 = (
        gm[0, 0], gm[0, 1], gm[0, 2], gm[0, 3], gm[0, 4], gm[0, 5], gm[0, 6], gm[0, 7],
        gm[0, 8], gm[0, 9])
    g10, g11, g12, g13, g14, g15, g16, g17, g18, g19 = (
        gm[1, 0], gm[1, 1], gm[1, 2], gm[1, 3], gm[1, 4], gm[1, 5], gm[1, 6], gm[1, 7],
        gm[1, 8], gm[1, 9])
    g20, g21, g22, g23, g24, g25, g26, g27, g28, g29 = (
        gm[2, 0], gm[2, 1], gm[2, 2], gm[2, 3], gm[2, 4], gm[2, 5], gm[2, 6], gm[2, 7],
        gm[2, 8], gm[2, 9])
    g30, g31, g32, g33, g34, g35, g36, g37, g38, g39 = (
        gm[3, 0], gm[3, 1], gm[3, 2], gm[3, 3], gm[3, 4], gm[3, 5], gm[3, 6], gm[3, 7],
        gm[3, 8], gm[3, 9])
    g40, g41, g42, g43, g44, g45, g46, g47, g48, g49 = (
        gm[4, 0], gm[4, 1], gm[4, 2], gm[4, 3], gm[4, 4], gm[4, 5], gm[4, 6], gm[4, 7],
        gm[4, 8], gm[4, 9])
    g50, g51, g52, g53, g54, g55, g56, g57, g58, g59 = (
        gm[5, 0], gm[5, 1], gm[5, 2], gm[5, 3], gm[5, 4], gm[5, 5], gm[5, 6], gm[5, 7],
        gm[5, 8], gm[5, 9])
    w00, w01, w10, w11 = aw[0, 0], aw[0, 1], aw[1, 0], aw[1, 1]
    w20, w21, w30, w31 = aw[2, 0], aw[2, 1], aw[3, 0], aw[3, 1]
    x0, x1, x2, x3, z0, z1, z2, z3, us0, us1, um0, um1 = state
    countdown, sat_count, n_updates = counts
    for i in range(m):
        # 1. outputs
        if c_sel:
            y0 = c00 * x0
            y1 = c12 * x2
        else:
            y0 = c00 * x0 + c01 * x1 + c02 * x2 + c03 * x3
            y1 = c10 * x0 + c11 * x1 + c12 * x2 + c13 * x3
        ed0 = eb0[i]
        ed1 = eb1[i]
        e0 = ed0 + y0
        e1 = ed1 + y1
        countdown -= 1
        if every_tick or countdown == 0:
            countdown = n_ctrl
            v0 = g00 * z0 + g01 * z1
            v1 = g10 * z0 + g11 * z1
            if e_out:
                v0 += g04 * ed0 + g05 * ed1
                v1 += g14 * ed0 + g15 * ed1
            if z_diag:
                zn0 = g20 * z0 + g24 * e0
                zn1 = g31 * z1 + g35 * e1
            else:
                zn0 = (g20 * z0 + g21 * z1) + (g24 * e0 + g25 * e1)
                zn1 = (g30 * z0 + g31 * z1) + (g34 * e0 + g35 * e1)
            zn2 = 0.0
            zn3 = 0.0
            if n4:
                v0 += g02 * z2 + g03 * z3
                v1 += g12 * z2 + g13 * z3
                if z_diag:
                    zn0 += g22 * z2
                    zn1 += g33 * z3
                    zn2 = (g40 * z0 + g42 * z2) + g44 * e0
                    zn3 = (g51 * z1 + g53 * z3) + g55 * e1
                else:
                    zn0 += g22 * z2 + g23 * z3
                    zn1 += g32 * z2 + g33 * z3
                    zn2 = (((g40 * z0 + g41 * z1) + (g42 * z2 + g43 * z3))
                           + (g44 * e0 + g45 * e1))
                    zn3 = (((g50 * z0 + g51 * z1) + (g52 * z2 + g53 * z3))
                           + (g54 * e0 + g55 * e1))
            if x_out:
                v0 += (g06 * x0 + g07 * x1) + (g08 * x2 + g09 * x3)
                v1 += (g16 * x0 + g17 * x1) + (g18 * x2 + g19 * x3)
            if x_state:
                zn0 += (g26 * x0 + g27 * x1) + (g28 * x2 + g29 * x3)
                zn1 += (g36 * x0 + g37 * x1) + (g38 * x2 + g39 * x3)
                zn2 += (g46 * x0 + g47 * x1) + (g48 * x2 + g49 * x3)
                zn3 += (g56 * x0 + g57 * x1) + (g58 * x2 + g59 * x3)
            # saturation: a branch, not min/max, so the (rare) clipping stays off the
            # tick-to-tick dependency chain x -> u -> x (a NaN command passes through)
            s0c = v0
            s1c = v1
            if abs(v0) > u_limit or abs(v1) > u_limit:
                s0c = min(max(v0, -u_limit), u_limit)
                s1c = min(max(v1, -u_limit), u_limit)
                sat_count += 1
                d0 = s0c - v0
                d1 = s1c - v1
                zn0 += w00 * d0 + w01 * d1
                zn1 += w10 * d0 + w11 * d1
                zn2 += w20 * d0 + w21 * d1
                zn3 += w30 * d0 + w31 * d1
            z0, z1, z2, z3 = zn0, zn1, zn2, zn3
            us0, us1 = s0c, s1c
            n_updates += 1
            um0 = max(um0, abs(s0c))    # the command only changes here
            um1 = max(um1, abs(s1c))
        # 6. plant; y and u into the ring
        u0 = us0
        u1 = us1
        yr0[rb + i] = y0
        yr1[rb + i] = y1
        if store_u:
            ur0[rb + i] = u0
            ur1[rb + i] = u1
        n0 = a00 * x0 + a01 * x1 + a02 * x2 + a03 * x3 + b00 * u0 + b01 * u1
        n1 = a10 * x0 + a11 * x1 + a12 * x2 + a13 * x3 + b10 * u0 + b11 * u1
        n2 = a20 * x0 + a21 * x1 + a22 * x2 + a23 * x3 + b20 * u0 + b21 * u1
        n3 = a30 * x0 + a31 * x1 + a32 * x2 + a33 * x3 + b30 * u0 + b31 * u1
        x0, x1, x2, x3 = n0, n1, n2, n3
    return ((x0, x1, x2, x3, z0, z1, z2, z3, us0, us1, um0, um1),
            (countdown, sat_count, n_updates))


@njit(cache=True, error_model="numpy")
def run_kernel(ad, bd, cm, gm, aw, cflags, n_ctrl, u_limit, d, mode,
               g_tick, g_time, g_rate, g_dt, f_start, f_end, f_deliv, f_noise, quantum,
               kf, weighting, delay_mode, dt, est_rec, store, k0, specialise):
    """Run the loop. Shapes: ``ad`` (4,4), ``bd`` (4,2), ``cm`` (2,4); ``d`` (N,2) arcsec;
    gyro ``g_tick`` (K,) int64 increasing (first tick at or after the sample time),
    ``g_time`` (K,) sample times s, ``g_rate`` (K,2) arcsec/s, ``g_dt`` (K,) s;
    frames ``f_start``/``f_end`` (M,) exposure ticks [start, end), ``f_deliv`` (M,) >= end,
    all non-decreasing; ``f_noise`` (C,M,2) arcsec; ``kf`` (10,) see EstimatorDesign;
    ``est_rec`` (K,2,5) or (0,2,5): per gyro sample [d^, b^, P_dd, P_db, P_bb] per axis.

    ``store``: write the per-tick signals (else they are returned empty, shape (0, 2): the
    fast path for Monte Carlo); ``k0``: first tick of the exposure window for the online
    statistics; ``specialise``: use the tick loops specialised for the shipped controller
    shapes where they apply (False: always the general loop; the results are the same).

    Returns ``(residual (N,2) arcsec, command (N,2) rad, estimate (N,2) arcsec,
    frames_z (M,2) arcsec, stats (3,) = [saturated updates, updates, frames used],
    window (9, 2) = per axis [sum(c - c_ref), sum((c - c_ref)^2), min c, max c, max |u| over
    the whole run, c_ref, sum(d - d_ref), sum((d - d_ref)^2), d_ref] over ticks k0..N-1,
    with c_ref, d_ref the values at k0)``.
    """
    n = d.shape[0]
    n_cam = f_noise.shape[0]
    n_gyro = g_tick.shape[0]
    n_fr = f_start.shape[0]
    rec = est_rec.shape[0] > 0
    ns = n if store else 0
    residual = np.empty((ns, 2))
    command = np.empty((ns, 2))
    estimate = np.empty((ns, 2))
    win = np.zeros((9, 2))        # window statistics, see the docstring
    win[2, :] = np.inf
    win[3, :] = -np.inf
    ref = np.zeros(4)             # [c_ref x, y, d_ref x, y]: values at tick k0
    frames_z = np.full((n_fr, 2), np.nan)
    c_sel, e_out, z_diag, n4, x_out, x_state = _structure(cm, gm, cflags)
    # the tick loops specialised for the shipped controllers (else the general one)
    # (1: LQI, integral states and full state feedback; 2: P / PID, error feed-through)
    # (storing the signals takes the general loop, which also keeps the command per tick)
    shape = 0
    if (specialise and not store and n_ctrl == 1 and c_sel and z_diag and x_out
            and not x_state):
        shape = 2 if e_out else (0 if n4 else 1)
    state = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    counts = (1, 0, 0)   # countdown (updates at k = 0, n_ctrl, ...), saturated, updates
    # Kalman state per axis: d, b ; P = [[p11, p12], [p12, p22]]
    kd = np.zeros(2)
    kb = np.zeros(2)
    p11 = np.empty(2)
    p12 = np.zeros(2)
    p22 = np.empty(2)
    for i in range(2):
        p11[i] = kf[6 + i]
        p22[i] = kf[8 + i]
    g_last = np.zeros(2)
    k_gyro_last = -1
    t_gyro_last = 0.0
    hold = np.zeros(2)          # fsc mode: last frame's star-position measurement
    # per-frame accumulators of the gyro pseudo-measurement
    dg = np.zeros((n_fr, 2))      # sum a_j g_j dt_j
    db = np.zeros((n_fr, 2))      # sum a_j (g_j - b^) dt_j  (inflate reading)
    tau = np.zeros(n_fr)          # sum a_j dt_j
    varw = np.zeros((n_fr, 2))    # sum a_j^2 N^2 dt_j
    m1 = np.zeros((n_fr, 2))      # cross-covariance cov(x_prior, w): d and b components
    m2 = np.zeros((n_fr, 2))
    j_done = np.zeros(n_fr, np.int64)  # first gyro sample not yet in a frame's terms
    # frames pending together: each one's accumulated gyro noise w has a mean ``wm`` (given
    # the frames delivered since it started) and a covariance ``cw`` with the next frames'
    n_off = _max_overlap(f_start, f_deliv)
    wm = np.zeros((n_fr, 2))
    cw = np.zeros((n_fr, n_off, 2))
    hw = np.zeros(n_off)          # per delivery: cov(w of a later pending frame, innovation)
    i_first = 0                   # first frame not yet delivered
    i_next = 0                    # first frame whose exposure has not started
    fused = mode == MODE_FSC_GYRO
    eb0 = np.empty(SEGMENT_TICKS)  # the estimate ed for each tick of a segment
    eb1 = np.empty(SEGMENT_TICKS)
    n_ring = _ring_ticks(f_start, f_deliv)
    mask = n_ring - 1
    yr0 = np.empty(n_ring)        # ring of the FSM image shift y per tick (slot k & mask)
    yr1 = np.empty(n_ring)
    ur0 = np.empty(n_ring)        # ring of the held, saturated command per tick
    ur1 = np.empty(n_ring)
    j = 0                         # next gyro sample
    n_used = 0
    k_seg = 0
    while k_seg < n:
        k = k_seg
        # gyro sample(s) at the segment's first tick, before its deliveries
        if fused:
            i_next = _open_exposures(i_next, k, j, f_start, j_done)
            while j < n_gyro and g_tick[j] == k:
                _gyro_sample(j, g_rate, g_dt, kf, kd, kb, p11, p12, p22, g_last, est_rec, rec)
                k_gyro_last = k
                t_gyro_last = g_time[j]
                j += 1
        # deliveries: exposure sums from the ring (every exposure tick is < k)
        updated = False
        if fused and delay_mode == 0 and i_first < n_fr and f_deliv[i_first] <= k:
            for i in range(i_first, i_next):   # pending frames: terms up to this tick
                for i2 in range(i + 1, i_next):
                    _pair_terms(i, i2, j, g_tick, g_dt, f_start, f_end, kf, j_done, cw)
            for i in range(i_first, i_next):
                _pseudo_terms(i, j, g_tick, g_rate, g_dt, f_start, f_end, kf, kb, j_done,
                              dg, db, tau, varw, m1, m2)
        while i_first < n_fr and f_deliv[i_first] <= k:
            i = i_first
            ne = f_end[i] - f_start[i]
            sc0, sc1, sy0, sy1 = _exposure_sums(d, yr0, yr1, mask, f_start[i], f_end[i])
            for a in range(2):
                zsum = 0.0
                cbar = (sc0 if a == 0 else sc1) / ne
                for cam in range(n_cam):
                    zsum += _quantize(cbar + f_noise[cam, i, a], quantum)
                z = zsum / n_cam
                frames_z[i, a] = z
                zd = z - (sy0 if a == 0 else sy1) / ne   # FGS-off star position, exposure mean
                if mode == MODE_FSC:
                    hold[a] = zd
                elif mode == MODE_FSC_GYRO:
                    r = kf[4 + a]
                    if delay_mode == 1:        # ignore the delay
                        zt, h2, mm1, mm2 = zd, 0.0, 0.0, 0.0
                    elif weighting == 0:       # exact pseudo-measurement
                        zt, h2, mm1, mm2 = zd + dg[i, a], tau[i], m1[i, a], m2[i, a]
                        r += varw[i, a]
                    else:                      # inflate (paper's literal weighting)
                        t_mid = 0.5 * (f_start[i] + f_end[i] - 1)
                        zt, h2, mm1, mm2 = zd + db[i, a], 0.0, 0.0, 0.0
                        r += kf[a] * (k - t_mid) * dt
                    n1 = p11[a] + h2 * p12[a] + mm1
                    n2 = p12[a] + h2 * p22[a] + mm2
                    s = (p11[a] + 2.0 * h2 * p12[a] + h2 * h2 * p22[a] + r
                         + 2.0 * (mm1 + h2 * mm2))
                    g1 = n1 / s
                    g2 = n2 / s
                    innov = zt - kd[a] - h2 * kb[a] - wm[i, a]
                    # the later pending frames' noise w2 (joint Gaussian with the state):
                    # cov(w2, innovation) = H M2 + cov(w, w2), then the same update as x
                    n_p = i_next - i - 1
                    for o in range(n_p):
                        i2 = i + 1 + o
                        hw[o] = m1[i2, a] + h2 * m2[i2, a] + cw[i, o, a]
                    kd[a] += g1 * innov
                    kb[a] += g2 * innov
                    p11[a] -= g1 * n1
                    p12[a] -= g1 * n2
                    p22[a] -= g2 * n2
                    for o in range(n_p):
                        i2 = i + 1 + o
                        gw = hw[o] / s
                        wm[i2, a] += gw * innov
                        m1[i2, a] -= g1 * hw[o]
                        m2[i2, a] -= g2 * hw[o]
                        varw[i2, a] -= gw * hw[o]
                        for o2 in range(o + 1, n_p):
                            cw[i2, o2 - o - 1, a] -= gw * hw[o2]
                    updated = True
            n_used += 1
            i_first += 1
        if updated and rec and j > 0 and k_gyro_last == k:
            _record(est_rec, j - 1, kd, kb, p11, p12, p22)
        # segment end: the next delivery, the block end
        k_stop = min(n, (k_seg // SEGMENT_TICKS + 1) * SEGMENT_TICKS)
        if i_first < n_fr:
            k_stop = min(k_stop, f_deliv[i_first])
        m = k_stop - k_seg
        # 4. estimate of the FGS-off star position per tick (the residual estimate is
        # e = ed + y), into the buffer, so the tick loop below has no sensor branches
        if mode == MODE_IDEAL:
            for i in range(m):
                eb0[i] = d[k_seg + i, 0]
                eb1[i] = d[k_seg + i, 1]
        elif mode == MODE_FSC:
            for i in range(m):
                eb0[i] = hold[0]
                eb1[i] = hold[1]
        else:
            # run the gyro ahead over the segment: ed = d^ + (g_last - b^)(t - t_gyro)
            # (the filter in scalars here: b^ is constant inside a segment)
            st = (kd[0], kd[1], p11[0], p11[1], p12[0], p12[1], p22[0], p22[1])
            kb0 = kb[0]
            kb1 = kb[1]
            base0 = st[0]
            base1 = st[1]
            slope0 = g_last[0]
            slope1 = g_last[1]
            k_g = g_tick[j] if j < n_gyro else n
            for k in range(k_seg, k_stop):
                if k == k_g:
                    i_next = _open_exposures(i_next, k, j, f_start, j_done)
                    while j < n_gyro and g_tick[j] == k:
                        st, slope0, slope1 = _gyro_step(j, g_rate, g_dt, kf, kb0, kb1, st)
                        if rec:
                            kd[0], kd[1], p11[0], p11[1], p12[0], p12[1], p22[0], p22[1] = st
                            _record(est_rec, j, kd, kb, p11, p12, p22)
                        k_gyro_last = k
                        t_gyro_last = g_time[j]
                        j += 1
                    k_g = g_tick[j] if j < n_gyro else n
                    base0 = st[0]
                    base1 = st[1]
                lag = k * dt - t_gyro_last
                eb0[k - k_seg] = base0 + slope0 * lag
                eb1[k - k_seg] = base1 + slope1 * lag
            kd[0], kd[1], p11[0], p11[1], p12[0], p12[1], p22[0], p22[1] = st
            g_last[0] = slope0
            g_last[1] = slope1
        rb = k_seg & mask               # ring slot of the segment's first tick
        if shape == 1:     # LQI: integral states, full state feedback, no error feed-through
            state, counts = _ticks(m, rb, eb0, eb1, yr0, yr1, ur0, ur1, ad, bd, cm, gm, aw,
                                   u_limit, n_ctrl, state, counts,
                                   False, True, True, False, True, False, True, False)
        elif shape == 2:   # P / PID: error feed-through, per-axis states
            state, counts = _ticks(m, rb, eb0, eb1, yr0, yr1, ur0, ur1, ad, bd, cm, gm, aw,
                                   u_limit, n_ctrl, state, counts,
                                   False, True, True, True, True, n4, True, False)
        else:
            state, counts = _ticks(m, rb, eb0, eb1, yr0, yr1, ur0, ur1, ad, bd, cm, gm, aw,
                                   u_limit, n_ctrl, state, counts,
                                   store, False, c_sel, e_out, z_diag, n4, x_out, x_state)
        if store:
            for i in range(m):
                k = k_seg + i
                residual[k, 0] = d[k, 0] + yr0[rb + i]
                residual[k, 1] = d[k, 1] + yr1[rb + i]
                command[k, 0] = ur0[rb + i]
                command[k, 1] = ur1[rb + i]
                estimate[k, 0] = eb0[i] + yr0[rb + i]
                estimate[k, 1] = eb1[i] + yr1[rb + i]
        # a finished block: its window statistics (ticks >= k0), from the ring
        if k_stop == n or k_stop % SEGMENT_TICKS == 0:
            k_lo = max(k0, k_stop - 1 - (k_stop - 1) % SEGMENT_TICKS)
            if k_lo < k_stop:
                if k_lo == k0:
                    ref[0] = d[k0, 0] + yr0[k0 & mask]
                    ref[1] = d[k0, 1] + yr1[k0 & mask]
                    ref[2] = d[k0, 0]
                    ref[3] = d[k0, 1]
                _block_window(d, yr0, yr1, k_lo, k_lo & mask, k_stop - k_lo, ref, win)
        k_seg = k_stop
    stats = np.array([float(counts[1]), float(counts[2]), float(n_used)])
    win[4, 0] = state[10]
    win[4, 1] = state[11]
    win[5, 0] = ref[0]
    win[5, 1] = ref[1]
    win[8, 0] = ref[2]
    win[8, 1] = ref[3]
    return residual, command, estimate, frames_z, stats, win
