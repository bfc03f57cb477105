"""The simulation kernel: compiled (numba) loops that step the closed loop on integer ticks.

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
6. Plant update ``x <- Ad x + Bd u`` (exact ZOH); window statistics of ``c``. With an FSM
   command delay (``fsm.delay_s`` > 0) the plant reads the command from a delay line
   instead: ``x <- Ad x + B0 u[k-n] + B1 u[k-n-1]`` (:func:`_fsm_delay_line`, exact, see
   :func:`fgs_verify.plant.fsm.delayed_zoh`); without one, the loop is the one it was.

How it is fast (the results are those of the tick order above, up to the order in which
sums are taken): only the FSC deliveries act on the loop, so the ticks run in *segments*
between deliveries (and inside blocks of :data:`SEGMENT_TICKS`). At a segment's first tick
its gyro samples and deliveries are handled; the gyro samples inside the segment do not
depend on the loop (the filter sees the loop only through frames), so they are run ahead
and leave ``ed`` per tick in a buffer. A frame's pseudo-measurement terms are summed over
its gyro samples when a delivery needs them (:mod:`.kernel_sensors`), not per sample. The
plant / controller tick loop (:func:`_make_variant`) then has no sensor branches and keeps
nothing but its states: it writes ``y`` and ``u`` per tick into a ring buffer, from which a delivery
takes its exposure sums (the ring spans the longest exposure-start-to-delivery lag) and
each finished block its window statistics, while the block is still in cache. Structural
zeros (the FSM's C, the controller's error feed-through / axis coupling, a controller
running every tick) are constants of specialised copies of that loop for the shipped
controller shapes, so they cost nothing; dropping an exact ``0 * v`` term leaves every sum
unchanged, and the general loop gives the same bits. Saturation is a (rarely taken)
branch, which keeps min/max off the tick-to-tick dependency chain ``x -> u -> x``.
Measured by ``benchmarks/bench_sim.py`` (README, "Performance").

Compiled once, only what is used: the sensor / estimator side (:mod:`.kernel_sensors`) is
compiled once and shared; each tick-loop variant (:data:`VARIANTS`: LQI, P / PID, general) is
its own compiled function, made by :func:`_make_variant` with its structure flags as closure
constants (numba prunes the branches they decide before typing, so a variant compiles only
its own code) and compiled on its first call into numba's on-disk cache (the cache key holds
the constants; location ``NUMBA_CACHE_DIR``, see the README). :func:`run_kernel` picks the
variant from the controller's structure; storing the signals is a run-time flag of every
variant, so metrics-only and stored runs of one controller share one compiled variant.

The Kalman filter is written out here rather than calling filterpy: a per-step Python
filter costs ~5 µs per step, seconds per run. filterpy is the tests' oracle of the same
filter on the same inputs; python-control (``forced_response``) is the oracle of the loop.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .kernel_sensors import (
    MODE_FSC,
    MODE_FSC_GYRO,
    MODE_IDEAL,
    P11,
    P22,
    SEGMENT_TICKS,
    SENSOR_MODES,
    deliver_frames,
    gyro_ahead,
    gyro_at_tick,
    max_overlap,
    record,
    ring_ticks,
)

__all__ = ["SEGMENT_TICKS", "SENSOR_MODES", "fsm_delay_arrays", "loop_shape", "run_kernel",
           "structure_flags"]

#: Tick-loop variants: 0 the general loop, 1 LQI (integral states, full state feedback, no
#: error feed-through), 2 P / PID (error feed-through, per-axis states).
SHAPE_GENERAL, SHAPE_LQI, SHAPE_PID = 0, 1, 2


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


# --- FSM command delay (fsm.delay_s; kept apart from the loop's other code) -------------
@njit(cache=True, inline="always")
def _fsm_delay_line(dl, k, nd, u0, u1):
    """Push the held command of tick ``k`` into the delay line ``dl`` (L, 2), L a power of
    two > ``nd`` + 1, zeros before tick 0 (the FSM at rest), and return the commands of
    ticks ``k - nd`` and ``k - nd - 1`` (u[k-n] x, y, u[k-n-1] x, y)."""
    mask = dl.shape[0] - 1
    dl[k & mask, 0] = u0
    dl[k & mask, 1] = u1
    a = (k - nd) & mask
    b = (k - nd - 1) & mask
    return dl[a, 0], dl[a, 1], dl[b, 0], dl[b, 1]


def fsm_delay_arrays(fsm_delay) -> tuple[np.ndarray, int, np.ndarray, bool]:
    """The kernel's delay arguments for ``fsm_delay`` = None (no delay) or ``(bd_prev (4, 2),
    n_ticks)``: ``(B1 (4, 2), n, delay line (L, 2) zeros, on)``."""
    if fsm_delay is None:
        return np.zeros((4, 2)), 0, np.zeros((1, 2)), False
    bd_prev, nd = fsm_delay
    length = 1 << max(1, int(nd) + 1).bit_length()      # > nd + 1, a power of two
    return np.ascontiguousarray(bd_prev, dtype=np.float64), int(nd), np.zeros((length, 2)), True
# ------------------------------------------------------------------------------------------


def structure_flags(cm: np.ndarray, gm: np.ndarray, cflags: np.ndarray
                    ) -> tuple[bool, bool, bool, bool, bool, bool]:
    """Structural zeros of the FSM output ``cm`` (2, 4) and the padded controller ``gm``
    (6, 10), ``cflags`` (see :func:`fgs_verify.sim.loop.padded_controller`): ``(c_sel,
    e_out, z_diag, n4, x_out, x_state)``, the flags of the tick loop (:func:`_make_variant`).
    Skipping an exact
    ``0 * v`` term leaves every sum unchanged."""
    # C = [[c00, 0, 0, 0], [0, 0, c12, 0]] (the FSM: image shift = J x angle)
    c_sel = bool(cm[0, 1] == 0.0 and cm[0, 2] == 0.0 and cm[0, 3] == 0.0 and cm[1, 0] == 0.0
                 and cm[1, 1] == 0.0 and cm[1, 3] == 0.0)
    # the command uses the error directly (P, PID; not LQR, which integrates it)
    e_out = bool(np.any(gm[:2, 4:6] != 0.0))
    # each state row reads only its own axis (state i belongs to axis i % 2)
    rows, cols = np.indices((4, 6))
    z_diag = not bool(np.any(gm[2:6, :6][(rows + 2 + cols) % 2 == 1] != 0.0))
    return c_sel, e_out, z_diag, bool(cflags[0] > 2), bool(cflags[1] != 0), bool(cflags[2] != 0)


def loop_shape(flags: tuple[bool, ...], n_ctrl: int, specialise: bool = True) -> int:
    """The tick-loop variant for these :func:`structure_flags`: a specialised one for the
    shipped controllers when it applies (a controller update every tick), else
    :data:`SHAPE_GENERAL`."""
    c_sel, e_out, z_diag, n4, x_out, x_state = flags
    if not (specialise and n_ctrl == 1 and c_sel and z_diag and x_out and not x_state):
        return SHAPE_GENERAL
    if e_out:
        return SHAPE_PID
    return SHAPE_GENERAL if n4 else SHAPE_LQI


#: Structure flags fixed by each variant, in the order (every_tick, c_sel, e_out, z_diag,
#: n4, x_out, x_state); None: read at run time (see :func:`_make_variant`).
VARIANTS = {
    SHAPE_LQI: (True, True, False, True, False, True, False),
    SHAPE_PID: (True, True, True, True, None, True, False),
    SHAPE_GENERAL: (None, None, None, None, None, None, None),
}


def _make_variant(fixed: tuple[bool | None, ...]):
    """The compiled segment loop with the structure flags ``fixed`` (None: at run time).

    Per segment: the sensor events (:mod:`.kernel_sensors`), then the tick loop (steps 1,
    4-6) over its ``m`` ticks: it reads ``ed`` from ``eb*`` [0, m) and writes ``y`` and the
    command into the rings ``yr*`` / ``ur*`` at slots ``rb ..``; the plant state ``x0..x3``,
    controller state ``z0..z3``, held command ``us*``, its running max ``um*``, the update
    countdown and the counts are scalars carried across segments. The structure flags
    (``every_tick``: n_ctrl == 1; ``c_sel``: C reads only x0, x2; ``e_out``: the command
    reads the error; ``z_diag``: each controller state reads its own axis; ``n4``: four
    controller states; ``x_out`` / ``x_state``: command / state rows read the FSM state)
    skip structural zeros; fixed ones are closure constants, so numba drops the code they
    rule out before typing it (the variant compiles only its own loop)."""
    (k_every, k_csel, k_eout, k_zdiag, k_n4, k_xout, k_xstate) = (
        False if f is None else f for f in fixed)
    (r_every, r_csel, r_eout, r_zdiag, r_n4, r_xout, r_xstate) = (f is None for f in fixed)

    def run(ad, bd, cm, gm, aw, n_ctrl, u_limit, d, mode, g_tick, g_time, g_rate, g_dt,
            f_start, f_end, f_deliv, f_noise, quantum, kf, weighting, delay_mode, dt,
            est_rec, store, k0, rt, dbp, dnd, dline, delayed):
        """:func:`run_kernel` for one variant; ``rt`` the run-time structure flags; ``dbp``,
        ``dnd``, ``dline``, ``delayed``: the FSM command delay (:func:`fsm_delay_arrays`)."""
        # flags: closure constants (their branches are pruned) or read from ``rt``
        if r_every:
            every_tick = rt[0]
        else:
            every_tick = k_every
        if r_csel:
            c_sel = rt[1]
        else:
            c_sel = k_csel
        if r_eout:
            e_out = rt[2]
        else:
            e_out = k_eout
        if r_zdiag:
            z_diag = rt[3]
        else:
            z_diag = k_zdiag
        if r_n4:
            n4 = rt[4]
        else:
            n4 = k_n4
        if r_xout:
            x_out = rt[5]
        else:
            x_out = k_xout
        if r_xstate:
            x_state = rt[6]
        else:
            x_state = k_xstate
        store_u = store
        n = d.shape[0]
        n_fr = f_start.shape[0]
        n_gyro = g_tick.shape[0]
        rec = est_rec.shape[0] > 0
        ns = n if store else 0
        residual = np.empty((ns, 2))
        command = np.empty((ns, 2))
        estimate = np.empty((ns, 2))
        win = np.zeros((9, 2))        # window statistics, see run_kernel
        win[2, 0] = np.inf
        win[2, 1] = np.inf
        win[3, 0] = -np.inf
        win[3, 1] = -np.inf
        ref = np.zeros(4)             # [c_ref x, y, d_ref x, y]: values at tick k0
        frames_z = np.empty((n_fr, 2))
        frames_z[:] = np.nan
        # Kalman state per axis (rows of kernel_sensors): d, b; P = [[p11, p12], [p12, p22]];
        # the last bias-corrected gyro rate
        kst = np.zeros((6, 2))
        for i in range(2):
            kst[P11, i] = kf[6 + i]
            kst[P22, i] = kf[8 + i]
        k_gyro_last = -1
        t_gyro_last = 0.0
        hold = np.zeros(2)          # fsc mode: last frame's star-position measurement
        # per-frame accumulators of the gyro pseudo-measurement (see kernel_sensors)
        facc = np.zeros((n_fr, 6, 2))
        tau = np.zeros(n_fr)
        j_done = np.zeros(n_fr, np.int64)
        n_off = max_overlap(f_start, f_deliv)
        cw = np.zeros((n_fr, n_off, 2))
        hw = np.zeros(n_off)
        # (int64 zeros, not literals: the helpers then compile once, for int64 arguments)
        i_first = np.int64(0)         # first frame not yet delivered
        i_next = np.int64(0)          # first frame whose exposure has not started
        fused = mode == MODE_FSC_GYRO
        eb0 = np.empty(SEGMENT_TICKS)  # the estimate ed for each tick of a segment
        eb1 = np.empty(SEGMENT_TICKS)
        n_ring = ring_ticks(f_start, f_deliv)
        mask = n_ring - 1
        yr0 = np.empty(n_ring)        # ring of the FSM image shift y per tick (slot k & mask)
        yr1 = np.empty(n_ring)
        ur0 = np.empty(n_ring)        # ring of the held, saturated command per tick
        ur1 = np.empty(n_ring)
        # the plant / controller states (see _ticks_doc)
        x0 = x1 = x2 = x3 = z0 = z1 = z2 = z3 = us0 = us1 = um0 = um1 = 0.0
        p0 = p1 = 0.0                 # the delayed command u[k-n-1] (FSM delay only)
        countdown = 1        # controller updates at k = 0, n_ctrl, ...
        sat_count = 0
        n_updates = 0
        j = np.int64(0)               # next gyro sample
        n_used = 0
        k_seg = np.int64(0)
        while k_seg < n:
            k = k_seg
            # gyro sample(s) at the segment's first tick, before its deliveries
            if fused and ((j < n_gyro and g_tick[j] == k)
                          or (i_next < n_fr and f_start[i_next] <= k)):
                j_new, i_next = gyro_at_tick(k, j, i_next, g_tick, g_rate, g_dt, f_start, kf,
                                             kst, j_done, est_rec)
                if j_new > j:
                    k_gyro_last = k
                    t_gyro_last = g_time[j_new - 1]
                j = j_new
            # deliveries: exposure sums from the ring (every exposure tick is < k)
            updated = False
            if i_first < n_fr and f_deliv[i_first] <= k:
                i_first, n_new, updated = deliver_frames(
                    k, i_first, i_next, j, mode, d, yr0, yr1, mask, f_start, f_end, f_deliv,
                    f_noise, quantum, frames_z, hold, g_tick, g_rate, g_dt, kf, weighting,
                    delay_mode, dt, kst, facc, tau, j_done, cw, hw)
                n_used += n_new
            if updated and rec and j > 0 and k_gyro_last == k:
                record(est_rec, j - 1, kst)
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
                j, i_next, t_gyro_last, k_g_last = gyro_ahead(
                    k_seg, k_stop, j, i_next, t_gyro_last, g_tick, g_time, g_rate, g_dt,
                    f_start, kf, kst, j_done, est_rec, dt, eb0, eb1)
                if k_g_last >= 0:
                    k_gyro_last = k_g_last
            rb = k_seg & mask               # ring slot of the segment's first tick
            # coefficients, loaded per segment (kept in registers through its tick loop)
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
            q00, q01, q10, q11 = dbp[0, 0], dbp[0, 1], dbp[1, 0], dbp[1, 1]
            q20, q21, q30, q31 = dbp[2, 0], dbp[2, 1], dbp[3, 0], dbp[3, 1]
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
                if delayed:    # FSM command delay: the plant sees u[k-n], u[k-n-1]
                    u0, u1, p0, p1 = _fsm_delay_line(dline, k_seg + i, dnd, u0, u1)
                n0 = a00 * x0 + a01 * x1 + a02 * x2 + a03 * x3 + b00 * u0 + b01 * u1
                n1 = a10 * x0 + a11 * x1 + a12 * x2 + a13 * x3 + b10 * u0 + b11 * u1
                n2 = a20 * x0 + a21 * x1 + a22 * x2 + a23 * x3 + b20 * u0 + b21 * u1
                n3 = a30 * x0 + a31 * x1 + a32 * x2 + a33 * x3 + b30 * u0 + b31 * u1
                if delayed:
                    n0 += q00 * p0 + q01 * p1
                    n1 += q10 * p0 + q11 * p1
                    n2 += q20 * p0 + q21 * p1
                    n3 += q30 * p0 + q31 * p1
                x0, x1, x2, x3 = n0, n1, n2, n3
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
        stats = np.empty(3)
        stats[0] = float(sat_count)
        stats[1] = float(n_updates)
        stats[2] = float(n_used)
        win[4, 0] = um0
        win[4, 1] = um1
        win[5, 0] = ref[0]
        win[5, 1] = ref[1]
        win[8, 0] = ref[2]
        win[8, 1] = ref[3]
        return residual, command, estimate, frames_z, stats, win

    # Each variant under its own name: numba names a compiled function's environment (its
    # constants, e.g. the dtypes of the arrays it returns) after the function, and variants
    # loaded from the on-disk cache under one name could be handed one another's
    # environment in one process ("NRT_adapt_ndarray_to_python: 'descr' is NULL" after a
    # P loop loaded from the cache, then the general loop).
    tag = "".join("x" if f is None else "1" if f else "0" for f in fixed)
    run.__name__ = f"run_{tag}"
    run.__qualname__ = f"_make_variant.<locals>.run_{tag}"
    return njit(cache=True, error_model="numpy")(run)


#: The compiled variants, made on first use (compiled on their first call).
_COMPILED: dict[int, object] = {}


def variant(shape: int):
    """The compiled kernel function of tick-loop variant ``shape`` (see :data:`VARIANTS`)."""
    fn = _COMPILED.get(shape)
    if fn is None:
        fn = _COMPILED[shape] = _make_variant(VARIANTS[shape])
    return fn


def run_kernel(ad, bd, cm, gm, aw, cflags, n_ctrl, u_limit, d, mode,
               g_tick, g_time, g_rate, g_dt, f_start, f_end, f_deliv, f_noise, quantum,
               kf, weighting, delay_mode, dt, est_rec, store, k0, specialise, fsm_delay=None):
    """Run the loop. Shapes: ``ad`` (4,4), ``bd`` (4,2), ``cm`` (2,4); ``d`` (N,2) arcsec;
    gyro ``g_tick`` (K,) int64 increasing (first tick at or after the sample time),
    ``g_time`` (K,) sample times s, ``g_rate`` (K,2) arcsec/s, ``g_dt`` (K,) s;
    frames ``f_start``/``f_end`` (M,) exposure ticks [start, end), ``f_deliv`` (M,) >= end,
    all non-decreasing; ``f_noise`` (C,M,2) arcsec; ``kf`` (10,) see EstimatorDesign;
    ``est_rec`` (K,2,5) or (0,2,5): per gyro sample [d^, b^, P_dd, P_db, P_bb] per axis.

    ``store``: write the per-tick signals (else they are returned empty, shape (0, 2): the
    fast path for Monte Carlo); ``k0``: first tick of the exposure window for the online
    statistics; ``specialise``: use the tick loops specialised for the shipped controller
    shapes where they apply (False: always the general loop; the results are the same);
    ``fsm_delay``: None, or ``(B1 (4, 2), n)`` of an FSM command delay (then ``bd`` is its
    ``B0``; :func:`fgs_verify.plant.fsm.delayed_zoh`).

    Returns ``(residual (N,2) arcsec, command (N,2) rad, estimate (N,2) arcsec,
    frames_z (M,2) arcsec, stats (3,) = [saturated updates, updates, frames used],
    window (9, 2) = per axis [sum(c - c_ref), sum((c - c_ref)^2), min c, max c, max |u| over
    the whole run, c_ref, sum(d - d_ref), sum((d - d_ref)^2), d_ref] over ticks k0..N-1,
    with c_ref, d_ref the values at k0)``.
    """
    c_sel, e_out, z_diag, n4, x_out, x_state = structure_flags(cm, gm, cflags)
    shape = loop_shape((c_sel, e_out, z_diag, n4, x_out, x_state), n_ctrl, specialise)
    rt = (False, c_sel, e_out, z_diag, n4, x_out, x_state)  # as the general loop always had
    return variant(shape)(ad, bd, cm, gm, aw, n_ctrl, u_limit, d, mode, g_tick, g_time,
                          g_rate, g_dt, f_start, f_end, f_deliv, f_noise, quantum, kf,
                          weighting, delay_mode, dt, est_rec, store, k0, rt,
                          *fsm_delay_arrays(fsm_delay))
