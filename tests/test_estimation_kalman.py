"""The kernel's Kalman fusion against filterpy, and its consistency (NEES)."""

from __future__ import annotations

import numpy as np
import pytest
from filterpy.kalman import KalmanFilter
from scipy.stats import chi2

from fgs_verify.control import null_controller
from fgs_verify.estimation import EstimatorDesign
from fgs_verify.plant.fsm import build_fsm
from fgs_verify.seeds import random_streams
from fgs_verify.sensors import quantize_arcsec
from fgs_verify.sim.api import draw_disturbance, prepare_scenario
from fgs_verify.sim.inputs import draw_sensor_inputs
from fgs_verify.sim.loop import SensorInputs, run_loop
from fgs_verify.spec import load_model

RATE = 1000
DT = 1.0 / RATE


def _open_loop(spec, d, inputs, est):
    fsm = build_fsm(spec.fsm, (13141.0, 8558.0))
    return run_loop(fsm.discretize(DT), null_controller(DT, 2e-3), d, sensors="fsc+gyro",
                    ticks_per_control=1, inputs=inputs, estimator=est, record_estimator=True)


def _private_inputs(n: int, rng: np.random.Generator, quantum: float, period: int = 100,
                    exposure: int = 30, delay: int = 20):
    """Smooth jitter; 300 Hz gyro; frames every ``period`` ticks, exposure ``exposure``,
    delivered ``delay`` after its end (default: one frame pending at a time), two cameras."""
    t = np.arange(n) * DT
    d = np.column_stack([0.2 * np.sin(2 * np.pi * 0.41 * t), 0.4 * np.cos(2 * np.pi * 0.33 * t)])
    t_g = np.arange(int((n - 1) * 300 / RATE) + 1) / 300.0
    ticks = np.ceil(t_g * RATE - 1e-9).astype(np.int64)
    d_g = np.column_stack([np.interp(t_g, t, d[:, a]) for a in range(2)])
    h = 1.0 / 300.0
    rate = np.vstack([[0.0, 0.0], np.diff(d_g, axis=0) / h])
    bias = np.array([0.01, -0.02])
    meas = rate + bias + rng.standard_normal(rate.shape) * (0.12 / np.sqrt(h))
    starts = np.arange(50, n - exposure - delay - 10, period)
    inputs = SensorInputs(gyro_tick=ticks, gyro_time_s=t_g, gyro_rate_arcsec_per_s=meas,
                          gyro_dt_s=np.r_[0.0, np.full(len(t_g) - 1, h)],
                          gyro_bias_arcsec_per_s=np.tile(bias, (len(t_g), 1)),
                          frame_start=starts, frame_end=starts + exposure,
                          frame_delivery=starts + exposure + delay,
                          frame_noise_arcsec=rng.standard_normal((2, len(starts), 2)) * 0.017,
                          quantum_arcsec=quantum)
    return d, inputs


def _filterpy_oracle(d, inp: SensorInputs, est: EstimatorDesign, axis: int, slots: int = 3):
    """Augmented-state filter x = [d, b, m_0 .. m_(slots-1)] (m_s: running exposure mean of the
    held d for the pending frame in slot ``i % slots``; several frames may be pending at
    once), stepped with filterpy; returns [d, b] after each gyro sample and the frames."""
    dim = 2 + slots
    kf = KalmanFilter(dim_x=dim, dim_z=1, dim_u=1)
    kf.x = np.zeros(dim)
    kf.P = np.diag([est.p0[axis, 0], est.p0[axis, 1]] + [0.0] * slots)
    q_d, q_b, r = est.q_d_arcsec2_per_s[axis], est.q_b_arcsec2_per_s3[axis], est.r_arcsec2[axis]
    n_cam = inp.frame_noise_arcsec.shape[0]
    # frame values computed independently from the truth: mean over exposure ticks + noise,
    # quantised per camera (fgs_verify.sensors semantics), averaged over cameras
    z_frames = []
    for i, (s, e) in enumerate(zip(inp.frame_start, inp.frame_end, strict=False)):
        mean = d[s:e, axis].mean()
        z_frames.append(np.mean([float(quantize_arcsec_value(mean + inp.frame_noise_arcsec[c, i,
                                 axis], inp.quantum_arcsec)) for c in range(n_cam)]))
    n_fr = len(z_frames)
    trace = np.zeros((len(inp.gyro_tick), 2))
    fi = 0
    prev_tick = 0
    for j, (k, h) in enumerate(zip(inp.gyro_tick, inp.gyro_dt_s, strict=False)):
        # deliveries strictly before this gyro tick happen first
        while fi < n_fr and inp.frame_delivery[fi] < k:
            fi = _deliver(kf, inp, fi, z_frames, r, prev_tick, slots)
        f = np.eye(dim)
        f[0, 1] = -h
        for i in range(fi, min(fi + slots, n_fr)):   # pending frames: ticks [prev_tick, k)
            s, e = inp.frame_start[i], inp.frame_end[i]
            if j > 0 and s <= k - 1 and prev_tick < e:
                f[2 + i % slots, 0] = (min(k, e) - max(prev_tick, s)) / (e - s)
        kf.predict(u=np.array([inp.gyro_rate_arcsec_per_s[j, axis] * h]),
                   B=np.eye(dim, 1), F=f, Q=np.diag([q_d * h, q_b * h] + [0.0] * slots))
        prev_tick = k
        while fi < n_fr and inp.frame_delivery[fi] == k:
            fi = _deliver(kf, inp, fi, z_frames, r, prev_tick, slots)
        trace[j] = kf.x[:2]
    return trace, np.array(z_frames)


def quantize_arcsec_value(v, q):
    return np.floor(v / q + 0.5) * q if q > 0 else v


def _deliver(kf, inp, fi, z_frames, r, last_gyro_tick, slots):
    s, e = inp.frame_start[fi], inp.frame_end[fi]
    slot = 2 + fi % slots
    rem = (e - max(last_gyro_tick, s)) / (e - s) if last_gyro_tick < e else 0.0
    if rem:   # exposure ticks after the last gyro sample hold the current d
        f = np.eye(kf.dim_x)
        f[slot, 0] = rem
        kf.predict(u=np.zeros(1), B=np.zeros((kf.dim_x, 1)), F=f, Q=np.zeros_like(kf.P))
    h = np.zeros((1, kf.dim_x))
    h[0, slot] = 1.0
    kf.update(np.array([z_frames[fi]]), R=np.array([[r]]), H=h)
    kf.x[slot] = 0.0                                # free the slot for a later frame
    kf.P[slot, :] = 0.0
    kf.P[:, slot] = 0.0
    return fi + 1


@pytest.mark.parametrize("quantum, period, delay, pending", [
    (0.0, 100, 20, 1), (0.01703, 100, 20, 1),   # one frame pending at a time
    (0.01703, 60, 50, 2),                       # the next exposure starts before a delivery
    (0.0, 40, 60, 3)])                          # three frames pending together
def test_kernel_filter_equals_filterpy_augmented_filter(quantum, period, delay, pending):
    """Frames of 30 ticks every ``period``, delivered ``delay`` after their end: the kernel's
    pseudo-measurements (with the pending frames' noise means and covariances) equal
    filterpy's filter augmented with one exposure accumulator per pending frame."""
    spec = load_model("superbit").spec
    d, inp = _private_inputs(20_001, np.random.default_rng(7 + period), quantum, period=period,
                             exposure=30, delay=delay)
    starts, deliv = inp.frame_start, inp.frame_delivery
    assert np.max(np.searchsorted(starts, deliv, side="right") - np.arange(len(starts))) == pending
    est = EstimatorDesign(np.array([0.0144, 0.0144]), np.zeros(2), np.array([2e-4, 2e-4]),
                          np.array([[1.0, 0.05**2], [1.0, 0.05**2]]), "exact",
                          "pseudo_measurement")
    out = _open_loop(spec, d, inp, est)
    for axis in range(2):
        trace, z = _filterpy_oracle(d, inp, est, axis)
        np.testing.assert_allclose(out.frames_arcsec[:, axis], z, rtol=0, atol=1e-12)
        np.testing.assert_allclose(out.estimator_trace[:, axis, :2], trace, atol=1e-9)


def test_kernel_quantisation_matches_sensors_module():
    spec = load_model("superbit").spec
    v = np.linspace(-0.05, 0.05, 1001)
    d = np.tile(v[:, None], (1, 2))
    n = len(v)
    inp = SensorInputs(frame_start=np.arange(n - 1), frame_end=np.arange(1, n),
                       frame_delivery=np.arange(1, n),
                       frame_noise_arcsec=np.zeros((1, n - 1, 2)),
                       quantum_arcsec=spec.sensors.fsc.quantum_arcsec)
    fsm = build_fsm(spec.fsm, (13141.0, 8558.0))
    out = run_loop(fsm.discretize(DT), null_controller(DT, 2e-3), d, sensors="fsc",
                   ticks_per_control=1, inputs=inp)
    np.testing.assert_array_equal(out.frames_arcsec[:, 0],
                                  quantize_arcsec(v[:-1], spec.sensors.fsc))


def _nees(weighting: str, n_seeds: int = 12):
    """NEES samples (2 states, per axis) every 2 s after 5 s on the SuperBIT sensors, with a
    gyro bias that follows the filter's random-walk model (matched filter: bias_walk_scale 1;
    this walk is large enough that the ~1 ms tick timing of the gyro samples is negligible)."""
    base = load_model("superbit").spec
    gyro = base.sensors.gyro.model_copy(update={"bias_instability_deg_per_h": 0.0,
                                                "rate_random_walk_deg_per_h_per_sqrt_h": 0.5})
    spec = base.model_copy(update={"sensors": base.sensors.model_copy(update={"gyro": gyro})})
    spec = spec.model_copy(update={"control": spec.control.model_copy(update={
        "estimator": spec.control.estimator.model_copy(update={"gyro_weighting": weighting,
                                                               "bias_walk_scale": 1.0})})})
    plan = prepare_scenario(spec, controller="p", sensors="fsc+gyro", duration_s=60.0)
    joint, centroid, _ = _nees_samples(spec, plan, range(n_seeds), skip_samples=300 * 5)
    return joint, centroid


def _nees_samples(spec, plan, seeds, skip_samples: int):
    """Normalised estimation errors of the open-loop filter, every 600th gyro sample after
    ``skip_samples``: (joint [d, b] NEES, centroid NEES, bias NEES), pooled over axes/seeds."""
    joint, centroid, bias = [], [], []
    for seed in seeds:
        d = draw_disturbance(plan, seed).focal_plane_arcsec
        inp = draw_sensor_inputs(spec.sensors, d, base_rate_hz=RATE,
                                 streams=random_streams(seed), with_gyro=True)
        tr = _open_loop(spec, d, inp, plan.estimator).estimator_trace
        sel = np.arange(skip_samples, len(inp.gyro_time_s), 600)
        t_ticks = np.arange(d.shape[0]) * DT
        for a in range(2):
            ed = np.interp(inp.gyro_time_s[sel], t_ticks, d[:, a]) - tr[sel, a, 0]
            eb = inp.gyro_bias_arcsec_per_s[sel, a] - tr[sel, a, 1]
            p11, p12, p22 = tr[sel, a, 2], tr[sel, a, 3], tr[sel, a, 4]
            joint.append((p22 * ed**2 - 2 * p12 * ed * eb + p11 * eb**2) / (p11 * p22 - p12**2))
            centroid.append(ed**2 / p11)
            bias.append(eb**2 / p22)
    return np.concatenate(joint), np.concatenate(centroid), np.concatenate(bias)


def test_exact_weighting_is_consistent():
    joint, centroid = _nees("exact")
    m = joint.size
    lo, hi = chi2.ppf([0.005, 0.995], 2 * m) / m
    assert lo < joint.mean() < hi, (joint.mean(), lo, hi)
    lo1, hi1 = chi2.ppf([0.005, 0.995], m) / m
    assert lo1 < centroid.mean() < hi1


def test_inflate_weighting_is_overconfident():
    """The paper's literal reading counts the gyro noise twice as independent: it is
    overconfident about the centroid (NEES above the upper chi-square bound)."""
    _, centroid = _nees("inflate")
    m = centroid.size
    assert centroid.mean() > chi2.ppf(0.995, m) / m


def test_accounting_for_the_delay_beats_ignoring_it():
    """Treating late frames as current (delay_handling: ignore) gives a larger centroid
    error than the pseudo-measurement on the same inputs (SuperBIT sensors, ~85 ms delay)."""
    spec = load_model("superbit").spec
    plan = prepare_scenario(spec, controller="p", sensors="fsc+gyro", duration_s=40.0)
    d = draw_disturbance(plan, 3).focal_plane_arcsec
    inp = draw_sensor_inputs(spec.sensors, d, base_rate_hz=RATE, streams=random_streams(3),
                             with_gyro=True)
    t_ticks = np.arange(d.shape[0]) * DT
    sel = inp.gyro_time_s > 5.0
    errs = {}
    for handling in ("pseudo_measurement", "ignore"):
        est = EstimatorDesign(plan.estimator.q_d_arcsec2_per_s, plan.estimator.q_b_arcsec2_per_s3,
                              plan.estimator.r_arcsec2, plan.estimator.p0, "exact", handling)
        tr = _open_loop(spec, d, inp, est).estimator_trace
        truth = np.interp(inp.gyro_time_s[sel], t_ticks, d[:, 1])
        errs[handling] = np.sqrt(np.mean((truth - tr[sel, 1, 0]) ** 2))
    assert errs["pseudo_measurement"] < 0.8 * errs["ignore"]


@pytest.mark.parametrize("model", ["superbit", "gigabit"])
def test_shipped_filter_is_consistent_over_long_runs(model):
    """The shipped models as they are (Gauss-Markov bias, gyro samples on the 1 kHz grid):
    joint and bias NEES inside the 99 % chi-square bounds over 310 s runs."""
    spec = load_model(model).spec
    plan = prepare_scenario(spec, controller="p", sensors="fsc+gyro", duration_s=310.0)
    joint, _, bias = _nees_samples(spec, plan, range(4), skip_samples=300 * 10)
    m = joint.size
    lo, hi = chi2.ppf([0.005, 0.995], 2 * m) / m
    assert lo < joint.mean() < hi, (joint.mean(), lo, hi)
    lo1, hi1 = chi2.ppf([0.005, 0.995], m) / m
    assert lo1 < bias.mean() < hi1, (bias.mean(), lo1, hi1)
