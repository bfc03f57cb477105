"""The sensor side of the simulation kernel: gyro propagation, FSC deliveries, Kalman updates.

Compiled (numba) functions called by :mod:`fgs_verify.sim.kernel` once per segment (a run of
ticks between FSC deliveries); the gyro ones are shared by every tick-loop variant (they
compile once whatever controller shape a run uses), the delivery update
(:func:`deliver_frames`) is inlined into each variant (a call per delivery cost ~4 %).

The filter state lives in one array updated in place, ``kst`` (6, 2): rows :data:`KD`,
:data:`KB` the estimates d^, b^ per axis, :data:`P11`, :data:`P12`, :data:`P22` the
covariance, :data:`G_LAST` the last bias-corrected gyro rate. Per frame ``i`` (M frames),
``facc`` (M, 6, 2): rows :data:`DG`, :data:`DB`, :data:`VARW`, :data:`M1`, :data:`M2`,
:data:`WM` (the gyro pseudo-measurement sums, their noise, its cross-covariance with the
state and the pending frames' noise means), with ``tau`` (M,), ``j_done`` (M,) int and
``cw`` (M, n_off, 2) (see :func:`deliver_frames`). Few array arguments keep the calls cheap.
"""

from __future__ import annotations

import math

from numba import njit

MODE_IDEAL, MODE_FSC, MODE_FSC_GYRO = 0, 1, 2
SENSOR_MODES = {"ideal": MODE_IDEAL, "fsc": MODE_FSC, "fsc+gyro": MODE_FSC_GYRO}

#: Rows of the filter state ``kst`` and of the per-frame accumulators ``facc``.
KD, KB, P11, P12, P22, G_LAST = 0, 1, 2, 3, 4, 5
DG, DB, VARW, M1, M2, WM = 0, 1, 2, 3, 4, 5

#: Ticks per block: segments never cross a block boundary (a power of two; bounds the
#: per-segment estimate buffer, and a block's window statistics are taken while in cache).
SEGMENT_TICKS = 2048


@njit(cache=True, error_model="numpy")
def _quantize(v, q):
    if q > 0.0:
        return math.floor(v / q + 0.5) * q
    return v


@njit(cache=True, error_model="numpy")
def ring_ticks(f_start, f_deliv):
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


@njit(cache=True, error_model="numpy")
def record(est_rec, j, kst):
    """Row ``j`` of the estimator trace: [d^, b^, P_dd, P_db, P_bb] per axis."""
    for a in range(2):
        for r in range(5):
            est_rec[j, a, r] = kst[r, a]


@njit(cache=True, error_model="numpy", inline="always")
def _open_exposures(i_next, k, j, f_start, j_done):
    """Advance ``i_next`` past the frames whose exposure has started by tick ``k``; their
    pseudo-measurement terms start with gyro sample ``j``. Returns the new ``i_next``."""
    while i_next < f_start.shape[0] and f_start[i_next] <= k:
        j_done[i_next] = j
        i_next += 1
    return i_next


@njit(cache=True, error_model="numpy", inline="always")
def _put_state(kst, st):
    """Write the scalar filter state ``st`` (see :func:`_gyro_step`) back into ``kst``."""
    (kst[KD, 0], kst[KD, 1], kst[P11, 0], kst[P11, 1], kst[P12, 0], kst[P12, 1], kst[P22, 0],
     kst[P22, 1]) = st


@njit(cache=True, error_model="numpy")
def gyro_at_tick(k, j, i_next, g_tick, g_rate, g_dt, f_start, kf, kst, j_done, est_rec):
    """At a segment's first tick ``k``: open the exposures started by then, then propagate
    the filter through the gyro samples at ``k`` (from sample ``j``), recording them if
    ``est_rec`` has rows. Returns ``(j, i_next)`` after them."""
    i_next = _open_exposures(i_next, k, j, f_start, j_done)
    rec = est_rec.shape[0] > 0
    while j < g_tick.shape[0] and g_tick[j] == k:
        st = (kst[KD, 0], kst[KD, 1], kst[P11, 0], kst[P11, 1], kst[P12, 0], kst[P12, 1],
              kst[P22, 0], kst[P22, 1])
        st, kst[G_LAST, 0], kst[G_LAST, 1] = _gyro_step(j, g_rate, g_dt, kf, kst[KB, 0],
                                                        kst[KB, 1], st)
        _put_state(kst, st)
        if rec:
            record(est_rec, j, kst)
        j += 1
    return j, i_next


@njit(cache=True, error_model="numpy")
def gyro_ahead(k_seg, k_stop, j, i_next, t_gyro_last, g_tick, g_time, g_rate, g_dt, f_start,
               kf, kst, j_done, est_rec, dt, eb0, eb1):
    """Run the gyro ahead over the segment ``[k_seg, k_stop)``: the estimate of the FGS-off
    star position ``ed = d^ + (g_last - b^)(t - t_gyro)`` per tick into ``eb0``, ``eb1``
    (slot ``k - k_seg``), the samples inside it propagated (the filter in scalars: ``b^`` is
    constant inside a segment). Returns ``(j, i_next, t_gyro_last, k_gyro_last)`` (the last
    is -1 when no sample arrived)."""
    n_gyro = g_tick.shape[0]
    rec = est_rec.shape[0] > 0
    k_gyro_last = -1
    st = (kst[KD, 0], kst[KD, 1], kst[P11, 0], kst[P11, 1], kst[P12, 0], kst[P12, 1],
          kst[P22, 0], kst[P22, 1])
    kb0 = kst[KB, 0]
    kb1 = kst[KB, 1]
    base0 = st[0]
    base1 = st[1]
    slope0 = kst[G_LAST, 0]
    slope1 = kst[G_LAST, 1]
    k_g = g_tick[j] if j < n_gyro else k_stop
    for k in range(k_seg, k_stop):
        if k == k_g:
            i_next = _open_exposures(i_next, k, j, f_start, j_done)
            while j < n_gyro and g_tick[j] == k:
                st, slope0, slope1 = _gyro_step(j, g_rate, g_dt, kf, kb0, kb1, st)
                if rec:
                    _put_state(kst, st)
                    record(est_rec, j, kst)
                k_gyro_last = k
                t_gyro_last = g_time[j]
                j += 1
            k_g = g_tick[j] if j < n_gyro else k_stop
            base0 = st[0]
            base1 = st[1]
        lag = k * dt - t_gyro_last
        eb0[k - k_seg] = base0 + slope0 * lag
        eb1[k - k_seg] = base1 + slope1 * lag
    _put_state(kst, st)
    kst[G_LAST, 0] = slope0
    kst[G_LAST, 1] = slope1
    return j, i_next, t_gyro_last, k_gyro_last


@njit(cache=True, error_model="numpy", inline="always")
def _pseudo_terms(i, j_end, g_tick, g_rate, g_dt, f_start, f_end, kf, kst, j_done, facc, tau):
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
        facc[i, DG, a] += sg
        facc[i, DB, a] += sg - kst[KB, a] * sah
        facc[i, VARW, a] += kf[a] * saah
        facc[i, M1, a] -= facc[i, M2, a] * sh + kf[a] * sah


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
def max_overlap(f_start, f_deliv):
    """Most frames whose exposure has started by another frame's delivery (at least 1)."""
    most = 1
    nxt = 0
    for i in range(f_start.shape[0]):
        while nxt < f_start.shape[0] and f_start[nxt] <= f_deliv[i]:
            nxt += 1
        most = max(most, nxt - i - 1)
    return most


# inlined into each tick-loop variant: a call per delivery cost ~4 % of a run
@njit(cache=True, error_model="numpy", inline="always")
def deliver_frames(k, i_first, i_next, j, mode, d, yr0, yr1, mask, f_start, f_end, f_deliv,
                   f_noise, quantum, frames_z, hold, g_tick, g_rate, g_dt, kf, weighting,
                   delay_mode, dt, kst, facc, tau, j_done, cw, hw):
    """The FSC frames delivered by tick ``k`` (from ``i_first``; ``i_next`` frames have
    started, ``j`` gyro samples are in): exposure mean of ``c`` from the ring ``yr*`` plus
    noise per camera, quantised, averaged over cameras (``frames_z``); the FSM's mean shift
    over the exposure removed; then hold (fsc, into ``hold``) or the Kalman update with the
    frame's gyro pseudo-measurement (fsc+gyro; frames pending together are updated jointly
    through ``facc[:, WM]`` / ``cw`` / ``hw``). Returns ``(i_first, frames delivered, updated)``."""
    n_fr = f_start.shape[0]
    n_cam = f_noise.shape[0]
    fused = mode == MODE_FSC_GYRO
    updated = False
    n_done = 0
    if fused and delay_mode == 0 and i_first < n_fr and f_deliv[i_first] <= k:
        for i in range(i_first, i_next):   # pending frames: terms up to this tick
            for i2 in range(i + 1, i_next):
                _pair_terms(i, i2, j, g_tick, g_dt, f_start, f_end, kf, j_done, cw)
        for i in range(i_first, i_next):
            _pseudo_terms(i, j, g_tick, g_rate, g_dt, f_start, f_end, kf, kst, j_done,
                          facc, tau)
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
            elif fused:
                r = kf[4 + a]
                if delay_mode == 1:        # ignore the delay
                    zt, h2, mm1, mm2 = zd, 0.0, 0.0, 0.0
                elif weighting == 0:       # exact pseudo-measurement
                    zt, h2 = zd + facc[i, DG, a], tau[i]
                    mm1, mm2 = facc[i, M1, a], facc[i, M2, a]
                    r += facc[i, VARW, a]
                else:                      # inflate (paper's literal weighting)
                    t_mid = 0.5 * (f_start[i] + f_end[i] - 1)
                    zt, h2, mm1, mm2 = zd + facc[i, DB, a], 0.0, 0.0, 0.0
                    r += kf[a] * (k - t_mid) * dt
                n1 = kst[P11, a] + h2 * kst[P12, a] + mm1
                n2 = kst[P12, a] + h2 * kst[P22, a] + mm2
                s = (kst[P11, a] + 2.0 * h2 * kst[P12, a] + h2 * h2 * kst[P22, a] + r
                     + 2.0 * (mm1 + h2 * mm2))
                g1 = n1 / s
                g2 = n2 / s
                innov = zt - kst[KD, a] - h2 * kst[KB, a] - facc[i, WM, a]
                # the later pending frames' noise w2 (joint Gaussian with the state):
                # cov(w2, innovation) = H M2 + cov(w, w2), then the same update as x
                n_p = i_next - i - 1
                for o in range(n_p):
                    i2 = i + 1 + o
                    hw[o] = facc[i2, M1, a] + h2 * facc[i2, M2, a] + cw[i, o, a]
                kst[KD, a] += g1 * innov
                kst[KB, a] += g2 * innov
                kst[P11, a] -= g1 * n1
                kst[P12, a] -= g1 * n2
                kst[P22, a] -= g2 * n2
                for o in range(n_p):
                    i2 = i + 1 + o
                    gw = hw[o] / s
                    facc[i2, WM, a] += gw * innov
                    facc[i2, M1, a] -= g1 * hw[o]
                    facc[i2, M2, a] -= g2 * hw[o]
                    facc[i2, VARW, a] -= gw * hw[o]
                    for o2 in range(o + 1, n_p):
                        cw[i2, o2 - o - 1, a] -= gw * hw[o2]
                updated = True
        n_done += 1
        i_first += 1
    return i_first, n_done, updated
