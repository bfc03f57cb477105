"""The simulation kernel: one numba function that steps the closed loop on integer ticks.

Time is ``t_k = k * dt`` (never a running float sum). Per tick ``k``, in this order:

1. ``y = C x`` the FSM image shift, ``c = d_k + y`` the true residual centroid (arcsec).
2. Gyro sample (if one arrives at ``k``, mode fsc+gyro): Kalman propagate; every FSC frame
   whose exposure has started accumulates its gyro pseudo-measurement terms.
3. FSC exposures: running sums of ``c`` and ``y``; an exposure ``[start, end)`` takes the
   difference of the sums at its end and start ticks.
4. FSC frames delivered at ``k``: exposure mean of ``c`` + noise per camera, quantised
   ``floor(v/q + 0.5) q``, averaged over cameras; the FSM's mean shift is removed, giving a
   measurement of the FGS-off star position; Kalman update (fsc+gyro) or hold (fsc).
5. Centroid-error estimate ``e = ed + y`` with ``ed`` the FGS-off star position: ideal ->
   the true ``d_k``; fsc -> the last frame (held); fsc+gyro -> ``d^ + (g_last - b^)(t -
   t_gyro)``. The FSM angle is taken as known (strain gauges / its model).
6. Controller update every ``n_ctrl`` ticks: ``u = Cc xc + Dc w``, saturation, ``xc`` update
   with anti-windup (see :mod:`fgs_verify.control.discrete`); the command is held between.
7. Online window statistics, optional recording; plant update ``x <- Ad x + Bd u`` (exact
   ZOH).

How it is fast (results are those of the tick order above, bit for bit): the ticks are run
in *segments* that hold no FSC frame event after their first tick (and end at the window
start). Frame events (steps 3-4) and the first tick's gyro samples run at a segment's start;
the other gyro samples of the segment do not depend on the loop (the filter only sees the
loop through frames), so they are run ahead and leave ``ed`` per tick in a small buffer;
the plant / controller loop of the segment then has no sensor branches. Work that only
matters at some ticks is done only there (max |u| at controller updates, exposure sums only
with FSC frames, the input jitter's statistics in an open-loop pass), and structural
zeros (the FSM's C, the controller's error feed-through / axis coupling) are skipped, which
leaves every sum unchanged.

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


@njit(cache=True, error_model="numpy")
def _quantize(v, q):
    if q > 0.0:
        return math.floor(v / q + 0.5) * q
    return v


#: Ticks per segment of the inner loop (bounds the estimate buffer; stays in L1).
SEGMENT_TICKS = 2048


@njit(cache=True, error_model="numpy", inline="always")
def _gyro_sample(j, k, g_rate, g_dt, f_start, f_end, i_first, i_next, kf, weighting,
                 delay_mode, kd, kb, p11, p12, p22, g_last, dg, db, tau, varw, m1, m2,
                 est_rec, rec):
    """Gyro sample ``j`` at tick ``k``: pseudo-measurement terms of the pending frames
    ``[i_first, i_next)``, then the per-axis propagation (arrays updated in place)."""
    h = g_dt[j]
    if delay_mode == 0:
        for i in range(i_first, i_next):          # pseudo-measurement terms
            if k >= f_end[i]:                     # whole exposure before this sample
                frac = 1.0
            else:
                frac = (k - f_start[i]) / (f_end[i] - f_start[i])
                if frac <= 0.0:
                    continue
            if weighting == 0:
                for a in range(2):
                    qh = kf[a] * h
                    dg[i, a] += frac * g_rate[j, a] * h
                    varw[i, a] += frac * frac * qh
                    m1[i, a] = m1[i, a] - h * m2[i, a] - frac * qh
            else:
                for a in range(2):
                    db[i, a] += frac * (g_rate[j, a] - kb[a]) * h
            tau[i] += frac * h
    for a in range(2):                            # propagate
        g = g_rate[j, a]
        kd[a] += (g - kb[a]) * h
        p11[a] = p11[a] - 2.0 * h * p12[a] + h * h * p22[a] + kf[a] * h
        p12[a] = p12[a] - h * p22[a]
        p22[a] = p22[a] + kf[2 + a] * h
        g_last[a] = g - kb[a]
    if rec:
        for a in range(2):
            est_rec[j, a, 0] = kd[a]
            est_rec[j, a, 1] = kb[a]
            est_rec[j, a, 2] = p11[a]
            est_rec[j, a, 3] = p12[a]
            est_rec[j, a, 4] = p22[a]


@njit(cache=True, error_model="numpy")
def run_kernel(ad, bd, cm, gm, aw, cflags, n_ctrl, u_limit, d, mode,
               g_tick, g_time, g_rate, g_dt, f_start, f_end, f_deliv, f_noise, quantum,
               kf, weighting, delay_mode, dt, est_rec, store, k0):
    """Run the loop. Shapes: ``ad`` (4,4), ``bd`` (4,2), ``cm`` (2,4); ``d`` (N,2) arcsec;
    gyro ``g_tick`` (K,) int64 increasing (first tick at or after the sample time),
    ``g_time`` (K,) sample times s, ``g_rate`` (K,2) arcsec/s, ``g_dt`` (K,) s;
    frames ``f_start``/``f_end`` (M,) exposure ticks [start, end), ``f_deliv`` (M,) >= end,
    all non-decreasing; ``f_noise`` (C,M,2) arcsec; ``kf`` (10,) see EstimatorDesign;
    ``est_rec`` (K,2,5) or (0,2,5): per gyro sample [d^, b^, P_dd, P_db, P_bb] per axis.

    ``store``: write the per-tick signals (else they are returned empty, shape (0, 2): the
    fast path for Monte Carlo); ``k0``: first tick of the exposure window for the online
    statistics.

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
    s0 = s1 = q0 = q1 = ref0 = ref1 = um0 = um1 = 0.0
    ds0 = ds1 = dq0 = dq1 = dref0 = dref1 = 0.0
    lo0 = lo1 = np.inf
    hi0 = hi1 = -np.inf
    frames_z = np.full((n_fr, 2), np.nan)
    x0 = x1 = x2 = x3 = 0.0
    a00, a01, a02, a03 = ad[0, 0], ad[0, 1], ad[0, 2], ad[0, 3]
    a10, a11, a12, a13 = ad[1, 0], ad[1, 1], ad[1, 2], ad[1, 3]
    a20, a21, a22, a23 = ad[2, 0], ad[2, 1], ad[2, 2], ad[2, 3]
    a30, a31, a32, a33 = ad[3, 0], ad[3, 1], ad[3, 2], ad[3, 3]
    b00, b01, b10, b11 = bd[0, 0], bd[0, 1], bd[1, 0], bd[1, 1]
    b20, b21, b30, b31 = bd[2, 0], bd[2, 1], bd[3, 0], bd[3, 1]
    c00, c01, c02, c03 = cm[0, 0], cm[0, 1], cm[0, 2], cm[0, 3]
    c10, c11, c12, c13 = cm[1, 0], cm[1, 1], cm[1, 2], cm[1, 3]
    # C = [[c00, 0, 0, 0], [0, 0, c12, 0]] (the FSM: image shift = J x angle): skip the zeros
    c_sel = (c01 == 0.0 and c02 == 0.0 and c03 == 0.0 and c10 == 0.0 and c11 == 0.0
             and c13 == 0.0)
    countdown = 1                 # controller updates at k = 0, n_ctrl, 2 n_ctrl, ...
    n_xc = cflags[0]
    x_out = cflags[1] != 0
    x_state = cflags[2] != 0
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
    # structural zeros of this controller (fixed for the run, so the branches are always
    # predicted; skipping an exact 0 * v term leaves every sum unchanged):
    # e_out: the command uses the error directly (P, PID; not LQR, which integrates it);
    # z_diag: each state row reads only its own axis (state i belongs to axis i % 2).
    e_out = g04 != 0.0 or g05 != 0.0 or g14 != 0.0 or g15 != 0.0
    z_diag = (g21 == 0.0 and g23 == 0.0 and g25 == 0.0 and g30 == 0.0 and g32 == 0.0
              and g34 == 0.0 and g41 == 0.0 and g43 == 0.0 and g45 == 0.0 and g50 == 0.0
              and g52 == 0.0 and g54 == 0.0)
    w00, w01, w10, w11 = aw[0, 0], aw[0, 1], aw[1, 0], aw[1, 1]
    w20, w21, w30, w31 = aw[2, 0], aw[2, 1], aw[3, 0], aw[3, 1]
    z0 = z1 = z2 = z3 = 0.0       # controller state (zero-padded to 4)
    us0 = us1 = 0.0               # held (saturated) command, rad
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
    base0 = base1 = slope0 = slope1 = 0.0
    # per-frame accumulators
    sum_c = np.zeros((n_fr, 2))
    sum_y = np.zeros((n_fr, 2))
    dg = np.zeros((n_fr, 2))      # sum a_j g_j dt_j
    db = np.zeros((n_fr, 2))      # sum a_j (g_j - b^) dt_j  (inflate reading)
    tau = np.zeros(n_fr)          # sum a_j dt_j
    varw = np.zeros((n_fr, 2))    # sum a_j^2 N^2 dt_j
    m1 = np.zeros((n_fr, 2))      # cross-covariance cov(x_prior, w): d and b components
    m2 = np.zeros((n_fr, 2))
    i_first = 0                   # first frame not yet delivered
    i_next = 0                    # first frame whose exposure has not started
    i_end = 0                     # first frame whose exposure has not ended
    cs0 = cs1 = cy0 = cy1 = 0.0   # running sums of c and y over ticks < k
    track = mode != MODE_IDEAL    # the running sums feed the FSC frames only
    fused = mode == MODE_FSC_GYRO
    eb0 = np.empty(SEGMENT_TICKS)  # fsc+gyro: the estimate ed for each tick of a segment
    eb1 = np.empty(SEGMENT_TICKS)
    next_event = 0                # next tick with an FSC frame event (start, end, delivery)
    j = 0                         # next gyro sample
    sat_count = 0
    n_updates = 0
    n_used = 0
    if k0 < n:
        dref0 = d[k0, 0]
        dref1 = d[k0, 1]
    k_seg = 0
    # Segments [k_seg, k_stop) hold no FSC frame event after their first tick. Frame events
    # and the gyro sample(s) of the first tick are handled first (order within a tick: exposure
    # ends, starts, gyro, deliveries); the gyro samples inside the segment do not depend on the
    # loop, so they are run ahead into the estimate buffer; then the plant / controller ticks.
    while k_seg < n:
        k = k_seg
        if k >= next_event:
            # exposure bookkeeping with running sums: sum over [start, end) = S(end) - S(start)
            while i_end < n_fr and f_end[i_end] <= k:
                sum_c[i_end, 0] += cs0
                sum_c[i_end, 1] += cs1
                sum_y[i_end, 0] += cy0
                sum_y[i_end, 1] += cy1
                i_end += 1
            while i_next < n_fr and f_start[i_next] <= k:
                sum_c[i_next, 0] = -cs0
                sum_c[i_next, 1] = -cs1
                sum_y[i_next, 0] = -cy0
                sum_y[i_next, 1] = -cy1
                i_next += 1
        # gyro sample(s) at the segment's first tick, before its deliveries
        if fused:
            while j < n_gyro and g_tick[j] == k:
                _gyro_sample(j, k, g_rate, g_dt, f_start, f_end, i_first, i_next, kf,
                             weighting, delay_mode, kd, kb, p11, p12, p22, g_last, dg, db,
                             tau, varw, m1, m2, est_rec, rec)
                k_gyro_last = k
                t_gyro_last = g_time[j]
                j += 1
        if k >= next_event:
            # deliveries
            updated = False
            while i_first < i_end and f_deliv[i_first] <= k:
                i = i_first
                ne = f_end[i] - f_start[i]
                for a in range(2):
                    zsum = 0.0
                    cbar = sum_c[i, a] / ne
                    for cam in range(n_cam):
                        zsum += _quantize(cbar + f_noise[cam, i, a], quantum)
                    z = zsum / n_cam
                    frames_z[i, a] = z
                    zd = z - sum_y[i, a] / ne       # FGS-off star position, exposure mean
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
                        innov = zt - kd[a] - h2 * kb[a]
                        kd[a] += g1 * innov
                        kb[a] += g2 * innov
                        p11[a] -= g1 * n1
                        p12[a] -= g1 * n2
                        p22[a] -= g2 * n2
                        for i2 in range(i + 1, i_next):   # other pending frames: (I - K H) M
                            hm = m1[i2, a] + h2 * m2[i2, a]
                            m1[i2, a] -= g1 * hm
                            m2[i2, a] -= g2 * hm
                        updated = True
                n_used += 1
                i_first += 1
            if updated and rec and j > 0 and k_gyro_last == k:
                for a in range(2):
                    est_rec[j - 1, a, 0] = kd[a]
                    est_rec[j - 1, a, 1] = kb[a]
                    est_rec[j - 1, a, 2] = p11[a]
                    est_rec[j - 1, a, 3] = p12[a]
                    est_rec[j - 1, a, 4] = p22[a]
            next_event = n
            if i_end < n_fr:
                next_event = min(next_event, f_end[i_end])
            if i_next < n_fr:
                next_event = min(next_event, f_start[i_next])
            if i_first < n_fr:
                next_event = min(next_event, f_deliv[i_first])
        # segment end: next frame event, the window start, the buffer size
        k_stop = min(next_event, n)
        if k_seg < k0 < k_stop:
            k_stop = k0
        if fused:
            k_stop = min(k_stop, k_seg + SEGMENT_TICKS)
        # 5. estimate of the FGS-off star position (the residual estimate is e = ed + y)
        if mode == MODE_FSC:
            base0 = hold[0]
            base1 = hold[1]
        elif fused:
            base0 = kd[0]
            base1 = kd[1]
            slope0 = g_last[0]
            slope1 = g_last[1]
            # run the gyro ahead over the segment: ed = d^ + (g_last - b^)(t - t_gyro)
            k_g = g_tick[j] if j < n_gyro else n
            for k in range(k_seg, k_stop):
                if k == k_g:
                    while j < n_gyro and g_tick[j] == k:
                        _gyro_sample(j, k, g_rate, g_dt, f_start, f_end, i_first, i_next,
                                     kf, weighting, delay_mode, kd, kb, p11, p12, p22,
                                     g_last, dg, db, tau, varw, m1, m2, est_rec, rec)
                        k_gyro_last = k
                        t_gyro_last = g_time[j]
                        j += 1
                    k_g = g_tick[j] if j < n_gyro else n
                    base0 = kd[0]
                    base1 = kd[1]
                    slope0 = g_last[0]
                    slope1 = g_last[1]
                lag = k * dt - t_gyro_last
                eb0[k - k_seg] = base0 + slope0 * lag
                eb1[k - k_seg] = base1 + slope1 * lag
        for k in range(k_seg, k_stop):
            # 1. outputs
            if c_sel:
                y0 = c00 * x0
                y1 = c12 * x2
            else:
                y0 = c00 * x0 + c01 * x1 + c02 * x2 + c03 * x3
                y1 = c10 * x0 + c11 * x1 + c12 * x2 + c13 * x3
            dk0 = d[k, 0]
            dk1 = d[k, 1]
            c0 = dk0 + y0
            c1 = dk1 + y1
            if track:
                cs0 += c0
                cs1 += c1
                cy0 += y0
                cy1 += y1
            if mode == MODE_IDEAL:
                ed0 = dk0
                ed1 = dk1
            elif mode == MODE_FSC:
                ed0 = base0
                ed1 = base1
            else:
                ed0 = eb0[k - k_seg]
                ed1 = eb1[k - k_seg]
            e0 = ed0 + y0
            e1 = ed1 + y1
            # 6. controller: G [xc; e; x] block by block, zero blocks skipped
            countdown -= 1
            if countdown == 0:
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
                if n_xc > 2:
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
                s0c = min(max(v0, -u_limit), u_limit)
                s1c = min(max(v1, -u_limit), u_limit)
                if s0c != v0 or s1c != v1:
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
            # 7. record and plant
            u0 = us0
            u1 = us1
            if store:
                residual[k, 0] = c0
                residual[k, 1] = c1
                command[k, 0] = u0
                command[k, 1] = u1
                estimate[k, 0] = e0
                estimate[k, 1] = e1
            if k >= k0:
                if k == k0:
                    ref0 = c0
                    ref1 = c1
                r0 = c0 - ref0
                r1 = c1 - ref1
                s0 += r0
                s1 += r1
                q0 += r0 * r0
                q1 += r1 * r1
                lo0 = min(lo0, c0)
                lo1 = min(lo1, c1)
                hi0 = max(hi0, c0)
                hi1 = max(hi1, c1)
            n0 = a00 * x0 + a01 * x1 + a02 * x2 + a03 * x3 + b00 * u0 + b01 * u1
            n1 = a10 * x0 + a11 * x1 + a12 * x2 + a13 * x3 + b10 * u0 + b11 * u1
            n2 = a20 * x0 + a21 * x1 + a22 * x2 + a23 * x3 + b20 * u0 + b21 * u1
            n3 = a30 * x0 + a31 * x1 + a32 * x2 + a33 * x3 + b30 * u0 + b31 * u1
            x0, x1, x2, x3 = n0, n1, n2, n3
        k_seg = k_stop
    # the input disturbance's window statistics (open loop: a separate pass, same order)
    if k0 < n:
        for k in range(k0, n):
            t0 = d[k, 0] - dref0
            t1 = d[k, 1] - dref1
            ds0 += t0
            ds1 += t1
            dq0 += t0 * t0
            dq1 += t1 * t1
    stats = np.array([float(sat_count), float(n_updates), float(n_used)])
    win = np.array([[s0, s1], [q0, q1], [lo0, lo1], [hi0, hi1], [um0, um1], [ref0, ref1],
                    [ds0, ds1], [dq0, dq1], [dref0, dref1]])
    return residual, command, estimate, frames_z, stats, win
