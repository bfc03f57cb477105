"""The kernel against python-control: time domain (forced_response) and frequency domain.

With ideal sensors and no saturation the loop is linear: the kernel must agree with
python-control's simulation of the same closed loop, assembled here independently with
``control.interconnect`` from the plant and the compiled controller.
"""

from __future__ import annotations

import control as ct
import numpy as np
import pytest

from fgs_verify.control import build_controller
from fgs_verify.sim.loop import run_loop
from fgs_verify.spec import load_model

DT = 1e-3


@pytest.fixture(scope="module")
def setup(superbit_plant):
    return superbit_plant


def closed_loop(fsm, ctrl) -> ct.StateSpace:
    """d (2) -> c (2) closed loop built by python-control from its parts."""
    plant = ct.c2d(ct.ss(fsm.a, np.hstack([fsm.b, np.zeros((4, 2))]),
                         np.vstack([fsm.c, np.eye(4)]),
                         np.vstack([np.hstack([np.zeros((2, 2)), np.eye(2)]), np.zeros((4, 4))])),
                   DT, method="zoh")
    # c2d of d -> c feedthrough keeps D; the d columns of B become 0 (d enters only in C x + d)
    plant = ct.ss(plant.A, plant.B, plant.C, plant.D, DT, inputs=["u0", "u1", "d0", "d1"],
                  outputs=["c0", "c1", "x0", "x1", "x2", "x3"], name="plant")
    n = ctrl.n_states
    a = ctrl.ac if n else np.zeros((1, 1))
    b = ctrl.bc if n else np.zeros((1, 6))
    c = ctrl.cc if n else np.zeros((2, 1))
    con = ct.ss(a, b, c, ctrl.dc, DT, inputs=["c0", "c1", "x0", "x1", "x2", "x3"],
                outputs=["u0", "u1"], name="ctrl")
    return ct.interconnect([plant, con], inplist=["d0", "d1"], outlist=["c0", "c1"])


def sines(n: int, amps=(0.2, 0.4), freqs=(0.4108, 0.31, 1.7)) -> np.ndarray:
    t = np.arange(n) * DT
    d = np.zeros((n, 2))
    for i, f in enumerate(freqs):
        d[:, 0] += amps[0] / (i + 1) * np.sin(2 * np.pi * f * t + 0.3 * i)
        d[:, 1] += amps[1] / (i + 1) * np.cos(2 * np.pi * f * t + 0.7 * i)
    return d


@pytest.mark.parametrize("name", ["p", "pid", "lqr"])
def test_kernel_equals_forced_response(setup, name):
    spec, jt, fsm = setup
    ctrl = build_controller(name, spec.control, fsm, jt)
    n = 4000
    d = sines(n)
    out = run_loop(fsm.discretize(DT), ctrl, d, sensors="ideal", ticks_per_control=1)
    assert out.saturated_updates == 0
    ref = ct.forced_response(closed_loop(fsm, ctrl), np.arange(n) * DT, d.T).outputs.T
    scale = np.max(np.abs(ref), axis=0)
    np.testing.assert_allclose(out.residual_arcsec / scale, ref / scale, rtol=0, atol=1e-9)


@pytest.mark.parametrize("name", ["p", "pid", "lqr"])
def test_sinusoid_residual_matches_sensitivity(setup, name):
    """Residual amplitude = |S(e^{jωT})| × input amplitude, within 1 %."""
    spec, jt, fsm = setup
    ctrl = build_controller(name, spec.control, fsm, jt)
    sys_cl = closed_loop(fsm, ctrl)
    f_hz, amp = 0.4108, np.array([0.2, 0.4])
    periods = 30
    n = round(periods / f_hz / DT)
    t = np.arange(n) * DT
    d = amp[None, :] * np.sin(2 * np.pi * f_hz * t)[:, None]
    out = run_loop(fsm.discretize(DT), ctrl, d, sensors="ideal", ticks_per_control=1)
    tail = t > t[-1] - 10 / f_hz          # steady state: last 10 periods
    w_t = 2 * np.pi * f_hz * t[tail]
    basis = np.column_stack([np.sin(w_t), np.cos(w_t)])
    h = sys_cl(np.exp(1j * 2 * np.pi * f_hz * DT))      # (2, 2) complex, d -> c
    for axis in range(2):
        coef, *_ = np.linalg.lstsq(basis, out.residual_arcsec[tail, axis], rcond=None)
        measured = np.hypot(*coef)
        predicted = abs(h[axis] @ amp)    # both axes driven in phase: includes coupling
        assert measured == pytest.approx(predicted, rel=0.01)
    assert abs(h[0, 0]) < 0.5                             # it does attenuate


def test_slower_controller_rate_holds_the_command(setup):
    spec, jt, fsm = setup
    ctl = spec.control.model_copy(update={"controller_rate_hz": 500})
    ctrl = build_controller("pid", ctl, fsm, jt)
    d = sines(2000)
    out = run_loop(fsm.discretize(DT), ctrl, d, sensors="ideal", ticks_per_control=2)
    u = out.command_rad
    np.testing.assert_array_equal(u[1::2], u[0::2])       # zero-order hold between updates
    assert out.controller_updates == 1000


@pytest.mark.parametrize("law, gain", [("direct", 1.0), ("accumulate", 0.01)])
def test_both_readings_of_the_p_law(setup, law, gain):
    """direct: a slow input keeps 1/(1 + K) of its amplitude (domain-notes §6.5);
    accumulate: the integrator drives it towards 0 (|S| ~ 2 pi f / (K f_c))."""
    spec, jt, fsm = setup
    p = spec.control.p.model_copy(update={"law": law, "loop_gain": spec.control.p.loop_gain
                                          .model_copy(update={"x": gain, "y": gain})})
    ctrl = build_controller("p", spec.control.model_copy(update={"p": p}), fsm, jt)
    f_hz = 0.05
    n = round(6 / f_hz / DT)
    t = np.arange(n) * DT
    d = np.column_stack([0.2 * np.sin(2 * np.pi * f_hz * t), np.zeros(n)])
    out = run_loop(fsm.discretize(DT), ctrl, d, sensors="ideal", ticks_per_control=1)
    tail = t > t[-1] - 2 / f_hz
    amp = np.hypot(*np.linalg.lstsq(np.column_stack([np.sin(2 * np.pi * f_hz * t[tail]),
                                                     np.cos(2 * np.pi * f_hz * t[tail])]),
                                    out.residual_arcsec[tail, 0], rcond=None)[0])
    if law == "direct":
        assert amp / 0.2 == pytest.approx(1.0 / (1.0 + gain), rel=0.01)
    else:
        assert amp / 0.2 == pytest.approx(2 * np.pi * f_hz / (gain / DT), rel=0.05)


# --- the kernel's fast paths against its plain readings ---------------------------------

@pytest.mark.parametrize("name", ["p", "pid", "lqr"])
@pytest.mark.parametrize("sensors", ["ideal", "fsc", "fsc+gyro"])
def test_specialised_tick_loops_equal_the_general_loop(name, sensors):
    """The loops specialised for the shipped controller shapes give the general loop's
    results bit for bit (they only drop structurally zero terms), metrics only or with the
    per-tick signals stored."""
    from dataclasses import fields

    from fgs_verify.seeds import random_streams
    from fgs_verify.sim.api import draw_disturbance, prepare_scenario
    from fgs_verify.sim.inputs import draw_sensor_inputs
    plan = prepare_scenario(load_model("superbit"), controller=name, sensors=sensors,
                            duration_s=8.0, settle_s=1.5)
    d = draw_disturbance(plan, 3).focal_plane_arcsec
    inp = draw_sensor_inputs(plan.spec.sensors, d, base_rate_hz=plan.base_rate_hz,
                             streams=random_streams(3), with_gyro=True)
    # specialised / general, metrics only / with the signals stored
    runs = [run_loop(plan.dfsm, plan.controller, d, sensors=sensors, ticks_per_control=1,
                     inputs=inp, estimator=plan.estimator,
                     window_start_tick=plan.window_start_tick, specialise=flag, store=store)
            for flag, store in ((True, False), (False, False), (True, True), (False, True))]
    for name in ("residual_arcsec", "command_rad", "estimate_arcsec"):
        assert getattr(runs[2], name).shape == (d.shape[0], 2)
        np.testing.assert_array_equal(getattr(runs[2], name), getattr(runs[3], name))
    for other in runs[1:]:
        np.testing.assert_array_equal(runs[0].frames_arcsec, other.frames_arcsec)
        assert runs[0].saturated_updates == other.saturated_updates
        for f in fields(runs[0].window):
            np.testing.assert_array_equal(getattr(runs[0].window, f.name),
                                          getattr(other.window, f.name))


def test_frames_delivered_long_after_their_exposure(setup):
    """Delivery lags beyond one kernel block (the ring of y must span them): each frame is
    the exposure mean of the stored closed-loop residual + noise, quantised per camera."""
    from fgs_verify.sim.kernel import SEGMENT_TICKS
    from fgs_verify.sim.loop import SensorInputs
    spec, jt, fsm = setup
    ctrl = build_controller("pid", spec.control, fsm, jt)
    n = 12_000
    d = sines(n)
    starts = np.arange(10, n - 3 * SEGMENT_TICKS, 97)
    q = 0.01703
    noise = np.random.default_rng(5).standard_normal((2, len(starts), 2)) * 0.017
    inp = SensorInputs(frame_start=starts, frame_end=starts + 45,
                       frame_delivery=starts + 45 + int(2.6 * SEGMENT_TICKS),
                       frame_noise_arcsec=noise, quantum_arcsec=q)
    out = run_loop(fsm.discretize(DT), ctrl, d, sensors="fsc", ticks_per_control=1,
                   inputs=inp)
    c = out.residual_arcsec
    expect = np.empty((len(starts), 2))
    for i, s in enumerate(starts):
        mean = c[s:s + 45].mean(axis=0)
        expect[i] = np.mean(np.floor((mean + noise[:, i]) / q + 0.5) * q, axis=0)
    np.testing.assert_allclose(out.frames_arcsec, expect, rtol=0, atol=1e-12)
    assert out.frames_used == len(starts)


@pytest.mark.parametrize("where", [100, 3000])
def test_non_finite_disturbance_is_an_error(setup, where):
    """Before the window (tick 100) or inside it (3000): named as an input problem."""
    from fgs_verify.errors import SimulationError
    spec, jt, fsm = setup
    ctrl = build_controller("lqr", spec.control, fsm, jt)
    d = sines(5000)
    d[where, 1] = np.nan
    with pytest.raises(SimulationError, match="disturbance contains non-finite"):
        run_loop(fsm.discretize(DT), ctrl, d, sensors="ideal", ticks_per_control=1,
                 window_start_tick=2000)
